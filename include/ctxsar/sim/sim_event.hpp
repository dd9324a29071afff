#pragma once
/// @file
/// Timed events and faults injected into a simulated mission (docs/simulation.md, "Events and
/// faults"): a world.yaml obstacle that falls, wheels that jam, a battery that drops, a victim
/// that appears, sensors that drop out, a localisation jump, a planner that fails, a radio
/// blackout. Each acts through the simulator's physics, sensors or the robot's modules exactly
/// as the real fault would; none knows which rules run.

#include <ctxsar/sim/world.hpp>

#include <optional>
#include <string_view>

namespace ctxsar::sim {

/// What happens. The names (toString) are the `type` of a scenario's event (docs/scenarios.md).
enum class SimEventType {
  kObstacleFalls,     ///< "obstacle_falls": BlockEvent's shape; walls appear along a segment
  kStall,             ///< "stall": the wheels jam for duration_s (a true stall of the robot)
  kBatteryDrop,       ///< "battery_drop": the charge falls at once (to a level, or by an amount)
  kVictimAppears,     ///< "victim_appears": a new true victim at a position
  kSensorDropout,     ///< "sensor_dropout": the chosen sensors report nothing for duration_s
  kLocalizationJump,  ///< "localization_jump": the odometry estimate jumps (encoder glitch)
  kPlannerFailure,    ///< "planner_failure": every planning request fails for duration_s
  kCommBlackout,      ///< "comm_blackout": no radio link to any station for duration_s
};

/// "obstacle_falls", "stall", "battery_drop", "victim_appears", "sensor_dropout",
/// "localization_jump", "planner_failure", "comm_blackout".
std::string_view toString(SimEventType type);
/// The inverse of toString; empty for an unknown name.
std::optional<SimEventType> simEventTypeFromString(std::string_view name);

/// Sensors a kSensorDropout silences (a bit mask).
enum SimSensor : unsigned {
  kSensorLaser = 1u,        ///< the horizontal laser: no scan at all (the driver publishes none)
  kSensorTiltedLaser = 2u,  ///< the tilted laser: empty sweeps
  kSensorVictim = 4u,       ///< the victim sensor: does not run
  kSensorAll = 7u,
};

/// One timed event. Only the fields of its type are read; the others keep their defaults.
struct SimEvent {
  SimEventType type = SimEventType::kObstacleFalls;
  double at_s = 0.0;  ///< simulated time it starts, >= 0 (fires at the first step at or after)
  /// kStall, kSensorDropout, kPlannerFailure, kCommBlackout: how long it lasts, > 0 s.
  double duration_s = 0.0;
  /// kObstacleFalls: the segment and width (its at_s is ignored: at_s above counts).
  BlockEvent block;
  /// kBatteryDrop: the charge becomes min(charge, to_level) when set, else charge - by_amount
  /// (clamped to 0). Both in [0, 1].
  std::optional<double> to_level;
  double by_amount = 0.0;
  /// kVictimAppears: where (world frame), height above ground and occlusion; the simulator
  /// gives it the next free detection id (>= the world's victims).
  Victim victim;
  /// kSensorDropout: a SimSensor mask, non-zero.
  unsigned sensors = kSensorAll;
  /// kLocalizationJump: added to the odometry pose (x, y in the odometry frame; yaw wrapped).
  double dx_m = 0.0, dy_m = 0.0, dyaw_rad = 0.0;

  /// The window [at_s, at_s + duration_s) covers t (events without a duration: never).
  bool activeAt(double t_s) const;
  /// Throws ctxsar::LogicError naming the first bad field.
  void validate() const;
};

/// A world.yaml event as a SimEvent of type kObstacleFalls.
SimEvent fromBlockEvent(const BlockEvent& block);

}  // namespace ctxsar::sim
