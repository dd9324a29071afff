#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/path_follower.hpp>

namespace ctxsar::robot {
namespace {

/// Unicycle kinematics, exact for a constant command over dt.
Pose2D integrate(const Pose2D& p, const VelocityCommand& c, double dt) {
  Pose2D q = p;
  if (std::abs(c.omega_radps) < 1e-9) {
    q.x_m += c.v_mps * dt * std::cos(p.yaw_rad);
    q.y_m += c.v_mps * dt * std::sin(p.yaw_rad);
  } else {
    const double r = c.v_mps / c.omega_radps;
    const double yaw = p.yaw_rad + c.omega_radps * dt;
    q.x_m += r * (std::sin(yaw) - std::sin(p.yaw_rad));
    q.y_m -= r * (std::cos(yaw) - std::cos(p.yaw_rad));
    q.yaw_rad = std::remainder(yaw, 2 * M_PI);
  }
  return q;
}

/// An L: 6 m east, then 4 m north, waypoints every metre.
std::vector<Waypoint> lPath() {
  std::vector<Waypoint> path;
  for (int i = 0; i <= 6; ++i) path.push_back({static_cast<double>(i), 0.0});
  for (int j = 1; j <= 4; ++j) path.push_back({6.0, static_cast<double>(j)});
  return path;
}

double segmentDistance(const Pose2D& p, Waypoint a, Waypoint b) {
  const double sx = b.x_m - a.x_m, sy = b.y_m - a.y_m;
  const double t =
      std::clamp(((p.x_m - a.x_m) * sx + (p.y_m - a.y_m) * sy) / (sx * sx + sy * sy), 0.0, 1.0);
  return std::hypot(p.x_m - a.x_m - t * sx, p.y_m - a.y_m - t * sy);
}

struct Run {
  bool reached = false;
  double time_s = 0.0;
  double max_v = 0.0, max_omega = 0.0;
  double max_deviation_m = 0.0;  ///< largest distance from the L
  std::vector<std::size_t> next_indices;
};

Run drive(PathFollower& f, Pose2D pose, double max_speed, double max_jog, double dt = 0.05,
          double limit_s = 120.0) {
  Run run;
  for (double t = 0; t < limit_s; t += dt) {
    const auto cmd = f.update(pose, max_speed, max_jog);
    run.next_indices.push_back(f.nextWaypointIndex());
    if (f.goalReached()) {
      run.reached = true;
      run.time_s = t;
      EXPECT_EQ(cmd, VelocityCommand{});
      break;
    }
    run.max_v = std::max(run.max_v, std::abs(cmd.v_mps));
    run.max_omega = std::max(run.max_omega, std::abs(cmd.omega_radps));
    pose = integrate(pose, cmd, dt);
    run.max_deviation_m = std::max(
        run.max_deviation_m,
        std::min(segmentDistance(pose, {0, 0}, {6, 0}), segmentDistance(pose, {6, 0}, {6, 4})));
  }
  return run;
}

TEST(PathFollower, ReachesTheGoalWithinSpeedAndJogLimits) {
  for (const auto& [speed, jog] : {std::pair{1.0, 1.5}, std::pair{0.3, 0.3}, std::pair{0.8, 0.4}}) {
    PathFollower f;
    f.setPath(lPath());
    const auto run = drive(f, {0.0, 0.0, 0.0}, speed, jog);
    SCOPED_TRACE("speed " + std::to_string(speed) + " jog " + std::to_string(jog));
    ASSERT_TRUE(run.reached);
    EXPECT_LE(run.max_v, speed + 1e-12);
    EXPECT_LE(run.max_omega, jog + 1e-12);
    EXPECT_LT(run.max_deviation_m, 0.7);
    // 10 m of path cannot be done faster than at max speed.
    EXPECT_GE(run.time_s, 10.0 / speed - 1.0);
    EXPECT_FALSE(f.nextWaypoint().has_value());
    EXPECT_TRUE(f.remainingPath().empty());
  }
}

TEST(PathFollower, SlowerLimitsTakeLonger) {
  PathFollower a, b;
  a.setPath(lPath());
  b.setPath(lPath());
  const auto fast = drive(a, {0.0, 0.0, 0.0}, 1.0, 1.0);
  const auto slow = drive(b, {0.0, 0.0, 0.0}, 0.4, 1.0);
  ASSERT_TRUE(fast.reached && slow.reached);
  EXPECT_GT(slow.time_s, 2.0 * fast.time_s);
}

TEST(PathFollower, NextWaypointAdvancesMonotonicallyThroughEveryWaypoint) {
  PathFollower f;
  f.setPath(lPath());
  ASSERT_TRUE(f.nextWaypoint().has_value());
  EXPECT_EQ(*f.nextWaypoint(), (Waypoint{1.0, 0.0}));  // waypoint 0 is where the robot stands
  EXPECT_EQ(f.remainingPath().size(), 10u);
  const auto run = drive(f, {0.0, 0.0, 0.0}, 0.5, 1.0);
  ASSERT_TRUE(run.reached);
  std::size_t seen = 1;
  for (std::size_t i = 1; i < run.next_indices.size(); ++i) {
    EXPECT_GE(run.next_indices[i], run.next_indices[i - 1]);
    EXPECT_LE(run.next_indices[i], run.next_indices[i - 1] + 1) << "skipped a waypoint";
    seen = std::max(seen, run.next_indices[i]);
  }
  EXPECT_EQ(seen, lPath().size());
}

TEST(PathFollower, TurnsOnTheSpotWhenFacingAway) {
  PathFollower f;
  f.setPath(lPath());
  const auto cmd = f.update({0.0, 0.0, M_PI}, 1.0, 0.5);  // facing west, path goes east
  EXPECT_EQ(cmd.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(std::abs(cmd.omega_radps), 0.5);
  const auto run = drive(f, {0.0, 0.0, M_PI}, 1.0, 0.5);
  EXPECT_TRUE(run.reached);
}

TEST(PathFollower, JogLimitSlowsTheRobotOnTheArcInsteadOfExceedingIt) {
  PathFollower f;
  f.setPath({{0.0, 0.0}, {0.5, 0.5}, {1.0, 1.0}});
  // Carrot 45° to the left at ~0.6 m: κ = 2 sin(α) / L ≈ 2.4 1/m, so 1 m/s would need 2.4 rad/s.
  const auto cmd = f.update({0.0, 0.0, 0.0}, 1.0, 0.6);
  EXPECT_DOUBLE_EQ(cmd.omega_radps, 0.6);
  EXPECT_GT(cmd.v_mps, 0.0);
  EXPECT_LT(cmd.v_mps, 0.5);
}

TEST(PathFollower, PassedWaypointsCountAsReached) {
  PathFollower f;
  f.setPath(lPath());
  // The robot is beside waypoint 3 but 0.5 m off the path (beyond the 0.3 m tolerance).
  f.update({3.2, 0.5, 0.0}, 1.0, 1.0);
  EXPECT_EQ(f.nextWaypointIndex(), 4u);
  EXPECT_EQ(f.remainingPath().front(), (Waypoint{4.0, 0.0}));
}

TEST(PathFollower, NoPathMeansNoMotion) {
  PathFollower f;
  EXPECT_EQ(f.update({0, 0, 0}, 1.0, 1.0), VelocityCommand{});
  EXPECT_FALSE(f.nextWaypoint().has_value());
  f.setPath({{2.0, 0.0}});  // a single point: the goal
  EXPECT_EQ(*f.nextWaypoint(), (Waypoint{2.0, 0.0}));
  EXPECT_GT(f.update({0, 0, 0}, 1.0, 1.0).v_mps, 0.0);
}

TEST(PathFollower, RejectsNonsense) {
  PathFollowerOptions o;
  o.goal_tolerance_m = 0.5;  // above the waypoint tolerance
  EXPECT_THROW(PathFollower{o}, LogicError);
  o = {};
  o.lookahead_m = 0.0;
  EXPECT_THROW(PathFollower{o}, LogicError);
  PathFollower f;
  f.setPath(lPath());
  EXPECT_THROW(f.update({0, 0, 0}, 0.0, 1.0), LogicError);
  EXPECT_THROW(f.update({0, 0, 0}, 1.0, std::nan("")), LogicError);
  EXPECT_THROW(f.update({std::nan(""), 0, 0}, 1.0, 1.0), LogicError);
}

}  // namespace
}  // namespace ctxsar::robot
