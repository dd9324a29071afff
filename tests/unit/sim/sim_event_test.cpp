// The simulator's timed events and faults (docs/simulation.md, "Events and faults").

#include <gtest/gtest.h>

#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/failing_planner.hpp>
#include <ctxsar/sim/sim_event.hpp>
#include <ctxsar/sim/simulator.hpp>
#include <ctxsar/sim/world.hpp>
#include <optional>
#include <vector>

using namespace ctxsar::sim;
namespace cw = ctxsar::world;

namespace {

/// A 20 m x 10 m room of 0.1 m cells with a wall border, a station at (2, 5), a victim at
/// (8, 5), the robot at (2, 5) facing +x.
World room() {
  cw::OccupancyGrid walls;
  auto& g = walls.geometry;
  g.width = 200;
  g.height = 100;
  g.resolution_m = 0.1;
  walls.data.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix)
      if (ix == 0 || iy == 0 || ix == g.width - 1 || iy == g.height - 1)
        walls.data[iy * g.width + ix] = 100;
  return World(std::move(walls), Terrain{}, {Victim{0, 8.0, 5.0, 0.0, 0.0}},
               {CommStation{2.0, 5.0, 5.0}}, {}, Pose2{2.0, 5.0, 0.0});
}

SimEvent event(SimEventType type, double at_s, double duration_s = 0.0) {
  SimEvent e;
  e.type = type;
  e.at_s = at_s;
  e.duration_s = duration_s;
  return e;
}

/// Steps until t_s (>=), driving straight at v_mps.
void runUntil(Simulator& s, double t_s, double v_mps = 0.3) {
  while (s.time() + 1e-9 < t_s) s.step({v_mps, 0.0});
}

TEST(SimEvent, NamesRoundTrip) {
  for (auto t :
       {SimEventType::kObstacleFalls, SimEventType::kStall, SimEventType::kBatteryDrop,
        SimEventType::kVictimAppears, SimEventType::kSensorDropout, SimEventType::kLocalizationJump,
        SimEventType::kPlannerFailure, SimEventType::kCommBlackout})
    EXPECT_EQ(simEventTypeFromString(toString(t)), t);
  EXPECT_FALSE(simEventTypeFromString("meteor"));
}

TEST(SimEvent, ValidateRejectsBadFields) {
  EXPECT_THROW(event(SimEventType::kStall, 1.0, 0.0).validate(), ctxsar::LogicError);
  EXPECT_THROW(event(SimEventType::kStall, -1.0, 1.0).validate(), ctxsar::LogicError);
  SimEvent b = event(SimEventType::kBatteryDrop, 1.0);
  EXPECT_THROW(b.validate(), ctxsar::LogicError);  // neither level nor amount
  b.to_level = 1.5;
  EXPECT_THROW(b.validate(), ctxsar::LogicError);
  SimEvent d = event(SimEventType::kSensorDropout, 1.0, 1.0);
  d.sensors = 0;
  EXPECT_THROW(d.validate(), ctxsar::LogicError);
  // The simulator validates injected events.
  EXPECT_THROW(Simulator(room(), SimOptions{}, 1, {event(SimEventType::kCommBlackout, 1.0)}),
               ctxsar::LogicError);
}

TEST(SimEvent, StallJamsTheWheelsForItsDuration) {
  Simulator s(room(), SimOptions{}, 3, {event(SimEventType::kStall, 1.0, 2.0)});
  runUntil(s, 1.0);
  const double x_before = s.truePose().x_m;
  s.step({0.3, 0.0});
  EXPECT_TRUE(s.stalled());
  runUntil(s, 2.9);
  EXPECT_TRUE(s.stalled());
  EXPECT_NEAR(s.truePose().x_m, x_before, 1e-9);    // the wheels spin, the robot stays
  EXPECT_GT(s.odometryPose().x_m, x_before + 0.3);  // odometry believes it moves
  runUntil(s, 4.0);
  EXPECT_FALSE(s.stalled());
  EXPECT_GT(s.truePose().x_m, x_before + 0.2);
  ASSERT_EQ(s.stalls().size(), 1u);
  EXPECT_NEAR(s.stalls()[0].start_s, 1.0, 1e-9);
  ASSERT_TRUE(s.stalls()[0].end_s);
  EXPECT_NEAR(*s.stalls()[0].end_s, 3.0, 1e-9);
  EXPECT_TRUE(s.alive());
}

TEST(SimEvent, AStallLongerThanTheUnsolvableLimitEndsTheMission) {
  Simulator s(room(), SimOptions{}, 3, {event(SimEventType::kStall, 1.0, 100.0)});
  runUntil(s, 70.0);
  EXPECT_FALSE(s.alive());
  EXPECT_EQ(s.fate(), Fate::kStallTimeout);
}

TEST(SimEvent, BatteryDropsToALevelOrByAnAmount) {
  SimEvent to = event(SimEventType::kBatteryDrop, 1.0);
  to.to_level = 0.15;
  SimEvent by = event(SimEventType::kBatteryDrop, 2.0);
  by.by_amount = 0.1;
  Simulator s(room(), SimOptions{}, 1, {to, by});
  runUntil(s, 1.0, 0.0);
  EXPECT_GT(s.battery(), 0.99);
  runUntil(s, 1.5, 0.0);
  EXPECT_NEAR(s.battery(), 0.15, 0.001);
  runUntil(s, 2.5, 0.0);
  EXPECT_NEAR(s.battery(), 0.05, 0.001);
}

