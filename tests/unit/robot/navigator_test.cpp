#include <gtest/gtest.h>

#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/navigator.hpp>
#include <functional>

#include "planner_test_grids.hpp"

namespace ctxsar::robot {
namespace {

using testing::addBorder;
using testing::fillRect;
using testing::firstCrossing;
using testing::makeGrid;
using world::OccupancyGrid;

/// Unicycle kinematics over dt; `blocked(next)` vetoes a move (the test's "physics").
Pose2D integrate(const Pose2D& p, const VelocityCommand& c, double dt,
                 const std::function<bool(const Pose2D&)>& blocked = {}) {
  Pose2D q = p;
  q.yaw_rad = std::remainder(p.yaw_rad + c.omega_radps * dt, 2 * M_PI);
  const double mid = p.yaw_rad + 0.5 * c.omega_radps * dt;
  q.x_m += c.v_mps * dt * std::cos(mid);
  q.y_m += c.v_mps * dt * std::sin(mid);
  if (blocked && blocked(q)) {
    Pose2D turned = p;  // stuck: it may still turn on the spot
    turned.yaw_rad = q.yaw_rad;
    return turned;
  }
  return q;
}

OccupancyGrid room() {
  auto g = makeGrid(10.0, 6.0, 0.05);
  addBorder(g);
  return g;
}

struct Trace {
  std::vector<NavigatorOutput> outputs;
  std::vector<Pose2D> poses;
  Pose2D final_pose;
  bool reached = false;
  double reached_at_s = -1;
  bool count(NavStatus s) const {
    for (const auto& o : outputs)
      if (o.status == s) return true;
    return false;
  }
  bool any(Recovery r) const {
    for (const auto& o : outputs)
      if (o.recovery == r) return true;
    return false;
  }
};

/// Runs the navigator at 10 Hz; `each_step(t)` may change params or the map.
Trace run(Navigator& nav, Pose2D pose, OccupancyGrid& map, double duration_s,
          const std::function<bool(const Pose2D&)>& blocked = {},
          const std::function<void(double, Navigator&)>& each_step = {}) {
  Trace trace;
  const double dt = 0.1;
  for (int k = 0; k * dt < duration_s; ++k) {
    const double t = k * dt;
    if (each_step) each_step(t, nav);
    const auto out = nav.update(pose, t, map);
    trace.outputs.push_back(out);
    trace.poses.push_back(pose);
    EXPECT_LE(std::abs(out.command.v_mps), nav.params().max_speed_mps + 1e-12);
    EXPECT_LE(std::abs(out.command.omega_radps), nav.params().max_jog_radps + 1e-12);
    if (out.status == NavStatus::GoalReached) {
      trace.reached = true;
      trace.reached_at_s = t;
      break;
    }
    pose = integrate(pose, out.command, dt, blocked);
  }
  trace.final_pose = pose;
  return trace;
}

TEST(Navigator, DrivesToTheGoalAroundAWallWithinItsLimits) {
  auto map = room();
  fillRect(map, 4.9, 0.0, 5.1, 4.0);  // a wall from the bottom, pass at the top
  for (auto setup : {MotionPlanner::Coarse, MotionPlanner::Fine}) {
    Navigator nav;
    nav.setParams({setup, 0.5, 0.7});
    nav.setGoal({8.5, 1.5});
    const auto trace = run(nav, {1.5, 1.5, 0.0}, map, 120.0);
    SCOPED_TRACE(std::string(toString(setup)));
    ASSERT_TRUE(trace.reached);
    EXPECT_EQ(trace.outputs.front().status, NavStatus::Following);
    EXPECT_TRUE(trace.outputs.front().replanned);
    EXPECT_EQ(nav.pathPlanner(), setup);
    EXPECT_FALSE(trace.count(NavStatus::Stalled));
    EXPECT_NEAR(trace.final_pose.x_m, 8.5, 0.2);
    EXPECT_NEAR(trace.final_pose.y_m, 1.5, 0.2);
    // The robot's own trajectory never entered the wall.
    std::vector<Waypoint> driven;
    for (const auto& p : trace.poses) driven.push_back({p.x_m, p.y_m});
    EXPECT_EQ(firstCrossing(map, driven), "");
    // Reaching the goal is sticky until a new goal.
    EXPECT_EQ(nav.update(trace.final_pose, 200.0, map).status, NavStatus::GoalReached);
    EXPECT_EQ(nav.lastOutput().command, VelocityCommand{});
  }
}

TEST(Navigator, NextWaypointIsOnThePlanAndAhead) {
  auto map = room();
  Navigator nav;
  EXPECT_FALSE(nav.nextWaypoint().has_value());
  nav.setGoal({8.0, 3.0});
  Pose2D pose{1.0, 3.0, 0.0};
  nav.update(pose, 0.0, map);
  ASSERT_TRUE(nav.nextWaypoint().has_value());
  const auto first = *nav.nextWaypoint();
  EXPECT_EQ(first, nav.path()[1]);
  EXPECT_EQ(nav.remainingPath().back(), (Waypoint{8.0, 3.0}));
  for (int k = 1; k <= 40; ++k) pose = integrate(pose, nav.update(pose, k * 0.1, map).command, 0.1);
  ASSERT_TRUE(nav.nextWaypoint().has_value());
  EXPECT_GT(nav.nextWaypoint()->x_m, first.x_m);  // it moved on along the path
  EXPECT_GT(nav.nextWaypoint()->x_m, pose.x_m);   // and is ahead of the robot
  EXPECT_LT(nav.remainingPath().size(), nav.path().size() - 1);
}

TEST(Navigator, PlanningFailuresAreTypedAndRetriedPeriodically) {
  auto map = room();
  fillRect(map, 4.9, 0.0, 5.1, 6.0);  // no way across
  Navigator nav;
  nav.setGoal({8.0, 3.0});
  auto out = nav.update({1.0, 3.0, 0.0}, 0.0, map);
  EXPECT_EQ(out.status, NavStatus::PlanFailed);
  EXPECT_EQ(out.plan_status, PlanStatus::NoPathFound);
  EXPECT_EQ(out.command, VelocityCommand{});
  EXPECT_TRUE(nav.path().empty());

  nav.setGoal({5.0, 3.0});  // inside the wall
  out = nav.update({1.0, 3.0, 0.0}, 0.1, map);
  EXPECT_EQ(out.status, NavStatus::PlanFailed);
  EXPECT_EQ(out.plan_status, PlanStatus::GoalInCollision);

  nav.setGoal({3.0, 3.0});
  out = nav.update({4.8, 3.0, 0.0}, 0.2, map);  // the robot overlaps the wall
  EXPECT_EQ(out.plan_status, PlanStatus::StartInCollision);
  EXPECT_EQ(out.status, NavStatus::PlanFailed);
}

/// A planner that fails a given number of times, then returns a straight line.
class FlakyPlanner final : public PathPlanner {
 public:
  explicit FlakyPlanner(int failures) : failures_(failures) {}
  PlanResult plan(const world::OccupancyGrid&, const PlanRequest& r) const override {
    ++calls;
    seeds.push_back(r.seed);
    PlanResult result;
    if (calls <= failures_) return result;  // NoPathFound
    result.status = PlanStatus::Solved;
    result.path = {{r.start.x_m, r.start.y_m}, {r.goal.x_m, r.goal.y_m}};
    return result;
  }
  std::string_view name() const override { return "flaky"; }
  mutable int calls = 0;
  mutable std::vector<std::uint64_t> seeds;

