#pragma once
/// @file
/// The context snapshot (DESIGN §3.3): S's state at one instant, what the rule functions read.
/// A cycle works on one immutable snapshot, shared as shared_ptr<const ContextSnapshot>, so
/// the foreign predicates read it without locks and a cycle sees one consistent instant.

#include <ctxsar/world/apriori_map.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ctxsar::context {

/// A point in the map frame, metres.
struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
  friend bool operator==(const Point2&, const Point2&) = default;
};

/// A pose in the map frame: metres and radians.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  friend bool operator==(const Pose2&, const Pose2&) = default;
};

/// A battery sample: time (s) and level in [0, 1].
struct BatterySample {
  double time_s = 0.0;
  double level = 0.0;
  friend bool operator==(const BatterySample&, const BatterySample&) = default;
};

/// A stall interval [from_s, to_s); to_s is empty while the stall is going on.
struct StallInterval {
  double from_s = 0.0;
  std::optional<double> to_s;
  friend bool operator==(const StallInterval&, const StallInterval&) = default;
};

/// A pose sample of the recent past (for robotPose(Pos, T) with T in the past).
struct PoseSample {
  double time_s = 0.0;
  Pose2 pose;
  friend bool operator==(const PoseSample&, const PoseSample&) = default;
};

/// A detection of the victim sensor: id, position (m) and height above ground (m).
struct Detection {
  int id = 0;
  Point2 pos;
  double z_m = 0.0;
  friend bool operator==(const Detection&, const Detection&) = default;
};

/// What the elevation mapper sees ahead of the robot.
struct ElevationFlags {
  bool small_ramp = false;
  bool big_ramp = false;
  bool hole_ahead = false;
  friend bool operator==(const ElevationFlags&, const ElevationFlags&) = default;
};

/// A frontier of the explorer: id and centroid (m).
struct FrontierInfo {
  int id = 0;
  Point2 pos;
  friend bool operator==(const FrontierInfo&, const FrontierInfo&) = default;
};

/// The snapshot. Every field but time_s, robot_pose and map_path may be empty. Histories are
/// sorted by time and cover a bounded window, so the size does not grow with mission time.
struct ContextSnapshot {
  double time_s = 0.0;
  std::string map_path;                          ///< as written (absolute once resolved)
  std::shared_ptr<const world::AprioriMap> map;  ///< the loaded a priori map (shared, immutable)
  Pose2 robot_pose;
  std::vector<PoseSample> pose_history;          ///< extension: "pose_history": [[t, x, y, yaw], ...]
  std::vector<BatterySample> battery;
  std::vector<StallInterval> stalls;
  std::vector<Point2> plan;                      ///< remaining waypoints, the next unreached first
  std::vector<Detection> detections;
  std::optional<int> current_victim;
  ElevationFlags elevation;
  std::vector<Point2> critical;                  ///< critical cells known near the robot
  std::vector<FrontierInfo> frontiers;

  /// Latest battery level at or before t, or nullopt when there is no such sample.
  std::optional<double> batteryAt(double t_s) const;
  /// Whether a stall interval covers t (from <= t < to, or from <= t for an open stall).
  bool stalledAt(double t_s) const;
  /// The robot's pose at t: the current pose for t >= time_s, else the latest history sample
  /// at or before t, or nullopt.
  std::optional<Pose2> poseAt(double t_s) const;
  const Detection* detection(int id) const;
  const FrontierInfo* frontier(int id) const;
};

using SnapshotPtr = std::shared_ptr<const ContextSnapshot>;

/// Radius (m) within which a position counts as critical (critical/1): half the footprint of a
/// P2AT-class robot plus one map cell, so a frontier or waypoint touching a marked hole counts.
inline constexpr double kCriticalRadiusM = 0.5;

}  // namespace ctxsar::context
