#include <array>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/sim_event.hpp>
#include <string>
#include <utility>

namespace ctxsar::sim {

namespace {

constexpr std::array<std::pair<SimEventType, std::string_view>, 8> kNames = {{
    {SimEventType::kObstacleFalls, "obstacle_falls"},
    {SimEventType::kStall, "stall"},
    {SimEventType::kBatteryDrop, "battery_drop"},
    {SimEventType::kVictimAppears, "victim_appears"},
    {SimEventType::kSensorDropout, "sensor_dropout"},
    {SimEventType::kLocalizationJump, "localization_jump"},
    {SimEventType::kPlannerFailure, "planner_failure"},
    {SimEventType::kCommBlackout, "comm_blackout"},
}};

bool hasDuration(SimEventType t) {
  return t == SimEventType::kStall || t == SimEventType::kSensorDropout ||
         t == SimEventType::kPlannerFailure || t == SimEventType::kCommBlackout;
}

void check(bool ok, const SimEvent& e, const std::string& what) {
  if (!ok)
    throw LogicError("SimEvent " + std::string(toString(e.type)) + " at " + std::to_string(e.at_s) +
                     " s: " + what);
}

}  // namespace

std::string_view toString(SimEventType type) {
  for (const auto& [t, n] : kNames)
    if (t == type) return n;
  return "unknown";
}

std::optional<SimEventType> simEventTypeFromString(std::string_view name) {
  for (const auto& [t, n] : kNames)
    if (n == name) return t;
  return std::nullopt;
}

bool SimEvent::activeAt(double t_s) const {
  return hasDuration(type) && t_s + 1e-9 >= at_s && t_s + 1e-9 < at_s + duration_s;
}

void SimEvent::validate() const {
  check(std::isfinite(at_s) && at_s >= 0.0, *this, "at_s must be finite and >= 0");
  if (hasDuration(type))
    check(std::isfinite(duration_s) && duration_s > 0.0, *this, "duration_s must be > 0");
  switch (type) {
    case SimEventType::kObstacleFalls:
      check(std::isfinite(block.x0_m) && std::isfinite(block.y0_m) && std::isfinite(block.x1_m) &&
                std::isfinite(block.y1_m),
            *this, "the block's ends must be finite");
      check(std::isfinite(block.width_m) && block.width_m > 0.0, *this, "width_m must be > 0");
      break;
    case SimEventType::kBatteryDrop:
      if (to_level)
        check(std::isfinite(*to_level) && *to_level >= 0.0 && *to_level <= 1.0, *this,
              "to_level must be in [0, 1]");
      else
        check(std::isfinite(by_amount) && by_amount > 0.0 && by_amount <= 1.0, *this,
              "by_amount must be in (0, 1]");
      break;
    case SimEventType::kVictimAppears:
      check(std::isfinite(victim.x_m) && std::isfinite(victim.y_m), *this,
            "the victim's position must be finite");
      check(std::isfinite(victim.z_m) && victim.z_m >= 0.0, *this, "the victim's z must be >= 0");
      check(std::isfinite(victim.occlusion) && victim.occlusion >= 0.0 && victim.occlusion <= 1.0,
            *this, "the victim's occlusion must be in [0, 1]");
      break;
    case SimEventType::kSensorDropout:
      check(sensors != 0 && (sensors & ~static_cast<unsigned>(kSensorAll)) == 0, *this,
            "sensors must name at least one of laser, tilted_laser, victim_sensor");
      break;
    case SimEventType::kLocalizationJump:
      check(std::isfinite(dx_m) && std::isfinite(dy_m) && std::isfinite(dyaw_rad), *this,
            "dx_m, dy_m and dyaw_rad must be finite");
      break;
    case SimEventType::kStall:
    case SimEventType::kPlannerFailure:
    case SimEventType::kCommBlackout:
      break;
  }
}

SimEvent fromBlockEvent(const BlockEvent& block) {
  SimEvent e;
  e.type = SimEventType::kObstacleFalls;
  e.at_s = block.at_s;
  e.block = block;
  return e;
}

}  // namespace ctxsar::sim