 private:
  int failures_;
};

TEST(Navigator, FailedPlansAreRetriedAfterTheRetryPeriodOnly) {
  auto map = room();
  auto coarse = std::make_unique<FlakyPlanner>(2);
  auto* planner = coarse.get();
  Navigator nav({}, std::move(coarse), std::make_unique<FlakyPlanner>(0));
  nav.setGoal({8.0, 3.0});
  const Pose2D pose{1.0, 3.0, 0.0};
  EXPECT_EQ(nav.update(pose, 0.0, map).status, NavStatus::PlanFailed);
  EXPECT_EQ(nav.update(pose, 0.5, map).status, NavStatus::PlanFailed);
  EXPECT_EQ(planner->calls, 1);  // 1 s retry period
  EXPECT_EQ(nav.update(pose, 1.0, map).status, NavStatus::PlanFailed);
  EXPECT_EQ(planner->calls, 2);
  const auto out = nav.update(pose, 2.0, map);
  EXPECT_EQ(planner->calls, 3);
  EXPECT_EQ(out.status, NavStatus::Following);
  EXPECT_GT(out.command.v_mps, 0.0);
  // One fresh seed per request, from the navigator's seeded generator.
  EXPECT_NE(planner->seeds[0], planner->seeds[1]);
}

TEST(Navigator, RepeatedFailuresFromOneSpotClearSpinBackUpAndPlanAgain) {
  // nav2-style recovery: after 3 failed plans in a row from one spot the navigator asks for its
  // map to be cleared around it, turns a full circle in place, backs up and plans again, even
  // across new goals (the robot's spot is what fails, not the goal).
  auto map = room();
  auto coarse = std::make_unique<FlakyPlanner>(3);
  auto* planner = coarse.get();
  Navigator nav({}, std::move(coarse), std::make_unique<FlakyPlanner>(0));
  nav.setGoal({8.0, 3.0});
  double cleared = 0.0, turned = 0.0, reversed = 0.0;
  bool new_goal_given = false;
  const Trace trace = run(nav, {2.0, 3.0, 0.0}, map, 40.0, {}, [&](double t, Navigator& n) {
    if (t > 1.55 && !new_goal_given) {  // after the second failure: a new goal, as a mission does
      n.setGoal({8.0, 2.5});
      new_goal_given = true;
    }
  });
  for (const auto& o : trace.outputs) {
    cleared = std::max(cleared, o.clear_around_m);
    if (o.recovery == Recovery::Spinning || o.recovery == Recovery::Clearing) {
      EXPECT_EQ(o.command.v_mps, 0.0);
      turned += o.command.omega_radps * 0.1;
    }
    if (o.recovery == Recovery::RecoveryBackup) reversed -= o.command.v_mps * 0.1;
  }
  EXPECT_EQ(nav.stats().recoveries, 1u);
  EXPECT_DOUBLE_EQ(cleared, nav.options().clear_radius_m);
  EXPECT_GE(turned, 2 * M_PI - 0.1);
  EXPECT_NEAR(reversed, nav.options().backup_distance_m, 0.02);
  EXPECT_EQ(planner->calls, 4);  // 3 failures, then the plan after the recovery
  EXPECT_TRUE(trace.reached);
  // Two failures and a success do not trigger it (FailedPlansAreRetriedAfterTheRetryPeriodOnly).
}

TEST(Navigator, SwitchingTheMotionPlannerReplansWithTheOtherSetup) {
  auto map = room();
  Navigator nav;
  nav.setGoal({8.0, 3.0});
  Pose2D pose{1.0, 3.0, 0.0};
  auto out = nav.update(pose, 0.0, map);
  EXPECT_EQ(nav.pathPlanner(), MotionPlanner::Coarse);
  pose = integrate(pose, out.command, 0.1);
  out = nav.update(pose, 0.1, map);
  EXPECT_FALSE(out.replanned);
  nav.setParams({MotionPlanner::Fine, 0.2, 0.3});
  out = nav.update(pose, 0.2, map);
  EXPECT_TRUE(out.replanned);
  EXPECT_EQ(nav.pathPlanner(), MotionPlanner::Fine);
  EXPECT_LE(out.command.v_mps, 0.2);
  EXPECT_THROW(nav.setParams({MotionPlanner::Fine, -1.0, 0.3}), LogicError);
  EXPECT_EQ(nav.params().max_speed_mps, 0.2);  // unchanged
}

TEST(Navigator, ReplansWhenTheMapBlocksThePath) {
  auto map = room();
  Navigator nav;
  nav.setGoal({8.5, 3.0});
  Pose2D pose{1.0, 3.0, 0.0};
  bool blocked_once = false;
  const auto trace = run(nav, pose, map, 120.0, {}, [&](double t, Navigator&) {
    if (t >= 2.0 && !blocked_once) {      // a newly mapped wall across the straight path
      fillRect(map, 5.9, 1.5, 6.1, 6.0);  // leaves a 1.45 m pass at the bottom
      blocked_once = true;
    }
  });
  ASSERT_TRUE(trace.reached);
  int replans = 0;
  for (const auto& o : trace.outputs) replans += o.replanned ? 1 : 0;
  EXPECT_GE(replans, 2);
  std::vector<Waypoint> driven;
  for (const auto& p : trace.poses) driven.push_back({p.x_m, p.y_m});
  EXPECT_EQ(firstCrossing(map, driven), "");
}

/// Invisible rubble (not in the robot's map) at (5, 3): the robot's centre cannot come within
/// 0.4 m of it (0.25 m radius + 0.15 m rubble).
bool hitsRubble(const Pose2D& p) { return std::hypot(p.x_m - 5.0, p.y_m - 3.0) < 0.4; }

TEST(Navigator, StallIsDetectedFromTheFedBackPose) {
  auto map = room();
  NavigatorOptions options;
  options.stall_recovery = false;  // stays at the rubble, so that the stall lasts
  Navigator nav(options);
  nav.setParams({MotionPlanner::Coarse, 0.5, 0.8});
  nav.setGoal({9.0, 3.0});
  const auto trace = run(nav, {1.0, 3.0, 0.0}, map, 20.0, hitsRubble);
  EXPECT_FALSE(trace.reached);
  ASSERT_TRUE(nav.stalled());
  ASSERT_TRUE(nav.stallMonitor().lastStallTime_s().has_value());
  // It reaches the rubble after ~ (5 - 0.4 - 1) / 0.5 = 7.2 s and declares the stall 3 s later.
  EXPECT_NEAR(*nav.stallMonitor().lastStallTime_s(), 7.2 + 3.0, 1.0);
  EXPECT_EQ(nav.stallMonitor().stallCount(), 1);
  // Before the stall it was following, never stalled.
  for (const auto& o : trace.outputs) {
    if (o.status == NavStatus::Stalled) break;
    EXPECT_EQ(o.status, NavStatus::Following);
  }
}

// The paper's context-free robot (stall recovery off) "does not react": it pushes on.
TEST(Navigator, WithoutStallRecoveryCoarseKeepsPushingIntoWhatStalledIt) {
  auto map = room();
  NavigatorOptions options;
  options.stall_recovery = false;
  Navigator nav(options);
  nav.setParams({MotionPlanner::Coarse, 0.5, 0.8});
  nav.setGoal({9.0, 3.0});
  const auto trace = run(nav, {1.0, 3.0, 0.0}, map, 40.0, hitsRubble);
  EXPECT_FALSE(trace.reached);
  EXPECT_TRUE(trace.any(Recovery::PushReplan));
  EXPECT_FALSE(trace.any(Recovery::BackingUp));
  EXPECT_TRUE(nav.stalled());
  int pushes = 0;
  for (const auto& o : trace.outputs) {
    pushes += o.recovery == Recovery::PushReplan ? 1 : 0;
    EXPECT_GE(o.command.v_mps, 0.0);  // never reverses
  }
  EXPECT_GE(pushes, 5);                                // every recovery_period_s while stuck
  EXPECT_GT(trace.outputs.back().command.v_mps, 0.0);  // still pushing forward
  EXPECT_TRUE(nav.stallObstacles().empty());
}

// The progress checker's recovery (on by default), whatever the rules: back up, turn in place,
// replan from a shifted start; never a push into the same spot.
TEST(Navigator, CoarseStallRecoveryBacksUpTurnsAndReplans) {
  auto map = room();
  Navigator nav;
  ASSERT_TRUE(nav.options().stall_recovery);
  nav.setParams({MotionPlanner::Coarse, 0.5, 0.8});
  nav.setGoal({9.0, 3.0});
  const auto trace = run(nav, {1.0, 3.0, 0.0}, map, 40.0, hitsRubble);
  EXPECT_FALSE(trace.any(Recovery::PushReplan));
  EXPECT_TRUE(trace.any(Recovery::BackingUp));
  EXPECT_TRUE(trace.any(Recovery::Rotating));
  EXPECT_TRUE(trace.any(Recovery::ShiftedReplan));
  // The manoeuvre in order: reverse straight, then turn in place within max jog, then replan.
  std::vector<Recovery> order;
  for (const auto& o : trace.outputs) {
    if (o.recovery == Recovery::BackingUp) {
      EXPECT_LT(o.command.v_mps, 0.0);
      EXPECT_EQ(o.command.omega_radps, 0.0);
    }
    if (o.recovery == Recovery::Rotating) {
      EXPECT_EQ(o.command.v_mps, 0.0);
      EXPECT_GT(std::abs(o.command.omega_radps), 0.0);
      EXPECT_LE(std::abs(o.command.omega_radps), 0.8 + 1e-12);
    }
    if (o.recovery != Recovery::None && (order.empty() || order.back() != o.recovery))
      order.push_back(o.recovery);
  }
  ASSERT_GE(order.size(), 3u);
  EXPECT_EQ(order[0], Recovery::BackingUp);
  EXPECT_EQ(order[1], Recovery::Rotating);
  EXPECT_EQ(order[2], Recovery::ShiftedReplan);
  // The coarse setup remembers no stall spot: that stays the fine planner's manoeuvre.
  EXPECT_TRUE(nav.stallObstacles().empty());
}

TEST(Navigator, FineBacksUpAndReplansAroundTheStallSpot) {
  auto map = room();
  Navigator nav;
  nav.setParams({MotionPlanner::Coarse, 0.5, 0.8});
  nav.setGoal({9.0, 3.0});
  // The rule "robotStalled → MOTION_PLANNER = finePlanner", at low speed, one cycle late.
  bool switched = false;
  const auto trace = run(nav, {1.0, 3.0, 0.0}, map, 120.0, hitsRubble, [&](double, Navigator& n) {
    if (!switched && n.stalled()) {
      n.setParams({MotionPlanner::Fine, 0.2, 0.4});
      switched = true;
    }
  });
  ASSERT_TRUE(switched);
  EXPECT_TRUE(trace.any(Recovery::BackingUp));
  EXPECT_TRUE(trace.any(Recovery::ShiftedReplan));
  bool reversed = false;
  for (const auto& o : trace.outputs)
    if (o.recovery == Recovery::BackingUp) {
      reversed = true;
      EXPECT_LT(o.command.v_mps, 0.0);
      EXPECT_EQ(o.command.omega_radps, 0.0);
    }
  EXPECT_TRUE(reversed);
  ASSERT_FALSE(nav.stallObstacles().empty());
  EXPECT_NEAR(nav.stallObstacles().front().x_m, 5.0, 0.15);
  EXPECT_NEAR(nav.stallObstacles().front().y_m, 3.0, 0.15);
  ASSERT_TRUE(trace.reached);
  EXPECT_FALSE(nav.stalled());
  ASSERT_TRUE(nav.stallMonitor().lastEscapeTime_s().has_value());
  EXPECT_GT(*nav.stallMonitor().lastEscapeTime_s(), *nav.stallMonitor().lastStallTime_s());
}

TEST(Navigator, SameSeedSameInputsGiveTheSameCommands) {
  auto map = room();
  fillRect(map, 4.9, 0.0, 5.1, 4.0);
  std::vector<std::vector<NavigatorOutput>> runs;
  for (int i = 0; i < 2; ++i) {
    NavigatorOptions options;
    options.seed = 99;
    Navigator nav(options);
    nav.setParams({MotionPlanner::Fine, 0.5, 0.7});
    nav.setGoal({8.5, 1.5});
    runs.push_back(run(nav, {1.5, 1.5, 0.0}, map, 60.0).outputs);
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t k = 0; k < runs[0].size(); ++k)
    EXPECT_EQ(runs[0][k].command, runs[1][k].command) << k;
}

TEST(Navigator, RejectsNonsenseOptions) {
  NavigatorOptions o;
  o.stall.stall_timeout_s = 0.0;
  EXPECT_THROW(Navigator{o}, LogicError);
  o = {};
  o.backup_speed_mps = std::nan("");
  EXPECT_THROW(Navigator{o}, LogicError);
  o = {};
  o.fine.robot_radius_m = 0.0;
  EXPECT_THROW(Navigator{o}, LogicError);
  EXPECT_THROW(Navigator({}, nullptr, std::make_unique<FlakyPlanner>(0)), LogicError);
  Navigator nav;
  EXPECT_THROW(nav.setGoal({std::nan(""), 0.0}), LogicError);
  auto map = room();
  EXPECT_THROW(nav.update({0, 0, 0}, std::nan(""), map), LogicError);
  nav.update({1, 1, 0}, 1.0, map);
  EXPECT_THROW(nav.update({1, 1, 0}, 0.5, map), LogicError);  // time went backwards
}

TEST(Navigator, IdleWithoutAGoalAndAfterCancel) {
  auto map = room();
  Navigator nav;
  EXPECT_EQ(nav.update({1, 1, 0}, 0.0, map).status, NavStatus::Idle);
  nav.setGoal({8.0, 3.0});
  EXPECT_EQ(nav.update({1, 3, 0}, 0.1, map).status, NavStatus::Following);
  nav.cancel();
  const auto out = nav.update({1, 3, 0}, 0.2, map);
  EXPECT_EQ(out.status, NavStatus::Idle);
  EXPECT_EQ(out.command, VelocityCommand{});
  EXPECT_FALSE(nav.goal().has_value());
  EXPECT_EQ(toString(NavStatus::Stalled), "stalled");
  EXPECT_EQ(toString(MotionPlanner::Fine), "finePlanner");
}

}  // namespace
}  // namespace ctxsar::robot
