#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/live_context_source.hpp>
#include <ctxsar/mission/snapshot_builder.hpp>

#include <gtest/gtest.h>

#include <thread>

using namespace ctxsar;
using mission::SInputs;
using mission::SnapshotBuilder;

namespace {

std::shared_ptr<const world::AprioriMap> tinyMap() {
  world::OccupancyGrid g;
  g.geometry.width = 4;
  g.geometry.height = 4;
  g.geometry.resolution_m = 1.0;
  g.data.assign(16, -1);
  world::GridLayer<world::Mobility> m{g.geometry,
                                      std::vector<world::Mobility>(16, world::Mobility::Easy)};
  world::GridLayer<world::VictimDifficulty> v{
      g.geometry, std::vector<world::VictimDifficulty>(16, world::VictimDifficulty::Easy)};
  return std::make_shared<const world::AprioriMap>(g, m, v, std::vector<world::CommPoint>{});
}

SInputs at(double t, double battery = 1.0) {
  SInputs in;
  in.time_s = t;
  in.robot_pose = {t, 0.0, 0.0};
  in.battery_level = battery;
  return in;
}

}  // namespace

TEST(SnapshotBuilder, StallEdgesBecomeIntervals) {
  SnapshotBuilder b(tinyMap(), "/abs/apriori.yaml");
  b.observeStall(1.0, false);
  b.observeStall(2.0, true);
  b.observeStall(2.5, true);
  auto s1 = b.build(at(3.0));
  ASSERT_EQ(s1->stalls.size(), 1u);
  EXPECT_EQ(s1->stalls[0].from_s, 2.0);
  EXPECT_FALSE(s1->stalls[0].to_s);  // still going on
  EXPECT_TRUE(s1->stalledAt(3.0));
  b.observeStall(4.0, false);
  auto s2 = b.build(at(5.0));
  ASSERT_EQ(s2->stalls.size(), 1u);
  EXPECT_EQ(s2->stalls[0].to_s, 4.0);
  EXPECT_FALSE(s2->stalledAt(5.0));
  EXPECT_TRUE(s2->stalledAt(3.0));
  // The earlier snapshot is immutable: it still shows the open stall.
  EXPECT_FALSE(s1->stalls[0].to_s);
}

TEST(SnapshotBuilder, HistoriesStayWithinTheWindow) {
  SnapshotBuilder b(tinyMap(), "/abs/apriori.yaml", {10.0});
  b.observeStall(0.5, true);
  b.observeStall(1.0, false);
  context::SnapshotPtr s;
  for (int t = 0; t <= 100; ++t) s = b.build(at(t, 1.0 - t / 200.0));
  EXPECT_EQ(s->time_s, 100.0);
  EXPECT_LE(s->battery.size(), 12u);
  EXPECT_TRUE(s->stalls.empty());  // ended 99 s ago
  EXPECT_LE(s->pose_history.size(), 11u);
  ASSERT_TRUE(s->batteryAt(95.0));
  EXPECT_DOUBLE_EQ(*s->batteryAt(95.0), 1.0 - 95 / 200.0);
  EXPECT_DOUBLE_EQ(*s->batteryAt(90.0), 1.0 - 90 / 200.0);  // the window's start stays known
  ASSERT_TRUE(s->poseAt(95.0));
  EXPECT_DOUBLE_EQ(s->poseAt(95.0)->x_m, 95.0);
  EXPECT_EQ(s->map_path, "/abs/apriori.yaml");
  EXPECT_TRUE(s->map);
}

TEST(SnapshotBuilder, CopiesTheModulesOutputs) {
  SnapshotBuilder b(tinyMap(), "/m.yaml");
  SInputs in = at(7.0, 0.4);
  in.plan = {{1, 2}, {3, 4}};
  in.detections = {{5, {1.0, 1.0}, 0.8}};
  in.current_victim = 5;
  in.elevation.hole_ahead = true;
  in.critical = {{2.5, 2.5}};
  in.frontiers = {{9, {3.0, 3.0}}};
  auto s = b.build(in);
  EXPECT_EQ(s->plan, in.plan);
  EXPECT_EQ(s->detections, in.detections);
  EXPECT_EQ(s->current_victim, 5);
  EXPECT_TRUE(s->elevation.hole_ahead);
  EXPECT_EQ(s->critical, in.critical);
  EXPECT_EQ(s->frontiers, in.frontiers);
  EXPECT_DOUBLE_EQ(*s->batteryAt(7.0), 0.4);
}

TEST(SnapshotBuilder, RefusesTimeGoingBackwardsAndNoMap) {
  SnapshotBuilder b(tinyMap(), "/m.yaml");
  b.build(at(5.0));
  EXPECT_THROW(b.build(at(4.0)), LogicError);
  EXPECT_THROW(SnapshotBuilder(nullptr, "x"), LogicError);
}

TEST(LiveContextSource, PublishesTheLatestAcrossThreads) {
  SnapshotBuilder b(tinyMap(), "/m.yaml");
  mission::LiveContextSource src(b.build(at(0.0)));
  std::thread reader([&] {
    double last = -1.0;
    for (int i = 0; i < 2000; ++i) {
      const auto s = src.snapshot();
      ASSERT_TRUE(s);
      ASSERT_GE(s->time_s, last);  // never goes back
      last = s->time_s;
    }
  });
  for (int t = 1; t <= 200; ++t) src.publish(b.build(at(t)));
  reader.join();
  EXPECT_EQ(src.snapshot()->time_s, 200.0);
  EXPECT_THROW(src.publish(nullptr), LogicError);
}
