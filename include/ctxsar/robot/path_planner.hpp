#pragma once
/// @file
/// The navigator's planning interface: a geometric path planner on the robot's own occupancy
/// grid. Two real implementations exist (ctxsar::robot::OmplPlanner in its coarse and fine
/// setups) plus fakes in tests, hence the small abstract interface. Frames: every coordinate is
/// in the world (map) frame, metres, as the grids of include/ctxsar/world/grid.hpp.

#include <cstdint>
#include <ctxsar/robot/laser_scan.hpp>  // Pose2D
#include <ctxsar/world/nav2_map.hpp>
#include <functional>
#include <string_view>
#include <vector>

namespace ctxsar::robot {

/// A point of a path in the world frame, metres.
struct Waypoint {
  double x_m = 0.0;
  double y_m = 0.0;
  friend bool operator==(const Waypoint&, const Waypoint&) = default;
};

/// An optional per-point query "must the robot never be here?" (holes, stairs marked critical by
/// the elevation mapper). Called with the centre of grid cells, world frame, metres; it must be
/// a pure function of its arguments for the duration of one plan() call. Empty = nothing critical.
using CriticalQuery = std::function<bool(double x_m, double y_m)>;

/// The typed outcome of a planning request (cf. OMPL's PlannerStatus, Nav2's
/// NoValidPathCouldBeFound). Only Solved carries a path. Callers recover from every other value;
/// none of them is an exception.
enum class PlanStatus {
  Solved,            ///< a collision-free path from start to goal
  StartOffMap,       ///< the start lies outside the grid
  StartInCollision,  ///< the robot's footprint at the start overlaps an obstacle or critical cell
  GoalOffMap,        ///< the goal lies outside the grid
  GoalInCollision,   ///< the footprint at the goal overlaps an obstacle or critical cell
  NoPathFound,       ///< the planner exhausted its iteration budget without a path
};

/// "solved", "start_off_map", "start_in_collision", "goal_off_map", "goal_in_collision",
/// "no_path_found".
std::string_view toString(PlanStatus status);

/// One planning query. The grid itself is passed to plan() by reference.
struct PlanRequest {
  Pose2D start;               ///< the robot's pose (yaw is ignored by the geometric planners)
  Waypoint goal;              ///< where the path must end
  CriticalQuery is_critical;  ///< extra cells to avoid (optional)
  /// Seeds every random choice of this query: the same seed, map and request give the same
  /// path, in any process and in any order of calls.
  std::uint64_t seed = 1;
};

/// What plan() returns.
struct PlanResult {
  PlanStatus status = PlanStatus::NoPathFound;
  /// Solved: the path from the start position to the goal (first point = start, last = goal),
  /// densified so that consecutive waypoints are at most the planner's waypoint spacing apart.
  /// Empty otherwise.
  std::vector<Waypoint> path;
  double length_m = 0.0;         ///< polyline length of `path`
  double min_clearance_m = 0.0;  ///< smallest obstacle clearance along `path` (see ClearanceField)
  std::uint64_t iterations = 0;  ///< planner iterations spent (all attempts)
  /// Search boxes tried (each with its own clearance field): OmplPlanner tries a wider box
  /// after a failed one unless the failure shows that no wider box can succeed.
  std::uint32_t attempts = 0;
};

/// A geometric planner on an occupancy grid. plan() is const and thread-safe for the
/// implementations in ctxsar (each call builds its own search structures).
class PathPlanner {
 public:
  virtual ~PathPlanner() = default;
  /// Plans on `map` (borrowed for the duration of the call). Returns a typed status; throws
  /// ctxsar::LogicError only on misuse (an empty grid, a non-finite start or goal, a map too
  /// coarse for the robot's footprint — see the implementation).
  virtual PlanResult plan(const world::OccupancyGrid& map, const PlanRequest& request) const = 0;
  /// A short name for logs ("coarse", "fine", …).
  virtual std::string_view name() const = 0;
};

/// Length of a polyline, metres (0 for fewer than two points).
double pathLength(const std::vector<Waypoint>& path);

}  // namespace ctxsar::robot
