#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/victim_manager.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace ctxsar;
using mission::VictimManager;

namespace {

struct FakeCamera {
  std::vector<std::pair<int, robot::Pose2D>> shots;
  robot::Pose2D* pose = nullptr;
  bool shows = true;
  mission::Photographer fn() {
    return [this](int id) {
      shots.push_back({id, *pose});
      sim::PhotoResult r;
      r.shows_victim = shows;
      return r;
    };
  }
};

/// Drives straight to each goal (teleports), stepping at 10 Hz until the manager lets go.
int runUntilDone(VictimManager& vm, robot::Pose2D& pose, FakeCamera& cam, double t0 = 0.0) {
  double t = t0;
  int steps = 0;
  while (steps < 2000) {
    const auto goal = vm.update(t, pose, false, cam.fn());
    if (!goal) return steps;
    pose.x_m = goal->x_m;
    pose.y_m = goal->y_m;
    t += 0.1;
    ++steps;
  }
  return steps;
}

}  // namespace

TEST(VictimManager, ADetectionSeenOnceIsNotConfirmed) {
  VictimManager vm;
  robot::Pose2D pose;
  FakeCamera cam{{}, &pose};
  vm.addDetections({{7, 3.0, 0.0, 0.0}});
  EXPECT_FALSE(vm.update(0.0, pose, false, cam.fn()));
  EXPECT_TRUE(vm.detections().empty());
  vm.addDetections({{7, 3.2, 0.0, 0.2}});
  EXPECT_TRUE(vm.update(0.1, pose, false, cam.fn()));
  EXPECT_EQ(vm.currentVictim(), 7);
  ASSERT_EQ(vm.detections().size(), 1u);
  EXPECT_DOUBLE_EQ(vm.detections()[0].pos.x_m, 3.1);  // mean of the sightings
  EXPECT_DOUBLE_EQ(vm.detections()[0].z_m, 0.1);
}

TEST(VictimManager, OnePhotoFromTheSnapDistanceThenTheNearestNext) {
  VictimManager vm;
  robot::Pose2D pose;
  FakeCamera cam{{}, &pose};
  vm.addDetections({{1, 8.0, 0.0, 0.0}, {2, 4.0, 0.0, 0.0}});
  vm.addDetections({{1, 8.0, 0.0, 0.0}, {2, 4.0, 0.0, 0.0}});
  runUntilDone(vm, pose, cam);
  ASSERT_EQ(cam.shots.size(), 1u);
  EXPECT_EQ(cam.shots[0].first, 2);  // the nearest first
  EXPECT_NEAR(std::hypot(cam.shots[0].second.x_m - 4.0, cam.shots[0].second.y_m), 2.0, 1e-9);
  runUntilDone(vm, pose, cam, 100.0);
  ASSERT_EQ(cam.shots.size(), 2u);
  EXPECT_EQ(cam.shots[1].first, 1);
  EXPECT_EQ(vm.victimsPhotographed(), 2u);
  EXPECT_FALSE(vm.update(200.0, pose, false, cam.fn()));  // all handled
}

TEST(VictimManager, MultiPhotoShootsFromDistinctViewpointsFartherWhenIncreased) {
  VictimManager vm;
  vm.setParams({true, false, true});
  robot::Pose2D pose;
  FakeCamera cam{{}, &pose};
  cam.shows = false;
  vm.addDetections({{4, 5.0, 0.0, 1.2}, {4, 5.0, 0.0, 1.2}});
  runUntilDone(vm, pose, cam);
  ASSERT_EQ(cam.shots.size(), 3u);
  for (const auto& [id, p] : cam.shots) EXPECT_NEAR(std::hypot(p.x_m - 5.0, p.y_m), 4.0, 1e-9);
  const double b0 = std::atan2(cam.shots[0].second.y_m, cam.shots[0].second.x_m - 5.0);
  const double b1 = std::atan2(cam.shots[1].second.y_m, cam.shots[1].second.x_m - 5.0);
  EXPECT_GT(std::abs(std::remainder(b1 - b0, 2 * M_PI)), 30.0 * M_PI / 180.0);
  EXPECT_EQ(vm.victimsPhotographed(), 0u);  // no photo showed a victim
}

TEST(VictimManager, TakeSnapshotPhotographsFromWhereItIs) {
  VictimManager vm;
  vm.setParams({false, true, false});
  robot::Pose2D pose{1.0, 1.0, 0.0};
  FakeCamera cam{{}, &pose};
  vm.addDetections({{3, 6.0, 6.0, 0.0}, {3, 6.0, 6.0, 0.0}});
  EXPECT_TRUE(vm.update(0.0, pose, false, cam.fn()));  // waits for the context to decide
  EXPECT_FALSE(vm.update(1.0, pose, false, cam.fn()));
  ASSERT_EQ(cam.shots.size(), 1u);
  EXPECT_EQ(cam.shots[0].second, (robot::Pose2D{1.0, 1.0, 0.0}));
}

TEST(VictimManager, AnUnreachableStandpointGetsTheShotFromHere) {
  VictimManager vm;
  robot::Pose2D pose;
  FakeCamera cam{{}, &pose};
  vm.addDetections({{3, 6.0, 0.0, 0.0}, {3, 6.0, 0.0, 0.0}});
  vm.update(0.0, pose, false, cam.fn());
  EXPECT_FALSE(vm.update(1.5, pose, true, cam.fn()));
  EXPECT_EQ(cam.shots.size(), 1u);
  EXPECT_THROW(VictimManager({.snap_distance_m = -1.0}), LogicError);
}