TEST(SimEvent, AVictimAppearsAndIsSeen) {
  SimEvent v = event(SimEventType::kVictimAppears, 5.0);
  v.victim = Victim{0, 4.5, 5.0, 0.0, 0.0};
  Simulator s(room(), SimOptions{}, 1, {v});
  std::optional<int> id;
  for (int k = 0; k < 100; ++k) {
    const auto& out = s.step({0.0, 0.0});
    for (const auto& d : out.detections) {
      if (std::hypot(d.x_m - 4.5, d.y_m - 5.0) > 1.0) continue;
      EXPECT_GE(out.time_s, 5.0 - 1e-9) << "seen before it appeared";
      id = d.id;
    }
  }
  ASSERT_TRUE(id);
  EXPECT_GE(*id, 1);  // after the world's victims
  EXPECT_TRUE(s.isTrueVictim(*id));
  EXPECT_TRUE(s.takePhoto(*id).in_view);
}

TEST(SimEvent, SensorDropoutSilencesTheChosenSensors) {
  SimEvent laser = event(SimEventType::kSensorDropout, 1.0, 1.0);
  laser.sensors = kSensorLaser | kSensorTiltedLaser;
  SimEvent victim = event(SimEventType::kSensorDropout, 3.0, 1.0);
  victim.sensors = kSensorVictim;
  Simulator s(room(), SimOptions{}, 1, {laser, victim});
  int victim_runs_in_window = 0;
  for (int k = 0; k < 50; ++k) {
    const auto& out = s.step({0.0, 0.0});
    const double t = out.time_s;
    const bool laser_off = t > 1.0 - 1e-9 && t < 2.0 - 1e-9;
    EXPECT_EQ(out.scan.ranges_m.empty(), laser_off) << "t = " << t;
    EXPECT_EQ(out.tilted.hits.empty() && out.tilted.no_returns.empty(), laser_off) << "t = " << t;
    if (t > 3.0 - 1e-9 && t < 4.0 - 1e-9 && out.victim_sensor_ran) ++victim_runs_in_window;
  }
  EXPECT_EQ(victim_runs_in_window, 0);
  EXPECT_TRUE(s.alive());
}

TEST(SimEvent, LocalizationJumpMovesOdometryNotTheRobot) {
  SimEvent j = event(SimEventType::kLocalizationJump, 1.0);
  j.dx_m = 1.0;
  j.dyaw_rad = 0.5;
  Simulator s(room(), SimOptions{}, 1, {j});
  runUntil(s, 1.0, 0.0);
  const auto truth = s.truePose();
  const auto odom = s.odometryPose();
  s.step({0.0, 0.0});
  EXPECT_NEAR(s.odometryPose().x_m, odom.x_m + 1.0, 1e-9);
  EXPECT_NEAR(s.odometryPose().yaw_rad, odom.yaw_rad + 0.5, 1e-9);
  EXPECT_NEAR(s.truePose().x_m, truth.x_m, 1e-9);
}

TEST(SimEvent, CommBlackoutAndPlannerFailureAreWindows) {
  Simulator s(room(), SimOptions{}, 1,
              {event(SimEventType::kCommBlackout, 1.0, 1.0),
               event(SimEventType::kPlannerFailure, 2.0, 1.0)});
  EXPECT_TRUE(s.inComm());
  runUntil(s, 1.05, 0.0);
  EXPECT_FALSE(s.inComm());
  EXPECT_TRUE(s.faultActive(SimEventType::kCommBlackout));
  EXPECT_FALSE(s.faultActive(SimEventType::kPlannerFailure));
  runUntil(s, 2.05, 0.0);
  EXPECT_TRUE(s.inComm());
  EXPECT_TRUE(s.faultActive(SimEventType::kPlannerFailure));
  runUntil(s, 3.05, 0.0);
  EXPECT_FALSE(s.faultActive(SimEventType::kPlannerFailure));
  EXPECT_EQ(s.firedEvents().size(), 2u);
}

TEST(SimEvent, InjectedObstacleFallsLikeAWorldEvent) {
  SimEvent o = event(SimEventType::kObstacleFalls, 1.0);
  o.block = BlockEvent{1.0, 10.0, 1.0, 10.0, 9.0, 0.3};
  Simulator s(room(), SimOptions{}, 1, {o});
  EXPECT_FALSE(s.isWallAt(10.0, 5.0));
  runUntil(s, 1.05, 0.0);
  EXPECT_TRUE(s.isWallAt(10.0, 5.0));
}

/// A planner that always finds a one-segment path.
class StraightPlanner : public ctxsar::robot::PathPlanner {
 public:
  ctxsar::robot::PlanResult plan(const cw::OccupancyGrid&,
                                 const ctxsar::robot::PlanRequest& r) const override {
    ctxsar::robot::PlanResult out;
    out.status = ctxsar::robot::PlanStatus::Solved;
    out.path = {{r.start.x_m, r.start.y_m}, r.goal};
    return out;
  }
  std::string_view name() const override { return "straight"; }
};

TEST(FailingPlanner, FailsOnlyWhileTheFaultHolds) {
  bool failing = false;
  FailingPlanner p(std::make_unique<StraightPlanner>(), [&] { return failing; });
  cw::OccupancyGrid map;
  ctxsar::robot::PlanRequest req;
  req.goal = {1.0, 1.0};
  EXPECT_EQ(p.plan(map, req).status, ctxsar::robot::PlanStatus::Solved);
  failing = true;
  const auto r = p.plan(map, req);
  EXPECT_EQ(r.status, ctxsar::robot::PlanStatus::NoPathFound);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(p.refused(), 1u);
  EXPECT_EQ(p.name(), "straight");
  EXPECT_THROW(FailingPlanner(nullptr, [] { return false; }), ctxsar::LogicError);
}

}  // namespace
