#include <gtest/gtest.h>

#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/scan_matcher.hpp>
#include <limits>
#include <random>
#include <vector>

namespace ctxsar::robot {
namespace {

struct Segment {
  double x0, y0, x1, y1;
};

/// A room 12 m x 8 m with two boxes and a slanted wall: no symmetry, so every pose is observable.
std::vector<Segment> room() {
  std::vector<Segment> s = {{0, 0, 12, 0}, {12, 0, 12, 8}, {12, 8, 0, 8}, {0, 8, 0, 0}};
  auto box = [&](double x0, double y0, double x1, double y1) {
    s.push_back({x0, y0, x1, y0});
    s.push_back({x1, y0, x1, y1});
    s.push_back({x1, y1, x0, y1});
    s.push_back({x0, y1, x0, y0});
  };
  box(3.0, 5.0, 3.6, 5.8);
  box(8.0, 1.5, 9.0, 2.2);
  s.push_back({7.0, 6.0, 9.0, 7.5});
  return s;
}

/// Two parallel walls 2 m apart, 200 m long: along x, nothing tells one place from another.
std::vector<Segment> corridor() { return {{-100, 0, 100, 0}, {-100, 2, 100, 2}}; }

/// Exact ranges of a 360-beam, 20 m laser at the robot's pose (sensor at the robot's origin),
/// with optional Gaussian noise from a seeded generator.
LaserScan castScan(const std::vector<Segment>& world, const Pose2D& pose, double noise_m = 0.0,
                   std::mt19937* rng = nullptr) {
  LaserScan scan;
  scan.angle_min_rad = -M_PI;
  scan.angle_increment_rad = 2 * M_PI / 360;
  scan.range_max_m = 20.0;
  std::normal_distribution<double> noise(0.0, noise_m > 0 ? noise_m : 1.0);
  for (int i = 0; i < 360; ++i) {
    const double a = pose.yaw_rad + scan.angleOf(static_cast<std::size_t>(i));
    const double dx = std::cos(a), dy = std::sin(a);
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : world) {
      const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double wx = s.x0 - pose.x_m, wy = s.y0 - pose.y_m;
      const double t = (wx * ey - wy * ex) / den;  // along the beam
      const double u = (wx * dy - wy * dx) / den;  // along the segment
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    if (best < scan.range_max_m && noise_m > 0 && rng != nullptr) best += noise(*rng);
    scan.ranges_m.push_back(best < scan.range_max_m ? static_cast<float>(best)
                                                    : std::numeric_limits<float>::quiet_NaN());
  }
  return scan;
}

constexpr double kDeg = M_PI / 180.0;

TEST(ScanMatcher, RecoversAKnownOdometryOffsetInARoom) {
  ScanMatcher m;
  const Pose2D p0{4.0, 3.0, 0.2};
  ScanMatchResult r0 = m.update(castScan(room(), p0), p0);
  EXPECT_EQ(r0.status, ScanMatchStatus::NoReference);
  EXPECT_EQ(m.keyframeCount(), 1u);

  const Pose2D truth{4.3, 3.1, 0.25};
  const Pose2D odom{truth.x_m + 0.2, truth.y_m - 0.1, truth.yaw_rad + 3 * kDeg};
  const ScanMatchResult r = m.update(castScan(room(), truth), odom);
  ASSERT_TRUE(r.accepted) << static_cast<int>(r.status);
  EXPECT_EQ(r.status, ScanMatchStatus::Converged);
  EXPECT_FALSE(r.degenerate);
  EXPECT_NEAR(r.pose.x_m, truth.x_m, 0.01);
  EXPECT_NEAR(r.pose.y_m, truth.y_m, 0.01);
  EXPECT_NEAR(r.pose.yaw_rad, truth.yaw_rad, 0.2 * kDeg);
  EXPECT_GT(r.inlier_ratio, 0.9);
  EXPECT_LT(r.rms_residual_m, 0.01);
  for (int k = 0; k < 3; ++k) EXPECT_GT(r.covariance[4 * k], 0.0);
  EXPECT_LT(r.covariance[0], 1e-3);

  // The correction persists: the next odometry pose comes back corrected.
  const Pose2D odom2{odom.x_m + 0.05, odom.y_m, odom.yaw_rad};
  const Pose2D predicted = compose(m.correction(), odom2);
  EXPECT_NEAR(predicted.yaw_rad, truth.yaw_rad, 0.2 * kDeg);
}

TEST(ScanMatcher, AlignRecoversOffsetsInEveryDirectionWithNoise) {
  ScanMatcher m;
  std::mt19937 rng(7);
  const Pose2D truth{6.0, 4.0, -0.4};
  m.addKeyframe(castScan(room(), truth, 0.01, &rng), truth);
  const Pose2D offsets[] = {{0.2, 0.0, 3 * kDeg}, {-0.2, 0.15, -3 * kDeg}, {0.0, -0.25, 5 * kDeg}};
  for (const Pose2D& o : offsets) {
    const Pose2D guess{truth.x_m + o.x_m, truth.y_m + o.y_m, truth.yaw_rad + o.yaw_rad};
    const ScanMatchResult r = m.align(castScan(room(), truth, 0.01, &rng), guess);
    ASSERT_TRUE(r.accepted) << o.x_m << " " << o.y_m;
    EXPECT_NEAR(r.pose.x_m, truth.x_m, 0.02);
    EXPECT_NEAR(r.pose.y_m, truth.y_m, 0.02);
    EXPECT_NEAR(r.pose.yaw_rad, truth.yaw_rad, 0.5 * kDeg);
    EXPECT_GT(r.rms_residual_m, 0.003) << "noise must show in the residual";
  }
}

TEST(ScanMatcher, KeepsDriftBoundedAlongAPath) {
  // Odometry over-reads distance by 5% and drifts 0.5°/step in heading; the matcher must keep
  // the pose within a few centimetres while raw odometry wanders off by decimetres. Every scan
  // is matched here (the default skips scans within 0.2 m: see the next test).
  ScanMatcherOptions every_scan;
  every_scan.match_translation_m = 0.0;
  every_scan.match_rotation_rad = 0.0;
  ScanMatcher m(every_scan);
  std::mt19937 rng(11);
  Pose2D truth{2.0, 2.0, 0.3}, odom = truth;
  double worst = 0.0, odom_err = 0.0;
  for (int step = 0; step < 40; ++step) {
    const Pose2D delta{0.15, 0.0, 0.02};
    truth = compose(truth, delta);
    odom = compose(odom, Pose2D{delta.x_m * 1.05, 0.0, delta.yaw_rad + 0.5 * kDeg});
    const ScanMatchResult r = m.update(castScan(room(), truth, 0.01, &rng), odom);
    worst = std::max(worst, std::hypot(r.pose.x_m - truth.x_m, r.pose.y_m - truth.y_m));
    odom_err = std::hypot(odom.x_m - truth.x_m, odom.y_m - truth.y_m);
  }
  EXPECT_GT(odom_err, 0.3);
  EXPECT_LT(worst, 0.05);
  EXPECT_GE(m.keyframeCount(), 4u);
}

TEST(ScanMatcher, SkipsScansUntilOdometryMovedThenMatchesAgain) {
  ScanMatcher m;  // defaults: match after 0.08 m or 0.08 rad of odometry
  const Pose2D p0{4.0, 3.0, 0.2};
  m.update(castScan(room(), p0), p0);
  const Pose2D truth1{4.3, 3.1, 0.25};
  const Pose2D odom1{truth1.x_m + 0.1, truth1.y_m - 0.05, truth1.yaw_rad};
  const ScanMatchResult r1 = m.update(castScan(room(), truth1), odom1);
  ASSERT_TRUE(r1.accepted);
  // 5 cm of odometry later: skipped, the correction found at r1 carries the prediction.
  const Pose2D truth2 = compose(truth1, Pose2D{0.05, 0.0, 0.0});
  const Pose2D odom2 = compose(odom1, Pose2D{0.05, 0.0, 0.0});
  static_assert(0.05 < 0.08);
  const ScanMatchResult r2 = m.update(castScan(room(), truth2), odom2);
  EXPECT_EQ(r2.status, ScanMatchStatus::Skipped);
  EXPECT_FALSE(r2.accepted);
  EXPECT_NEAR(r2.pose.x_m, truth2.x_m, 0.02);
  EXPECT_NEAR(r2.pose.y_m, truth2.y_m, 0.02);
  // 0.1 m from the last match: matched again.
  const Pose2D odom3 = compose(odom1, Pose2D{0.1, 0.0, 0.0});
  const Pose2D truth3 = compose(truth1, Pose2D{0.1, 0.0, 0.0});
  const ScanMatchResult r3 = m.update(castScan(room(), truth3), odom3);
  EXPECT_TRUE(r3.accepted);
  EXPECT_NEAR(r3.pose.x_m, truth3.x_m, 0.01);
}

TEST(ScanMatcher, ACorridorIsDegenerateAlongItsAxis) {
  ScanMatcher m;
  const Pose2D truth{0.0, 1.0, 0.0};
  m.addKeyframe(castScan(corridor(), truth), truth);
  const Pose2D guess{0.3, 1.1, 2 * kDeg};
  const ScanMatchResult r = m.align(castScan(corridor(), truth), guess);
  ASSERT_TRUE(r.accepted);
  EXPECT_TRUE(r.degenerate);
  EXPECT_NEAR(r.pose.y_m, truth.y_m, 0.01) << "across the corridor: observable";
  EXPECT_NEAR(r.pose.yaw_rad, truth.yaw_rad, 0.2 * kDeg) << "heading: observable";
  EXPECT_NEAR(r.pose.x_m, guess.x_m, 0.05) << "along the corridor: kept from the prediction";
  EXPECT_GE(r.covariance[0], 1e3) << "the unobservable direction reports a huge variance";
  EXPECT_LT(r.covariance[4], 1e-2);
}

TEST(ScanMatcher, AnAllNanScanIsNotConvergedAndChangesNothing) {
  ScanMatcher m;
  const Pose2D p0{4.0, 3.0, 0.2};
  m.update(castScan(room(), p0), p0);
  LaserScan garbage = castScan(room(), p0);
  for (float& r : garbage.ranges_m) r = std::numeric_limits<float>::quiet_NaN();
  const Pose2D odom{4.2, 3.1, 0.3};
  const ScanMatchResult r = m.update(garbage, odom);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.status, ScanMatchStatus::NotEnoughPoints);
  EXPECT_EQ(r.pose, odom);
  EXPECT_EQ(m.correction(), Pose2D{});
  EXPECT_EQ(m.keyframeCount(), 1u);
}

TEST(ScanMatcher, AScanOfAnotherPlaceIsRejected) {
  ScanMatcher m;
  const Pose2D p0{4.0, 3.0, 0.2};
  m.addKeyframe(castScan(room(), p0), p0);
  // The corridor's scan shares hardly any structure with the room's keyframe.
  const ScanMatchResult r = m.align(castScan(corridor(), Pose2D{0.0, 1.0, 0.0}), p0);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.pose, p0);
}

