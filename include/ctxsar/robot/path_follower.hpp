#pragma once
/// @file
/// Pure-pursuit path following for a differential-drive robot: turns a path into (v, ω)
/// commands bounded by the navigator's MAX_SPEED and MAX_JOG (Table 2), tracks which waypoints
/// have been reached and answers "what is the next waypoint" (the rule function plan(Cur, Next)).

#include <cstddef>
#include <ctxsar/robot/laser_scan.hpp>  // Pose2D
#include <ctxsar/robot/path_planner.hpp>
#include <optional>
#include <vector>

namespace ctxsar::robot {

/// A differential-drive velocity command in the robot frame.
struct VelocityCommand {
  double v_mps = 0.0;        ///< forward speed (negative: backwards)
  double omega_radps = 0.0;  ///< yaw rate, counter-clockwise positive
  friend bool operator==(const VelocityCommand&, const VelocityCommand&) = default;
};

/// Construction-time options; docs/navigation.md gives the rationale of every default.
struct PathFollowerOptions {
  double lookahead_m = 0.6;           ///< pure-pursuit carrot distance along the path
  double waypoint_tolerance_m = 0.3;  ///< an intermediate waypoint this close counts as reached
  double goal_tolerance_m = 0.15;     ///< the last waypoint this close: goal reached
  /// Heading error (to the carrot) above which the robot turns on the spot (v = 0).
  double rotate_in_place_rad = 0.8;
  /// Yaw-rate gain when turning on the spot: ω = gain * heading error, capped at max jog.
  double heading_gain_per_s = 2.0;
  /// Within this distance of the goal the speed ramps down linearly to min_approach_speed_mps.
  double approach_distance_m = 0.8;
  double min_approach_speed_mps = 0.05;

  /// Throws ctxsar::LogicError naming the first non-finite or out-of-range field
  /// (tolerances, lookahead, gains > 0; goal_tolerance_m <= waypoint_tolerance_m;
  /// rotate_in_place_rad in (0, π]).
  void validate() const;
};

/// Owned and called by the S loop's thread; const members may be called concurrently with each
/// other, not with setPath()/update().
///
/// Interpretation of the limits: MAX_SPEED bounds |v| (m/s); MAX_JOG bounds |ω| (rad/s), the
/// robot's rotational speed ("jog" = how fast it swings its heading). When the pure-pursuit arc
/// needs more yaw rate than max jog allows, v is reduced so the robot stays on the same arc
/// (curvature is preserved) — the command never exceeds either bound.
class PathFollower {
 public:
  /// Validates the options (throws ctxsar::LogicError).
  explicit PathFollower(PathFollowerOptions options = {});

  /// Starts following `path` (world frame; the first point is usually the robot's position).
  /// An empty path clears. Waypoint 0 is considered reached already when the path has more than
  /// one point.
  void setPath(std::vector<Waypoint> path);
  void clear() { setPath({}); }

  /// Marks waypoints reached from `pose` and returns the command. (0, 0) once the goal is reached
  /// or without a path. Throws ctxsar::LogicError when max_speed_mps or max_jog_radps is not
  /// positive and finite, or the pose is not finite.
  VelocityCommand update(const Pose2D& pose, double max_speed_mps, double max_jog_radps);

  bool hasPath() const { return !path_.empty(); }
  /// True once the last waypoint has been reached (stays true until setPath()).
  bool goalReached() const { return goal_reached_; }
  /// The first waypoint not yet reached; nullopt without a path or once the goal is reached.
  std::optional<Waypoint> nextWaypoint() const;
  /// Index into path() of nextWaypoint() (path().size() when there is none).
  std::size_t nextWaypointIndex() const { return next_; }
  /// The waypoints not yet reached, in order (empty when the goal is reached).
  std::vector<Waypoint> remainingPath() const;
  const std::vector<Waypoint>& path() const { return path_; }
  const PathFollowerOptions& options() const { return options_; }

 private:
  void advance(const Pose2D& pose);
  Waypoint carrot(const Pose2D& pose) const;

  PathFollowerOptions options_;
  std::vector<Waypoint> path_;
  std::size_t next_ = 0;
  bool goal_reached_ = false;
};

}  // namespace ctxsar::robot
