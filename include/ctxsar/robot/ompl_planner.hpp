#pragma once
/// @file
/// The navigator's two OMPL setups (Table 2, MOTION_PLANNER ∈ {coarsePlanner, finePlanner}).
/// OMPL stays behind this header (pimpl-free: the planner keeps only its options and builds the
/// OMPL objects inside each plan() call). docs/navigation.md explains every default.

#include <cstdint>
#include <ctxsar/robot/clearance_field.hpp>
#include <ctxsar/robot/path_planner.hpp>
#include <string_view>

namespace ctxsar::robot {

/// Which search an OmplPlanner runs.
enum class OmplSetup {
  /// RRTConnect in R², stops at the first solution, then shortcut + vertex reduction.
  Coarse,
  /// RRT* in R² with a path-length + clearance objective, spends its whole iteration budget
  /// improving the path, then cost-aware shortcutting.
  Fine,
};

/// Construction-time options of one setup. Use coarse() / fine() for the shipped defaults.
struct OmplPlannerOptions {
  OmplSetup setup = OmplSetup::Coarse;
  /// Radius of the robot's circular footprint. A state is in collision when its clearance is
  /// below this; the start and the goal must be at least this far from obstacles.
  double robot_radius_m = 0.25;
  /// Extra clearance demanded on top of robot_radius_m away from the start and the goal (the
  /// "inflation" of a costmap). Near the start or the goal the requirement relaxes to what
  /// those points have, so a robot standing close to a wall, or in a doorway, can leave it.
  double inflation_m = 0.30;
  /// Within this distance of the start and of the goal the requirement is only the clearance
  /// those points have (at least the footprint); beyond, it ramps up at 1 m per metre. Without
  /// it a robot that reached a 1.4 m doorway could never plan out of it with the coarse setup.
  double release_m = 1.0;
  /// Distance between collision checks along a motion, in cells of the map. Clamped at plan time
  /// so that no motion between two valid states can cross an obstacle cell (see plan()).
  double check_step_cells = 1.0;
  /// Planner iterations (termination-condition evaluations) per attempt: the deterministic
  /// budget. Coarse stops earlier at its first solution; Fine stops earlier when its best cost
  /// has converged (converged_iterations).
  std::uint64_t max_iterations = 200000;
  /// Fine only: once a solution exists, the search stops when its cost has not improved by
  /// more than converged_fraction in this many iterations (0: always spend max_iterations).
  /// Counted in iterations, so still deterministic.
  std::uint64_t converged_iterations = 0;
  double converged_fraction = 0.01;
  /// Longest motion added to a tree in one step (OMPL's "range").
  double range_m = 4.0;
  /// Fine only: RRT*'s rewiring factor (OMPL's setRewireFactor). RRT* connects each new vertex
  /// to its k = k_rrt ln(n) nearest vertices with k_rrt = factor * 2^(d+1) e (1 + 1/d); OMPL's
  /// default 1.1 makes that ~220 neighbours in a 2000-vertex tree, each priced and sorted every
  /// iteration. 0.15 gives ~30 (k_rrt ≈ 4.9, just above Karaman & Frazzoli's e (1 + 1/d) ≈ 4.1
  /// for asymptotic optimality in the plane). docs/navigation.md.
  double rewire_factor = 0.15;
  /// Fine only: probability of sampling the goal (done by ctxsar's own seeded sampler).
  double goal_bias = 0.05;
  /// Fine only: cost per metre is 1 + clearance_weight_m / clearance (clearance floored at
  /// 1 cm), so a metre at 0.3 m from a wall costs (1 + w/0.3) while open space costs ~1.
  double clearance_weight_m = 0.3;
  /// Sampling is restricted to the bounding box of start and goal grown by this margin (clipped
  /// to the grid); when that fails, one more attempt samples the box grown by
  /// max(40 m, 3 × this) instead. <= 0: the whole grid.
  double planning_margin_m = 15.0;
  /// Consecutive waypoints of the returned path are at most this far apart.
  double waypoint_spacing_m = 1.0;
  /// Which cells are obstacles (unknown free by default: plans run into the unexplored).
  ClearanceFieldOptions cells;

  /// RRTConnect, 0.30 m inflation, checks every cell, 200 000 iterations, 4 m range.
  static OmplPlannerOptions coarse();
  /// RRT*, 0.05 m inflation, checks every quarter cell, 2 000 iterations, 1.5 m range, 6 m box,
  /// 0.5 m waypoints.
  static OmplPlannerOptions fine();

  /// Throws ctxsar::LogicError naming the first field that is non-finite or out of range.
  void validate() const;
};

/// A PathPlanner running one OMPL setup on a ClearanceField of the request's grid.
///
/// Determinism: every random draw comes from generators seeded from PlanRequest::seed (ctxsar's
/// own state sampler and path simplifier seed OMPL's RNG instances locally), and the search stops
/// on an iteration count, never on wall time. The same (seed, map, request, options) therefore
/// give the same path in any process and in any order of calls; OMPL's process-wide
/// RNG::setSeed is not needed (see seedOmplProcessOnce()).
///
/// plan() is const and thread-safe: it builds its own OMPL objects each call.
class OmplPlanner final : public PathPlanner {
 public:
  /// Validates the options (throws ctxsar::LogicError) and sets OMPL's log level to WARN.
  explicit OmplPlanner(OmplPlannerOptions options);

  /// Status checks first, in this order: StartOffMap, StartInCollision, GoalOffMap,
  /// GoalInCollision (clearance below robot_radius_m); then a reachability check (an
  /// 8-connected chain of cells meeting the clearance requirement must link start and goal,
  /// else NoPathFound with no iterations spent); then the search. The clearance field is built
  /// per attempt on the search box only (plus a 2 m pad). Throws
  /// ctxsar::LogicError on an empty or inconsistent grid, a non-finite start or goal, or a grid
  /// so coarse that no check step guarantees that motions never cross an obstacle cell
  /// (robot_radius_m <= 0.92 * resolution).
  PlanResult plan(const world::OccupancyGrid& map, const PlanRequest& request) const override;
  std::string_view name() const override;
  const OmplPlannerOptions& options() const { return options_; }

  /// Plans on a field built by the caller (e.g. reused across several queries on one map).
  /// `field` must use options().cells and already include the request's critical cells;
  /// request.is_critical is ignored here.
  PlanResult plan(const ClearanceField& field, const PlanRequest& request) const;

  /// An axis-aligned box of the world frame (m): where one attempt samples.
  struct Box {
    double x0, y0, x1, y1;
  };

 private:
  /// One attempt: the status checks, the reachability check, then the OMPL search in `box`.
  /// Sets `enclosed` when the reachability check found the start's cells walled in inside the
  /// box without the goal, so that a wider box cannot succeed either.
  PlanResult planInBox(const ClearanceField& field, const PlanRequest& request, const Box& box,
                       std::size_t attempt, bool& enclosed) const;

  OmplPlannerOptions options_;
};

/// Calls ompl::RNG::setSeed(seed) the first time it is called in the process and returns true;
/// later calls do nothing and return false. OMPL 1.5's seed is process-wide and only takes
/// effect before the first OMPL RNG exists, so a mission calls this once, first thing in main.
/// ctxsar's planners do not depend on it (see OmplPlanner); it only makes OMPL-internal choices
/// that never reach a path (e.g. GNAT's tree layout) repeatable. Thread-safe.
bool seedOmplProcessOnce(std::uint32_t seed);

}  // namespace ctxsar::robot