TEST(ScanMatcher, ScanMatchOffPassesOdometryThrough) {
  ScanMatcher m;
  m.setParams({.scan_match = false});
  const Pose2D odom{4.2, 3.1, 0.3};
  const ScanMatchResult r = m.update(castScan(room(), Pose2D{4.0, 3.0, 0.2}), odom);
  EXPECT_EQ(r.status, ScanMatchStatus::Disabled);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.pose, odom);
  EXPECT_EQ(m.keyframeCount(), 0u) << "nothing is learnt while off";
}

TEST(ScanMatcher, BadOptionsAndInputsThrow) {
  ScanMatcherOptions o;
  o.max_iterations = 0;
  EXPECT_THROW(ScanMatcher{o}, LogicError);
  o = {};
  o.final_correspondence_distance_m = 1.0;  // wider than the initial gate
  EXPECT_THROW(ScanMatcher{o}, LogicError);
  ScanMatcher m;
  LaserScan bad = castScan(room(), Pose2D{4, 3, 0});
  bad.range_max_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW(m.update(bad, Pose2D{}), InputError);
  EXPECT_THROW(m.update(castScan(room(), Pose2D{4, 3, 0}), Pose2D{0, std::nan(""), 0}), InputError);
}

// The pruned nearest-neighbour search (the default) answers exactly what reading every point
// of the gate answers: along a noisy drive with drifting odometry, every match of the two
// matchers gives the same pose, covariance and counts, bit for bit.
TEST(ScanMatcher, PrunedNearestSearchMatchesTheExhaustiveOne) {
  for (const unsigned seed : {3u, 17u}) {
    ScanMatcherOptions fast_o;
    fast_o.match_translation_m = 0.0;
    fast_o.match_rotation_rad = 0.0;
    ScanMatcherOptions ref_o = fast_o;
    ref_o.exhaustive_nearest = true;
    ScanMatcher fast(fast_o), ref(ref_o);
    std::mt19937 rng(seed), odo(seed + 1);
    std::normal_distribution<double> n(0.0, 1.0);
    Pose2D truth{2.0, 2.0, 0.3}, odom = truth;
    int accepted = 0;
    for (int step = 0; step < 60; ++step) {
      const Pose2D delta{0.12, 0.0, step % 20 < 10 ? 0.05 : -0.04};
      truth = compose(truth, delta);
      if (truth.x_m > 10.5 || truth.x_m < 1.5 || truth.y_m > 6.5 || truth.y_m < 1.5)
        truth.yaw_rad += M_PI / 2;  // turn away from the walls
      odom = compose(odom, Pose2D{delta.x_m * (1.04 + 0.02 * n(odo)), 0.01 * n(odo),
                                  delta.yaw_rad + 0.6 * kDeg});
      const LaserScan scan = castScan(room(), truth, 0.01, &rng);
      const ScanMatchResult a = fast.update(scan, odom);
      const ScanMatchResult b = ref.update(scan, odom);
      ASSERT_EQ(a.pose.x_m, b.pose.x_m) << "seed " << seed << ", step " << step;
      ASSERT_EQ(a.pose.y_m, b.pose.y_m);
      ASSERT_EQ(a.pose.yaw_rad, b.pose.yaw_rad);
      ASSERT_EQ(a.status, b.status);
      ASSERT_EQ(a.iterations, b.iterations);
      ASSERT_EQ(a.correspondences, b.correspondences);
      ASSERT_EQ(a.rms_residual_m, b.rms_residual_m);
      ASSERT_EQ(a.covariance, b.covariance);
      accepted += a.accepted;
    }
    EXPECT_GT(accepted, 50) << "seed " << seed;
    EXPECT_EQ(fast.keyframeCount(), ref.keyframeCount());
  }
}

}  // namespace
}  // namespace ctxsar::robot
