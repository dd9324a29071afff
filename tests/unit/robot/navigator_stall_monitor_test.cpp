#include <gtest/gtest.h>

#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/stall_monitor.hpp>

namespace ctxsar::robot {
namespace {

const VelocityCommand kForward{0.5, 0.0};
const VelocityCommand kStop{};

TEST(StallMonitor, NoProgressWhileCommandingMotionForTheTimeoutIsAStall) {
  StallMonitor m;  // 3 s timeout
  for (int k = 0; k <= 29; ++k) EXPECT_FALSE(m.update({1.0, 1.0, 0.0}, k * 0.1, kForward)) << k;
  EXPECT_TRUE(m.update({1.0, 1.0, 0.0}, 3.0, kForward));
  EXPECT_TRUE(m.stalled());
  EXPECT_DOUBLE_EQ(*m.lastStallTime_s(), 3.0);
  EXPECT_EQ(m.stallCount(), 1);
  EXPECT_EQ(m.stallPose()->x_m, 1.0);
}

TEST(StallMonitor, StandingStillOnPurposeIsNotAStall) {
  StallMonitor m;
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(m.update({1.0, 1.0, 0.0}, k * 0.1, kStop));
  EXPECT_EQ(m.secondsWithoutProgress(), 0.0);
}

TEST(StallMonitor, SlowProgressAndTurningAreProgress) {
  StallMonitor m;
  double x = 0.0;
  for (int k = 0; k < 200; ++k, x += 0.02)  // 0.2 m/s: 0.1 m every 0.5 s
    EXPECT_FALSE(m.update({x, 0.0, 0.0}, k * 0.1, kForward));
  double yaw = 0.0;
  for (int k = 200; k < 400; ++k, yaw += 0.05)
    EXPECT_FALSE(m.update({x, 0.0, std::remainder(yaw, 2 * M_PI)}, k * 0.1, {0.0, 0.5}));
}

TEST(StallMonitor, WigglingInPlaceIsStillAStall) {
  StallMonitor m;
  bool stalled = false;
  for (int k = 0; k < 40; ++k) stalled = m.update({0.02 * (k % 2), 0.0, 0.0}, k * 0.1, kForward);
  EXPECT_TRUE(stalled);
}

TEST(StallMonitor, EscapeEndsTheStallAndItCanStallAgain) {
  StallMonitor m;
  for (int k = 0; k <= 30; ++k) m.update({0.0, 0.0, 0.0}, k * 0.1, kForward);
  ASSERT_TRUE(m.stalled());
  EXPECT_TRUE(m.update({0.2, 0.0, 0.0}, 3.2, kForward));  // 0.2 m < 0.3 m escape distance
  EXPECT_FALSE(m.update({0.35, 0.0, 0.0}, 3.3, kForward));
  EXPECT_DOUBLE_EQ(*m.lastEscapeTime_s(), 3.3);
  for (int k = 34; k <= 64; ++k) m.update({0.35, 0.0, 0.0}, k * 0.1, kForward);
  EXPECT_TRUE(m.stalled());
  EXPECT_EQ(m.stallCount(), 2);
  m.reset();
  EXPECT_FALSE(m.stalled());
  EXPECT_EQ(m.stallCount(), 0);
}

TEST(StallMonitor, AStallEndsWhenNothingTriesToMoveTheRobotAndComesBackIfItIsStillStuck) {
  StallMonitor m;  // 3 s timeout, 5 s idle release
  for (int k = 0; k <= 30; ++k) m.update({0.0, 0.0, 0.0}, k * 0.1, kForward);
  ASSERT_TRUE(m.stalled());
  // Nothing commands motion (no goal): still stalled at 4.9 s idle, released at 5 s.
  for (int k = 31; k <= 79; ++k) EXPECT_TRUE(m.update({0.0, 0.0, 0.0}, k * 0.1, kStop)) << k;
  EXPECT_FALSE(m.update({0.0, 0.0, 0.0}, 8.0, kStop));
  EXPECT_DOUBLE_EQ(*m.lastEscapeTime_s(), 8.0);
  // Driving again without progress: a new stall after the timeout.
  bool stalled = false;
  for (int k = 81; k <= 111; ++k) stalled = m.update({0.0, 0.0, 0.0}, k * 0.1, kForward);
  EXPECT_TRUE(stalled);
  EXPECT_EQ(m.stallCount(), 2);
}

TEST(StallMonitor, RejectsNonsense) {
  StallMonitorOptions o;
  o.stall_timeout_s = -1.0;
  EXPECT_THROW(StallMonitor{o}, LogicError);
  StallMonitor m;
  m.update({0, 0, 0}, 1.0, kForward);
  EXPECT_THROW(m.update({0, 0, 0}, 0.5, kForward), LogicError);
  EXPECT_THROW(m.update({0, std::nan(""), 0}, 2.0, kForward), LogicError);
}

}  // namespace
}  // namespace ctxsar::robot
