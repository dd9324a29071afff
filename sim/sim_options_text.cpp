#include <ctxsar/sim/sim_options_text.hpp>

#include <ctxsar/core/error.hpp>
#include <ctxsar/core/option_text.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace ctxsar::sim {
namespace {

/// One settable field: a double or an int member of SimOptions, or a double of its photo model.
struct Field {
  const char* key;
  double SimOptions::*real = nullptr;
  int SimOptions::*integer = nullptr;
  double PhotoModelOptions::*photo = nullptr;
};

// clang-format off
#define CTXSAR_REAL(name) Field{#name, &SimOptions::name, nullptr, nullptr}
#define CTXSAR_INT(name) Field{#name, nullptr, &SimOptions::name, nullptr}
#define CTXSAR_PHOTO(name) Field{"photo." #name, nullptr, nullptr, &PhotoModelOptions::name}
// clang-format on

// SimOptions' declaration order (docs/simulation.md gives each field's rationale).
const Field kFields[] = {
    CTXSAR_REAL(robot_radius_m),
    CTXSAR_REAL(max_speed_mps),
    CTXSAR_REAL(max_omega_radps),
    CTXSAR_REAL(track_width_m),
    CTXSAR_REAL(wheelbase_m),
    CTXSAR_REAL(com_height_m),
    CTXSAR_REAL(body_gyration_m),
    CTXSAR_REAL(slip_max_fraction),
    CTXSAR_REAL(odom_trans_noise_fraction),
    CTXSAR_REAL(odom_rot_noise_fraction),
    CTXSAR_REAL(odom_rot_noise_rad_per_sqrt_m),
    CTXSAR_REAL(odom_yaw_bias_rad_per_m),
    CTXSAR_INT(laser_beams),
    CTXSAR_REAL(laser_fov_rad),
    CTXSAR_REAL(laser_range_m),
    CTXSAR_REAL(laser_min_range_m),
    CTXSAR_REAL(laser_height_m),
    CTXSAR_REAL(laser_noise_std_m),
    CTXSAR_REAL(laser_rough_noise_std_m),
    CTXSAR_REAL(tilt_rough_std_rad),
    CTXSAR_REAL(tilt_speed_floor),
    CTXSAR_INT(tilted_beams),
    CTXSAR_REAL(tilted_fov_rad),
    CTXSAR_REAL(tilted_range_m),
    CTXSAR_REAL(tilted_height_m),
    CTXSAR_REAL(tilted_pitch_rad),
    CTXSAR_REAL(tilted_noise_std_m),
    CTXSAR_REAL(rubble_height_std_m),
    CTXSAR_REAL(hole_depth_m),
    CTXSAR_REAL(victim_period_s),
    CTXSAR_REAL(victim_range_m),
    CTXSAR_REAL(victim_fov_rad),
    CTXSAR_REAL(victim_detect_max_prob),
    CTXSAR_REAL(victim_pos_noise_std_m),
    CTXSAR_REAL(victim_z_noise_std_m),
    CTXSAR_REAL(false_positive_base_per_run),
    CTXSAR_REAL(false_positive_clutter_per_run),
    CTXSAR_INT(clutter_samples),
    CTXSAR_REAL(false_positive_max_z_m),
    CTXSAR_PHOTO(max_success),
    CTXSAR_PHOTO(camera_height_m),
    CTXSAR_PHOTO(vertical_half_fov_rad),
    CTXSAR_PHOTO(elevation_falloff_rad),
    CTXSAR_PHOTO(half_resolution_range_m),
    CTXSAR_PHOTO(resolution_exponent),
    CTXSAR_REAL(photo_max_range_m),
    CTXSAR_REAL(viewpoint_separation_rad),
    CTXSAR_REAL(battery_idle_per_s),
    CTXSAR_REAL(battery_per_m),
    CTXSAR_REAL(battery_rough_factor),
    CTXSAR_REAL(stall_rate_per_s),
    CTXSAR_REAL(stall_ref_speed_mps),
    CTXSAR_REAL(stall_speed_exponent),
    CTXSAR_REAL(stall_slope_weight),
    CTXSAR_REAL(big_ramp_slope_rad),
    CTXSAR_REAL(escape_rate_per_s),
    CTXSAR_REAL(escape_speed_scale_mps),
    CTXSAR_REAL(escape_variety_floor),
    CTXSAR_REAL(escape_variety_tau_s),
    CTXSAR_REAL(escape_dv_ref_mps),
    CTXSAR_REAL(escape_domega_ref_radps),
    CTXSAR_REAL(escape_min_v_mps),
    CTXSAR_REAL(escape_min_omega_radps),
    CTXSAR_REAL(stall_unsolvable_after_s),
    CTXSAR_INT(ray_skip_max_cells),
};

#undef CTXSAR_REAL
#undef CTXSAR_INT
#undef CTXSAR_PHOTO

const Field* find(std::string_view key) {
  for (const Field& f : kFields)
    if (key == f.key) return &f;
  return nullptr;
}

[[noreturn]] void bad(std::string_view text, const std::string& what) {
  throw InputError("", 0, "--sim " + std::string(text) + ": " + what);
}

}  // namespace

