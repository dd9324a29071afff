#include <gtest/gtest.h>

#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/elevation_mapper.hpp>
#include <functional>
#include <limits>
#include <string>
#include <utility>

namespace ctxsar::robot {
namespace {

// Analytic 2.5-D ground: z (m) at world (x, y).
using Ground = std::function<double(double, double)>;

// The tilted laser of these tests: 0.8 m above the floor, pitched 25° down (the centre beam
// meets a flat floor 1.72 m ahead), one row of 180 beams over 180°, 8 m range.
constexpr double kSensorHeight = 0.8;
constexpr double kTiltRad = 25.0 * M_PI / 180.0;
constexpr int kBeams = 180;
constexpr double kMaxRange = 8.0;

// Ray-marches every beam against the ground (1 cm steps, then bisection), as the simulator's
// tilted laser would, and returns the sweep in the world frame.
TiltedScanCloud sweep(const Ground& ground, const Pose2D& pose) {
  TiltedScanCloud cloud;
  const double sz = ground(pose.x_m, pose.y_m) + kSensorHeight;
  cloud.sensor_origin = {pose.x_m, pose.y_m, sz};
  const double cy = std::cos(pose.yaw_rad), sy = std::sin(pose.yaw_rad);
  for (int i = 0; i < kBeams; ++i) {
    const double a = -M_PI / 2 + (i + 0.5) * M_PI / kBeams;
    const double lx = std::cos(a) * std::cos(kTiltRad), ly = std::sin(a),
                 lz = -std::cos(a) * std::sin(kTiltRad);
    const double dx = cy * lx - sy * ly, dy = sy * lx + cy * ly, dz = lz;
    auto below = [&](double t) {
      return sz + t * dz <= ground(pose.x_m + t * dx, pose.y_m + t * dy);
    };
    double t = 0.0;
    bool hit = false;
    for (; t <= kMaxRange; t += 0.01) {
      if (below(t)) {
        hit = true;
        break;
      }
    }
    if (hit) {
      double lo = std::max(0.0, t - 0.01), hi = t;
      for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        (below(mid) ? hi : lo) = mid;
      }
      cloud.hits.push_back({pose.x_m + hi * dx, pose.y_m + hi * dy, sz + hi * dz});
    } else {
      cloud.no_returns.push_back(
          {pose.x_m + kMaxRange * dx, pose.y_m + kMaxRange * dy, sz + kMaxRange * dz});
    }
  }
  return cloud;
}

ElevationMapperOptions testOptions(ElevationRayMode mode) {
  ElevationMapperOptions o;
  o.sensor_height_m = kSensorHeight;
  o.ray_mode = mode;
  return o;
}

struct Drive {
  ElevationDetections final;                                  // at the last pose
  bool any_small = false, any_big = false, any_hole = false;  // at any pose on the way
};

// Drives 3 m along the heading, `step_m` per sweep (5 cm: every other sweep is skipped by the
// default throttle), ending at `end`; integrates and detects after every sweep.
Drive drive(ElevationMapper& m, const Ground& ground, const Pose2D& end, double step_m = 0.05) {
  Drive d;
  const double c = std::cos(end.yaw_rad), s = std::sin(end.yaw_rad);
  const int steps = static_cast<int>(std::lround(3.0 / step_m));
  for (int k = steps; k >= 0; --k) {
    const Pose2D p{end.x_m - c * step_m * k, end.y_m - s * step_m * k, end.yaw_rad};
    const TiltedScanCloud cloud = sweep(ground, p);
    m.integrate(cloud);
    const ElevationDetections& e = m.detectAhead(p, cloud.sensor_origin.z_m);
    d.any_small |= e.small_ramp;
    d.any_big |= e.big_ramp;
    d.any_hole |= e.hole_ahead;
    d.final = e;
  }
  return d;
}

Ground ramp(double start_x, double deg) {
  const double k = std::tan(deg * M_PI / 180.0);
  return [=](double x, double) { return x < start_x ? 0.0 : (x - start_x) * k; };
}

// Three 0.17 m steps (0.3 m treads), edges at x = 0.4, 0.7, 1.0.
double stairs(double x, double) { return 0.17 * ((x >= 0.4) + (x >= 0.7) + (x >= 1.0)); }

// A 1 m x 1 m hole, 0.5 m deep, from x = 0.5 to 1.5 and y = -0.5 to 0.5.
double hole(double x, double y) { return (x >= 0.5 && x < 1.5 && std::fabs(y) < 0.5) ? -0.5 : 0.0; }

class ElevationMapperModes : public ::testing::TestWithParam<ElevationRayMode> {};

TEST_P(ElevationMapperModes, FlatFloorDetectsNothing) {
  ElevationMapper m(testOptions(GetParam()));
  const Drive d = drive(m, [](double, double) { return 0.0; }, {0.0, 0.0, 0.0});
  EXPECT_FALSE(d.any_small || d.any_big || d.any_hole);
  EXPECT_GE(d.final.known_bins, 15u);  // the corridor was seen, not just empty
  EXPECT_LT(d.final.max_slope_deg, 1.0);
  EXPECT_EQ(m.criticalCount(), 0u);
  EXPECT_GT(m.octreeLeafCount(), 0u);
}

TEST_P(ElevationMapperModes, TiltedFlatFloorOffTheGridAxesDetectsNothing) {
  // A floor that is not at z = 0 (so not on a voxel boundary) and a heading off the axes.
  ElevationMapper m(testOptions(GetParam()));
  const Drive d = drive(m, [](double, double) { return 0.37; }, {4.0, -2.0, 0.6});
  EXPECT_FALSE(d.any_small || d.any_big || d.any_hole);
  EXPECT_GE(d.final.known_bins, 15u);
  EXPECT_EQ(m.criticalCount(), 0u);
}

TEST_P(ElevationMapperModes, TenDegreeRampAheadIsSmall) {
  ElevationMapper m(testOptions(GetParam()));
  const Drive d = drive(m, ramp(0.4, 10.0), {0.0, 0.0, 0.0});
  EXPECT_TRUE(d.final.small_ramp);
  EXPECT_FALSE(d.final.big_ramp);
  EXPECT_FALSE(d.any_big || d.any_hole);
  EXPECT_NEAR(d.final.max_slope_deg, 10.0, 2.5);
  EXPECT_EQ(m.criticalCount(), 0u);
}

TEST_P(ElevationMapperModes, TwentyFiveDegreeRampAheadIsBig) {
  ElevationMapper m(testOptions(GetParam()));
  const Drive d = drive(m, ramp(0.4, 25.0), {0.0, 0.0, 0.0});
  EXPECT_TRUE(d.final.big_ramp);
  EXPECT_FALSE(d.final.small_ramp);  // exclusive: the worst thing ahead is big
  EXPECT_FALSE(d.any_hole);
  EXPECT_GE(d.final.max_slope_deg, 20.0);
  EXPECT_FALSE(d.final.stairs);
  EXPECT_EQ(m.criticalCount(), 0u);
}

TEST_P(ElevationMapperModes, RampBehindTheRobotIsNotAhead) {
  ElevationMapper m(testOptions(GetParam()));
  drive(m, ramp(0.4, 25.0), {0.0, 0.0, 0.0});
  const double sensor_z = kSensorHeight;
  // Same map, the robot turned around: the ramp is now behind it.
  const ElevationDetections back = m.detectAhead({0.0, 0.0, M_PI}, sensor_z);
  EXPECT_FALSE(back.small_ramp || back.big_ramp || back.hole_ahead);
  EXPECT_GE(back.known_bins, 10u);  // what is ahead now (where it came from) is known flat
  // Turned back again, it is ahead.
  EXPECT_TRUE(m.detectAhead({0.0, 0.0, 0.0}, sensor_z).big_ramp);
  // Facing sideways (+y), the ramp is beside the corridor, not in it.
  const ElevationDetections side = m.detectAhead({0.0, 0.0, M_PI / 2}, sensor_z);
  EXPECT_FALSE(side.small_ramp || side.big_ramp);
}

TEST_P(ElevationMapperModes, StairsAreCriticalAndBig) {
  ElevationMapper m(testOptions(GetParam()));
  const Drive d = drive(m, stairs, {0.0, 0.0, 0.0});
  EXPECT_TRUE(d.final.stairs);
  EXPECT_TRUE(d.final.big_ramp);
  EXPECT_NEAR(d.final.max_step_m, 0.17, 0.03);
  EXPECT_FALSE(d.any_hole);
  EXPECT_TRUE(m.isCritical(0.55, 0.0));  // first tread
  EXPECT_TRUE(m.isCritical(0.85, 0.1));  // second tread
  EXPECT_FALSE(m.isCritical(-0.5, 0.0));
  EXPECT_FALSE(m.isCritical(0.05, 0.0));
  EXPECT_FALSE(m.isCritical(0.55, 1.5));
  const auto near = m.criticalNear(0.7, 0.0, 0.3);
  ASSERT_FALSE(near.empty());
  for (const auto& [x, y] : near) EXPECT_LE(std::hypot(x - 0.7, y), 0.3 + 1e-9);
  EXPECT_TRUE(m.criticalNear(-2.0, 0.0, 0.5).empty());
}

TEST_P(ElevationMapperModes, OffIntegratesAndDetectsNothing) {
  ElevationMapper m(testOptions(GetParam()));
  m.setParams({.enabled = false});
  const Drive d = drive(m, stairs, {0.0, 0.0, 0.0});
  EXPECT_FALSE(d.any_small || d.any_big || d.any_hole || d.final.stairs);
  EXPECT_EQ(d.final, ElevationDetections{});
  EXPECT_EQ(m.octreeLeafCount(), 0u);
  EXPECT_EQ(m.criticalCount(), 0u);
  EXPECT_FALSE(m.integrate(sweep(stairs, {0.0, 0.0, 0.0})));
  // Switched back on, the same drive sees the stairs.
  m.setParams({.enabled = true});
  EXPECT_TRUE(drive(m, stairs, {0.0, 0.0, 0.0}).final.stairs);
}

TEST_P(ElevationMapperModes, Deterministic) {
  ElevationMapper a(testOptions(GetParam())), b(testOptions(GetParam()));
  const Drive da = drive(a, stairs, {0.0, 0.0, 0.0});
  const Drive db = drive(b, stairs, {0.0, 0.0, 0.0});
  EXPECT_EQ(da.final, db.final);
  EXPECT_EQ(a.criticalNear(0.0, 0.0, 5.0), b.criticalNear(0.0, 0.0, 5.0));
  EXPECT_EQ(a.octreeLeafCount(), b.octreeLeafCount());
}

INSTANTIATE_TEST_SUITE_P(RayModes, ElevationMapperModes,
                         ::testing::Values(ElevationRayMode::kShortRays,
                                           ElevationRayMode::kEndpointsOnly),
                         [](const auto& mode_info) {
                           return mode_info.param == ElevationRayMode::kShortRays ? "ShortRays"
                                                                                  : "EndpointsOnly";
                         });

// A hole whose bottom the laser never reaches (a 25° beam falls 0.47 m over its 1 m) is seen
// only as free space below the floor: this needs the short rays.
TEST(ElevationMapper, HoleAheadIsDetectedAndCriticalInsideOnly) {
  ElevationMapper m(testOptions(ElevationRayMode::kShortRays));
  const Drive d = drive(m, hole, {0.0, 0.0, 0.0});
  EXPECT_TRUE(d.final.hole_ahead);
  EXPECT_FALSE(d.final.stairs);
  EXPECT_TRUE(m.isCritical(1.0, 0.0));
  EXPECT_TRUE(m.isCritical(1.2, -0.3));
  EXPECT_TRUE(m.isCritical(1.4, 0.2));
  EXPECT_FALSE(m.isCritical(0.3, 0.0));   // before the hole
  EXPECT_FALSE(m.isCritical(-1.0, 0.0));  // where the robot drove
  EXPECT_FALSE(m.isCritical(1.7, 0.0));   // beyond the hole
  EXPECT_FALSE(m.isCritical(1.0, 0.7));   // beside the hole
  for (const auto& [x, y] : m.criticalNear(1.0, 0.0, 10.0)) {
    EXPECT_TRUE(x >= 0.5 && x < 1.5 && std::fabs(y) < 0.5) << x << ", " << y;
  }
  // The hole is ahead, not behind.
  EXPECT_FALSE(m.detectAhead({0.0, 0.0, M_PI}, kSensorHeight).hole_ahead);
}

TEST(ElevationMapper, CrackNarrowerThanAWheelIsNotAHole) {
  // 0.15 m along the heading: a wheel (hole_min_size_m = 0.3) rolls over it.
  ElevationMapper m(testOptions(ElevationRayMode::kShortRays));
  const Drive d = drive(m, [](double x, double) { return (x >= 0.8 && x < 0.95) ? -0.5 : 0.0; },
                        {0.0, 0.0, 0.0});
  EXPECT_FALSE(d.any_hole);
  EXPECT_EQ(m.criticalCount(), 0u);
}

TEST(ElevationMapper, ClearForgetsEverything) {
  ElevationMapper m(testOptions(ElevationRayMode::kShortRays));
  drive(m, stairs, {0.0, 0.0, 0.0});
  ASSERT_GT(m.criticalCount(), 0u);
  m.clear();
  EXPECT_EQ(m.criticalCount(), 0u);
  EXPECT_EQ(m.octreeLeafCount(), 0u);
  EXPECT_EQ(m.detections(), ElevationDetections{});
}

TEST(ElevationMapper, GroundHeightIsSubVoxel) {
  ElevationMapper m(testOptions(ElevationRayMode::kShortRays));
  drive(m, stairs, {0.0, 0.0, 0.0});
  double z = 0.0;
  ASSERT_TRUE(m.groundHeight(0.55, 0.0, 0.0, z));
  EXPECT_NEAR(z, 0.17, 0.02);  // a voxel centre would say 0.15
  EXPECT_FALSE(m.groundHeight(5.0, 5.0, 0.0, z));
}

// The throttle skips sweeps taken from where the last integrated one was; it must not change
// what is detected. The same drives with every sweep integrated (min_travel_m = 0), with the
// default throttle at 5 cm and at 2 cm per sweep (4 sweeps of 5 skipped) see the same things.
TEST(ElevationMapper, ThrottledDrivesDetectWhatUnthrottledOnesDo) {
  const std::pair<const char*, Ground> courses[] = {
      {"flat", [](double, double) { return 0.0; }},
      {"ramp10", ramp(0.4, 10.0)},
      {"ramp25", ramp(0.4, 25.0)},
      {"stairs", stairs},
      {"hole", hole},
  };
  for (const auto& [name, ground] : courses) {
    ElevationMapperOptions every = testOptions(ElevationRayMode::kShortRays);
    every.min_travel_m = 0.0;
    every.min_turn_rad = 0.0;
    ElevationMapper all(every);
    const Drive ref = drive(all, ground, {0.0, 0.0, 0.0});
    for (const double step : {0.05, 0.02}) {
      ElevationMapper m(testOptions(ElevationRayMode::kShortRays));
      const Drive d = drive(m, ground, {0.0, 0.0, 0.0}, step);
      SCOPED_TRACE(std::string(name) + " at " + std::to_string(step) + " m per sweep");
      EXPECT_EQ(d.final.small_ramp, ref.final.small_ramp);
      EXPECT_EQ(d.final.big_ramp, ref.final.big_ramp);
      EXPECT_EQ(d.final.hole_ahead, ref.final.hole_ahead);
      EXPECT_EQ(d.final.stairs, ref.final.stairs);
      EXPECT_NEAR(d.final.max_slope_deg, ref.final.max_slope_deg, 2.0);
      EXPECT_NEAR(d.final.max_step_m, ref.final.max_step_m, 0.03);
      EXPECT_EQ(d.any_hole, ref.any_hole);
      EXPECT_EQ(m.criticalCount() > 0, all.criticalCount() > 0);
    }
  }
}

// Leaf-only updates (the default) give every voxel the value OcTree::updateNode gives it: a
// weaving drive over every course, every sweep integrated, gives the same detections after
// every sweep, the same ground heights on a 2 cm lattice and the same critical cells as the
// eager reference; only the tree is larger (equal siblings are not pruned).
TEST(ElevationMapper, LeafUpdatesGiveTheEagerOcTreesVoxels) {
  const std::pair<const char*, Ground> courses[] = {
      {"ramp10", ramp(0.4, 10.0)}, {"ramp25", ramp(0.4, 25.0)}, {"stairs", stairs}, {"hole", hole}};
  for (const auto& [name, ground] : courses) {
    SCOPED_TRACE(name);
    ElevationMapperOptions lazy_o = testOptions(ElevationRayMode::kShortRays);
    lazy_o.min_travel_m = 0.0;
    lazy_o.min_turn_rad = 0.0;
    ElevationMapperOptions eager_o = lazy_o;
    eager_o.eager_octree = true;
    ElevationMapper lazy(lazy_o), eager(eager_o);
    for (int k = 0; k <= 120; ++k) {
      // Back and forth over the course, weaving, so voxels are seen again and again.
      const double x = -2.0 + 3.0 * std::fabs(std::sin(k * 0.04)), y = 0.3 * std::sin(k * 0.3);
      const Pose2D p{x, y, 0.2 * std::sin(k * 0.17) + (k % 40 < 20 ? 0.0 : 0.1)};
      const TiltedScanCloud cloud = sweep(ground, p);
      ASSERT_EQ(lazy.integrate(cloud), eager.integrate(cloud));
      const ElevationDetections a = lazy.detectAhead(p, cloud.sensor_origin.z_m);
      const ElevationDetections b = eager.detectAhead(p, cloud.sensor_origin.z_m);
      ASSERT_EQ(a, b) << "sweep " << k;
    }
    int known = 0;
    for (double gx = -1.0; gx <= 3.0; gx += 0.02) {
      for (double gy = -1.0; gy <= 1.0; gy += 0.02) {
        double za = 0.0, zb = 0.0;
        const bool ka = lazy.groundHeight(gx, gy, 0.0, za),
                   kb = eager.groundHeight(gx, gy, 0.0, zb);
        ASSERT_EQ(ka, kb) << gx << ", " << gy;
        if (ka) {
          ASSERT_EQ(za, zb) << gx << ", " << gy;
        }
        known += ka;
      }
    }
    EXPECT_GT(known, 1000);
    EXPECT_EQ(lazy.criticalCount(), eager.criticalCount());
    EXPECT_EQ(lazy.criticalNear(1.0, 0.0, 5.0), eager.criticalNear(1.0, 0.0, 5.0));
    EXPECT_GT(lazy.octreeLeafCount(), eager.octreeLeafCount()) << lazy.octreeLeafCount() << " vs " << eager.octreeLeafCount();
  }
}

TEST(ElevationMapper, ThrottleSkipsSweepsFromTheSameSpotButNotTooMany) {
  ElevationMapper m(testOptions(ElevationRayMode::kShortRays));
  const TiltedScanCloud here = sweep(stairs, {0.0, 0.0, 0.0});
  EXPECT_TRUE(m.integrate(here));
  const std::size_t leaves = m.octreeLeafCount();
  // Standing still: skipped (nothing changes), max_skipped_sweeps in a row, then integrated.
  for (int k = 0; k < m.options().max_skipped_sweeps; ++k) EXPECT_FALSE(m.integrate(here)) << k;
  EXPECT_EQ(m.octreeLeafCount(), leaves);
  EXPECT_TRUE(m.integrate(here));
  // Moving min_travel_m, or turning min_turn_rad, integrates at once.
  EXPECT_FALSE(m.integrate(sweep(stairs, {0.05, 0.0, 0.0})));
  EXPECT_TRUE(m.integrate(sweep(stairs, {0.1, 0.0, 0.0})));
  EXPECT_FALSE(m.integrate(sweep(stairs, {0.1, 0.0, 0.02})));
  EXPECT_TRUE(m.integrate(sweep(stairs, {0.1, 0.0, 0.04})));
  // min_travel_m = 0 and min_turn_rad = 0: every sweep.
  ElevationMapperOptions o = testOptions(ElevationRayMode::kShortRays);
  o.min_travel_m = 0.0;
  o.min_turn_rad = 0.0;
  ElevationMapper every(o);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(every.integrate(here));
  // clear() forgets the last sweep too.
  m.clear();
  EXPECT_TRUE(m.integrate(here));
}

// isCritical answers from a bitmap over the marks' box; far-apart marks (a box too big for
// the bitmap) fall back to the sparse set, with the same answers.
TEST(ElevationMapper, CriticalQueriesAgreeNearAndFar) {
  ElevationMapper m(testOptions(ElevationRayMode::kShortRays));
  drive(m, hole, {0.0, 0.0, 0.0});
  ASSERT_GT(m.criticalCount(), 0u);
  const auto cells = m.criticalNear(1.0, 0.0, 10.0);
  ASSERT_EQ(cells.size(), m.criticalCount());
  for (const auto& [x, y] : cells) EXPECT_TRUE(m.isCritical(x, y));
  EXPECT_FALSE(m.isCritical(-1000.0, 0.0));
  EXPECT_FALSE(m.isCritical(std::nan(""), 0.0));
  // The same hole 3 km away: the marks now span more than the bitmap may hold.
  drive(m, [](double x, double y) { return hole(x - 3000.0, y + 3000.0); }, {3000.0, -3000.0, 0.0});
  EXPECT_GT(m.criticalCount(), cells.size());
  for (const auto& [x, y] : cells) {
    EXPECT_TRUE(m.isCritical(x, y));
    EXPECT_TRUE(m.isCritical(x + 3000.0, y - 3000.0)) << x << ", " << y;
  }
  EXPECT_FALSE(m.isCritical(1500.0, -1500.0));
  EXPECT_EQ(m.criticalNear(1.0, 0.0, 10.0), cells);
}

TEST(ElevationMapper, BadOptionsNameTheField) {
  auto throws_naming = [](ElevationMapperOptions o, const std::string& field) {
    try {
      ElevationMapper m(o);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const LogicError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ElevationMapperOptions o;
  o.resolution_m = 0.0;
  throws_naming(o, "resolution_m");
  o = {};
  o.big_ramp_slope_deg = 4.0;  // below small_ramp_slope_deg
  throws_naming(o, "big_ramp_slope_deg");
  o = {};
  o.step_big_m = 0.01;
  throws_naming(o, "step_big_m");
  o = {};
  o.lookahead_m = std::numeric_limits<double>::quiet_NaN();
  throws_naming(o, "lookahead_m");
  o = {};
  o.corridor_half_width_m = -1.0;
  throws_naming(o, "corridor_half_width_m");
  o = {};
  o.hole_min_size_m = 0.0;
  throws_naming(o, "hole_min_size_m");
  o = {};
  o.stairs_min_steps = 1;
  throws_naming(o, "stairs_min_steps");
  o = {};
  o.prob_hit = 0.4;
  throws_naming(o, "prob_hit");
  o = {};
  o.min_travel_m = -0.1;
  throws_naming(o, "min_travel_m");
  o = {};
  o.max_skipped_sweeps = -1;
  throws_naming(o, "max_skipped_sweeps");
  EXPECT_NO_THROW(ElevationMapper{ElevationMapperOptions{}});
}

TEST(ElevationMapper, BadPointsThrowAndChangeNothing) {
  ElevationMapper m(testOptions(ElevationRayMode::kShortRays));
  TiltedScanCloud cloud = sweep(stairs, {0.0, 0.0, 0.0});
  cloud.hits.push_back({1.0, std::numeric_limits<double>::infinity(), 0.0});
  try {
    m.integrate(cloud);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hits["), std::string::npos) << e.what();
  }
  EXPECT_EQ(m.octreeLeafCount(), 0u);
  cloud.hits.back() = {1e7, 0.0, 0.0};  // outside the OcTree's range
  EXPECT_THROW(m.integrate(cloud), InputError);
  EXPECT_THROW(m.detectAhead({std::nan(""), 0.0, 0.0}, 0.8), InputError);
}

}  // namespace
}  // namespace ctxsar::robot
