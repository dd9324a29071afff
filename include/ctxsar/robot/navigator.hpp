#pragma once
/// @file
/// The navigator S module (paper §4.2, Table 2 module "Navigator"): plans on the robot's own
/// occupancy grid with the coarse or the fine OMPL setup (MOTION_PLANNER), follows the path
/// within MAX_SPEED and MAX_JOG, and reports stalls and planning failures as typed statuses. It
/// knows nothing about Prolog or rules: its parameters arrive as numbers and enums.

#include <array>
#include <cstdint>
#include <ctxsar/robot/laser_scan.hpp>  // Pose2D
#include <ctxsar/robot/ompl_planner.hpp>
#include <ctxsar/robot/path_follower.hpp>
#include <ctxsar/robot/path_planner.hpp>
#include <ctxsar/robot/stall_monitor.hpp>
#include <ctxsar/world/nav2_map.hpp>
#include <memory>
#include <optional>
#include <random>
#include <string_view>
#include <vector>

namespace ctxsar::robot {

/// Table 2, MOTION_PLANNER.
enum class MotionPlanner {
  Coarse,  ///< coarsePlanner: fast, wide berth (on a stall: the generic recovery, or with
           ///< stall_recovery off it replans the same way and pushes on)
  Fine,    ///< finePlanner: slow, close clearance; on a stall it backs up, remembers the spot as
           ///< an obstacle and replans around it
};
/// "coarsePlanner" / "finePlanner" (the rule language's names).
std::string_view toString(MotionPlanner planner);

/// The parameters the context layer sets (through Tc/d) each context cycle.
struct NavigatorParams {
  MotionPlanner motion_planner = MotionPlanner::Coarse;
  double max_speed_mps = 0.6;  ///< MAX_SPEED: bound on |v|
  double max_jog_radps = 0.8;  ///< MAX_JOG: bound on |ω|, the rotational speed
  /// Throws ctxsar::LogicError unless both limits are positive and finite.
  void validate() const;
};

/// Construction-time options; docs/navigation.md gives the rationale of every default.
struct NavigatorOptions {
  OmplPlannerOptions coarse = OmplPlannerOptions::coarse();
  OmplPlannerOptions fine = OmplPlannerOptions::fine();
  PathFollowerOptions follower;
  StallMonitorOptions stall;
  /// After a failed plan the navigator stands still and retries this often.
  double replan_retry_period_s = 1.0;
  /// The progress checker's recovery for every setup, as every robot stack has one (Nav2's
  /// behaviour tree: back up, spin, plan again): on a stall the coarse setup backs up
  /// (backup_distance_m, as below), turns stall_rotate_rad in place (alternating sides, at
  /// spin_speed_radps capped by max jog, for at most rotate_timeout_s) and replans from a
  /// sideways-shifted start. The fine setup keeps its own manoeuvre (below). Off: the paper's
  /// context-free robot, which does not react to a stall: the coarse setup replans the same way
  /// and pushes on, exactly as before this option existed (`--robot navigator.stall_recovery=0`).
  bool stall_recovery = true;
  /// Nav2's spin recovery turns 1.57 rad by default (nav2_behaviors' spin_dist).
  double stall_rotate_rad = 1.57;
  double rotate_timeout_s = 4.0;
  /// While stalled, the recovery of the current setup (coarse: the generic recovery, or without
  /// it a replan the same way; fine: the back-up manoeuvre) is repeated this often.
  double recovery_period_s = 3.0;
  /// Fine recovery: back up this far (or for backup_timeout_s) at backup_speed_mps (capped by
  /// max speed), then replan from a start shifted sideways by recovery_shift_m, alternating sides.
  double backup_distance_m = 0.3;
  double backup_speed_mps = 0.15;
  double backup_timeout_s = 3.0;
  double recovery_shift_m = 0.3;
  /// Fine recovery: the spot just ahead of a stall becomes a remembered obstacle of this radius
  /// (the thing the robot pushed into is often below the laser); at most max_stall_obstacles
  /// are kept (oldest forgotten first).
  double stall_obstacle_radius_m = 0.15;
  std::size_t max_stall_obstacles = 32;
  /// Failure recovery (as nav2's recovery server: clear, spin, back up), for both setups:
  /// after this many plans in a row failed from the robot's own spot (no_path_found,
  /// start_in_collision, start_off_map; a goal's own problems do not count) from within
  /// failure_radius_m of where the run of failures began, the navigator forgets its stall spots
  /// within clear_radius_m, asks for the map around it to be cleared
  /// (NavigatorOutput::clear_around_m), spins spin_rad in place at spin_speed_radps (capped by
  /// max jog; the laser then sees all around), backs up backup_distance_m and plans again.
  /// 0 failures: never.
  int recovery_after_failures = 3;
  double failure_radius_m = 0.5;
  double clear_radius_m = 1.5;
  double spin_rad = 6.2831853;
  double spin_speed_radps = 0.6;
  /// Seeds the navigator's generator, which draws one seed per planning request.
  std::uint64_t seed = 1;

