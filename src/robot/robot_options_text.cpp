#include <ctxsar/robot/robot_options_text.hpp>

#include <ctxsar/core/error.hpp>
#include <ctxsar/core/option_text.hpp>

#include <cmath>
#include <string>

namespace ctxsar::robot {
namespace {

/// One settable field of NavigatorOptions: a double, an int or a switch.
struct Field {
  const char* key;
  double NavigatorOptions::*real = nullptr;
  int NavigatorOptions::*integer = nullptr;
  bool NavigatorOptions::*flag = nullptr;
};

// clang-format off
#define CTXSAR_NAV_REAL(name) Field{"navigator." #name, &NavigatorOptions::name, nullptr, nullptr}
#define CTXSAR_NAV_INT(name) Field{"navigator." #name, nullptr, &NavigatorOptions::name, nullptr}
#define CTXSAR_NAV_FLAG(name) Field{"navigator." #name, nullptr, nullptr, &NavigatorOptions::name}
// clang-format on

// NavigatorOptions' declaration order (docs/navigation.md gives each field's rationale).
const Field kFields[] = {
    CTXSAR_NAV_REAL(replan_retry_period_s),  CTXSAR_NAV_FLAG(stall_recovery),
    CTXSAR_NAV_REAL(stall_rotate_rad),       CTXSAR_NAV_REAL(rotate_timeout_s),
    CTXSAR_NAV_REAL(recovery_period_s),      CTXSAR_NAV_REAL(backup_distance_m),
    CTXSAR_NAV_REAL(backup_speed_mps),       CTXSAR_NAV_REAL(backup_timeout_s),
    CTXSAR_NAV_REAL(recovery_shift_m),       CTXSAR_NAV_REAL(stall_obstacle_radius_m),
    CTXSAR_NAV_INT(recovery_after_failures), CTXSAR_NAV_REAL(failure_radius_m),
    CTXSAR_NAV_REAL(clear_radius_m),         CTXSAR_NAV_REAL(spin_rad),
    CTXSAR_NAV_REAL(spin_speed_radps),
};

#undef CTXSAR_NAV_REAL
#undef CTXSAR_NAV_INT
#undef CTXSAR_NAV_FLAG

const Field* find(std::string_view key) {
  for (const Field& f : kFields)
    if (key == f.key) return &f;
  return nullptr;
}

[[noreturn]] void bad(std::string_view text, const std::string& what) {
  throw InputError("", 0, "--robot " + std::string(text) + ": " + what);
}

}  // namespace

const std::vector<std::string>& robotOptionKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const Field& f : kFields) k.emplace_back(f.key);
    return k;
  }();
  return keys;
}

void parseRobotOverride(std::string_view text, RobotOverrides& into) {
  const auto kv = splitKeyValue(text);
  if (!kv)
    bad(text, "expected KEY=VALUE, e.g. navigator.stall_recovery=0 (keys: docs/navigation.md)");
  const auto [key, value] = *kv;
  const Field* f = find(key);
  if (f == nullptr) {
    std::string msg = "unknown robot option '" + std::string(key) + "'";
    if (const auto nearest = nearestKey(key, robotOptionKeys()))
      msg += " (did you mean " + *nearest + "?)";
    bad(text, msg + "; the keys are listed in docs/navigation.md");
  }
  const auto v = parseOptionNumber(value, f->real == nullptr);
  if (f->flag != nullptr && !(v && (*v == 0.0 || *v == 1.0)))
    bad(text,
        std::string(f->key) + " is a switch: 0 (off) or 1 (on), got '" + std::string(value) + "'");
  if (!v && f->integer != nullptr)
    bad(text, std::string(f->key) + " is a whole number, got '" + std::string(value) + "'");
  if (!v)
    bad(text, "expected a finite number for " + std::string(f->key) + ", got '" +
                  std::string(value) + "'");
  if (!into.emplace(std::string(key), *v).second)
    bad(text, std::string(f->key) + " is given twice");
}

void applyRobotOverrides(const RobotOverrides& overrides, NavigatorOptions& navigator) {
  for (const auto& [key, v] : overrides) {
    const Field* f = find(key);
    if (f == nullptr) throw InputError("", 0, "--robot: unknown robot option '" + key + "'");
    if (f->real != nullptr) navigator.*(f->real) = v;
    if (f->integer != nullptr) {
      if (v != std::trunc(v)) throw InputError("", 0, "--robot: " + key + " is a whole number");
      navigator.*(f->integer) = static_cast<int>(v);
    }
    if (f->flag != nullptr) navigator.*(f->flag) = v != 0.0;
  }
  try {
    navigator.validate();
  } catch (const LogicError& e) {
    // "NavigatorOptions.backup_speed_mps must be positive ..." reworded for the command line.
    std::string what = e.what();
    const std::string prefix = "NavigatorOptions.";
    if (what.rfind(prefix, 0) == 0) what.replace(0, prefix.size(), "navigator.");
    throw InputError("", 0, "--robot: " + what);
  }
}

}  // namespace ctxsar::robot