const std::vector<std::string>& simOptionKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const Field& f : kFields) k.emplace_back(f.key);
    return k;
  }();
  return keys;
}

double simOptionValue(const SimOptions& options, std::string_view key) {
  const Field* f = find(key);
  if (f == nullptr)
    throw InputError("", 0, "unknown simulator constant '" + std::string(key) + "'");
  if (f->real != nullptr) return options.*(f->real);
  if (f->integer != nullptr) return options.*(f->integer);
  return options.photo.*(f->photo);
}

void parseSimOverride(std::string_view text, SimOverrides& into) {
  const auto kv = splitKeyValue(text);
  if (!kv) bad(text, "expected KEY=VALUE, e.g. laser_beams=181 (keys: docs/simulation.md)");
  const auto [key, value] = *kv;
  const Field* f = find(key);
  if (f == nullptr) {
    if (key == "dt_s") bad(text, "the simulator's step is the mission's S step, not a --sim key");
    if (key == "hazard_scale") bad(text, "use --hazard-scale");
    std::string msg = "unknown simulator constant '" + std::string(key) + "'";
    if (const auto nearest = nearestKey(key, simOptionKeys()))
      msg += " (did you mean " + *nearest + "?)";
    bad(text, msg + "; the keys are SimOptions' fields, listed in docs/simulation.md");
  }
  const auto v = parseOptionNumber(value, f->integer != nullptr);
  if (!v && f->integer != nullptr)
    bad(text, std::string(f->key) + " is a whole number, got '" + std::string(value) + "'");
  if (!v)
    bad(text, "expected a finite number for " + std::string(f->key) + ", got '" +
                  std::string(value) + "'");
  if (!into.emplace(std::string(key), *v).second)
    bad(text, std::string(f->key) + " is given twice");
}

void applySimOverrides(const SimOverrides& overrides, SimOptions& options) {
  for (const auto& [key, v] : overrides) {
    const Field* f = find(key);
    if (f == nullptr) throw InputError("", 0, "--sim: unknown simulator constant '" + key + "'");
    if (f->real != nullptr) options.*(f->real) = v;
    if (f->integer != nullptr) {
      if (!(v == std::trunc(v) && std::fabs(v) <= std::numeric_limits<int>::max()))
        throw InputError("", 0, "--sim: " + key + " is a whole number, got " + std::to_string(v));
      options.*(f->integer) = static_cast<int>(v);
    }
    if (f->photo != nullptr) options.photo.*(f->photo) = v;
  }
  try {
    options.validate();
    PhotoModel check(options.photo);
  } catch (const LogicError& e) {
    // "SimOptions.laser_beams = 1.000000: expected in [2, 4096]", reworded for the command line.
    std::string what = e.what();
    const std::string sim = "SimOptions.", photo = "PhotoModelOptions.";
    if (what.rfind(sim, 0) == 0) what.erase(0, sim.size());
    if (what.rfind(photo, 0) == 0) what.replace(0, photo.size(), "photo.");
    throw InputError("", 0, "--sim: " + what);
  }
}

}  // namespace ctxsar::sim