  /// Validates every nested option struct and field; throws ctxsar::LogicError naming it.
  void validate() const;
};

/// What the navigator is doing.
enum class NavStatus {
  Idle,         ///< no goal
  Following,    ///< following a path (or backing up) and making progress
  GoalReached,  ///< the last waypoint was reached; the command is (0, 0) until a new goal
  Stalled,      ///< commanded motion, no progress for stall_timeout_s: the rule symbol robotStalled
  PlanFailed,   ///< the last plan failed (see NavigatorOutput::plan_status); standing still
};
std::string_view toString(NavStatus status);

/// What the navigator did this step about a stall.
enum class Recovery {
  None,
  PushReplan,      ///< coarse: replanned from where it is stuck, the same way
  BackingUp,       ///< fine: reversing away from the stall
  ShiftedReplan,   ///< replanned from a sideways-shifted start (fine: avoiding the stall spot)
  Rotating,        ///< stall recovery: turning in place after backing up
  Clearing,        ///< planning kept failing: stall spots near the robot forgotten, map cleared
  Spinning,        ///< failure recovery: turning in place
  RecoveryBackup,  ///< failure recovery: reversing before planning again
};
std::string_view toString(Recovery recovery);

/// One step's result.
struct NavigatorOutput {
  VelocityCommand command;  ///< bounded by the current NavigatorParams
  NavStatus status = NavStatus::Idle;
  PlanStatus plan_status = PlanStatus::Solved;  ///< of the last planning attempt
  Recovery recovery = Recovery::None;
  bool replanned = false;  ///< a new path was adopted in this step
  /// > 0 (on the step a failure recovery starts): the owner should clear the transient
  /// obstacles of its map within this radius of the robot (OccupancyMapper::clearAround).
  double clear_around_m = 0.0;
};

/// Running totals of the navigator's planning (for profiles and tests).
struct NavigatorStats {
  std::size_t plans = 0;         ///< planner calls
  std::size_t plans_failed = 0;  ///< calls that found no path
  std::uint64_t iterations = 0;  ///< planner iterations, summed
  /// Calls per PlanStatus, indexed by the enum's value (Solved first).
  std::array<std::size_t, 6> by_status{};
  std::size_t recoveries = 0;  ///< failure recoveries started (clear, spin, back up)
};

/// Owned and stepped by the S loop's thread; the const getters may be called concurrently with
/// each other, not with update(), setGoal() or setParams().
class Navigator {
 public:
  /// Uses OmplPlanners built from options.coarse and options.fine. Throws ctxsar::LogicError
  /// on invalid options.
  explicit Navigator(NavigatorOptions options = {});
  /// Uses the given planners (owned), e.g. fakes in tests. robot_radius_m and the like are still
  /// read from options.coarse / options.fine. Throws ctxsar::LogicError on invalid options or a
  /// null planner.
  Navigator(NavigatorOptions options, std::unique_ptr<PathPlanner> coarse,
            std::unique_ptr<PathPlanner> fine);

  /// Takes effect at the next update(). A change of motion_planner replans with the new setup.
  /// Throws ctxsar::LogicError on invalid params (the previous ones stay).
  void setParams(const NavigatorParams& params);
  const NavigatorParams& params() const { return params_; }

  /// A new goal (world frame); planned at the next update(). Throws ctxsar::LogicError when it
  /// is not finite.
  void setGoal(const Waypoint& goal);
  /// Drops the goal and the path; the next update() commands (0, 0).
  void cancel();
  std::optional<Waypoint> goal() const { return goal_; }

  /// One S step. `pose` is the robot's pose at `t_s` (simulated seconds, non-decreasing) as the
  /// simulator or the localizer feeds it back; `map` is the robot's own grid (borrowed for the
  /// call); `is_critical` marks extra cells to avoid (may be empty). Plans when needed,
  /// checks the remaining path against the map, detects stalls, runs the recovery of the current
  /// MOTION_PLANNER and returns the command. Throws ctxsar::LogicError on a non-finite pose or
  /// time, time going backwards, or a grid the planners reject (see OmplPlanner::plan).
  NavigatorOutput update(const Pose2D& pose, double t_s, const world::OccupancyGrid& map,
                         const CriticalQuery& is_critical = {});

  /// The next unreached waypoint of the current path (the rule function plan(Cur, Next)).
  std::optional<Waypoint> nextWaypoint() const { return follower_.nextWaypoint(); }
  /// The unreached part of the current path.
  std::vector<Waypoint> remainingPath() const { return follower_.remainingPath(); }
  /// The whole current path (empty without one).
  const std::vector<Waypoint>& path() const { return follower_.path(); }
  /// The setup that produced the current path.
  std::optional<MotionPlanner> pathPlanner() const { return path_planner_; }
  /// Stall facts for the Td/c layer: stalled(), lastStallTime_s(), lastEscapeTime_s(), …
  const StallMonitor& stallMonitor() const { return stall_; }
  bool stalled() const { return stall_.stalled(); }
  /// Spots remembered by the fine recovery as obstacles (world frame).
  const std::vector<Waypoint>& stallObstacles() const { return stall_obstacles_; }
  const NavigatorOutput& lastOutput() const { return last_; }
  const NavigatorStats& stats() const { return stats_; }
  const NavigatorOptions& options() const { return options_; }

 private:
  enum class Phase { Normal, BackingUp, Rotating, Spinning, RecoveryBackup };
  bool inFailureRecovery() const {
    return phase_ == Phase::Spinning || phase_ == Phase::RecoveryBackup;
  }
  bool tryPlan(const Pose2D& pose, const world::OccupancyGrid& map,
               const CriticalQuery& is_critical, bool shifted, bool same_seed,
               NavigatorOutput& out);
  bool pathBlocked(const Pose2D& pose, const world::OccupancyGrid& map,
                   const CriticalQuery& is_critical) const;
  bool nearStallObstacle(double x_m, double y_m) const;
  const OmplPlannerOptions& setupOptions() const;
  NavigatorOutput finish(NavigatorOutput out);
  /// Counts a failed plan from `pose`; starts the failure recovery when due.
  void noteFailure(const Pose2D& pose, PlanStatus status, double t_s);
  /// The failure recovery's step while it runs (spin, back up); nullopt once it is over.
  std::optional<NavigatorOutput> recoveryStep(const Pose2D& pose, double t_s, bool stalled);

  NavigatorOptions options_;
  std::unique_ptr<PathPlanner> coarse_, fine_;
  NavigatorParams params_;
  PathFollower follower_;
  StallMonitor stall_;
  std::mt19937_64 rng_;

  std::optional<Waypoint> goal_;
  std::optional<MotionPlanner> path_planner_;
  bool need_plan_ = false;
  bool plan_failed_ = false;
  double last_plan_attempt_s_ = 0.0;
  PlanStatus last_plan_status_ = PlanStatus::Solved;
  std::uint64_t last_seed_ = 0;

  bool was_stalled_ = false;
  double last_push_s_ = 0.0;
  int fine_recoveries_in_stall_ = 0;
  double last_fine_recovery_s_ = 0.0;
  int coarse_recoveries_in_stall_ = 0;  // the stall recovery's, counted apart from the fine's
  double last_coarse_recovery_s_ = 0.0;
  int shift_sign_ = 1;
  Phase phase_ = Phase::Normal;
  Pose2D backup_start_;
  double backup_start_s_ = 0.0;
  bool shifted_plan_pending_ = false;
  std::vector<Waypoint> stall_obstacles_;
  int failures_in_row_ = 0;
  Waypoint failures_from_;
  bool recovery_clear_pending_ = false;
  double spun_rad_ = 0.0;
  double last_yaw_ = 0.0;
  bool rotate_after_backup_ = false;  // the stall recovery's back-up is followed by a turn
  int rotate_sign_ = 1;
  double rotated_rad_ = 0.0;
  double rotate_start_s_ = 0.0;

  VelocityCommand last_cmd_;
  NavigatorOutput last_;
  NavigatorStats stats_;
};

}  // namespace ctxsar::robot
