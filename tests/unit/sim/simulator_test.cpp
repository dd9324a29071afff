#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/photo_model.hpp>
#include <ctxsar/sim/simulator.hpp>
#include <ctxsar/sim/world.hpp>
#include <filesystem>
#include <functional>
#include <random>
#include <vector>

using ctxsar::LogicError;
using namespace ctxsar::sim;
namespace cw = ctxsar::world;

namespace {

using CellFn = std::function<std::uint8_t(double x_m, double y_m)>;

/// A w_m x h_m room from (0, 0), cells of res_m, a one-cell wall border, plus inner walls where
/// `wall(x, y)` is true; terrain layers from the given functions (empty: no layer).
struct WorldSpec {
  double w_m = 10.0, h_m = 10.0, res_m = 0.1;
  std::function<bool(double, double)> wall;
  CellFn height, roughness, holes;
  double height_scale_m = 0.01;
  std::vector<Victim> victims;
  std::vector<CommStation> stations;
  std::vector<BlockEvent> events;
  Pose2 start{2.0, 5.0, 0.0};
};

World makeWorld(const WorldSpec& s) {
  cw::OccupancyGrid walls;
  auto& g = walls.geometry;
  g.width = static_cast<int>(std::lround(s.w_m / s.res_m));
  g.height = static_cast<int>(std::lround(s.h_m / s.res_m));
  g.resolution_m = s.res_m;
  walls.data.assign(static_cast<std::size_t>(g.width) * g.height, 0);
  auto layer = [&](const CellFn& f) {
    std::optional<cw::GridLayer<std::uint8_t>> l;
    if (!f) return l;
    l.emplace();
    l->geometry = g;
    l->data.resize(walls.data.size());
    for (int iy = 0; iy < g.height; ++iy)
      for (int ix = 0; ix < g.width; ++ix)
        l->data[iy * g.width + ix] = f((ix + 0.5) * s.res_m, (iy + 0.5) * s.res_m);
    return l;
  };
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const bool border = ix == 0 || iy == 0 || ix == g.width - 1 || iy == g.height - 1;
      const bool inner = s.wall && s.wall((ix + 0.5) * s.res_m, (iy + 0.5) * s.res_m);
      if (border || inner) walls.data[iy * g.width + ix] = 100;
    }
  }
  Terrain t;
  t.height = layer(s.height);
  t.height_scale_m = s.height_scale_m;
  t.roughness = layer(s.roughness);
  t.holes = layer(s.holes);
  return World(walls, t, s.victims, s.stations, s.events, s.start);
}

/// Options that keep the statistical tests fast (few beams), physics unchanged.
SimOptions fastOptions() {
  SimOptions o;
  o.laser_beams = 8;
  o.tilted_beams = 1;
  o.clutter_samples = 4;
  return o;
}

CellFn uniformRoughness(double r) {
  const auto gray = static_cast<std::uint8_t>(std::lround(r * 255.0));
  return [gray](double, double) { return gray; };
}

}  // namespace

TEST(Simulator, SameSeedSameRunDifferentSeedDifferentRun) {
  WorldSpec s;
  s.w_m = 20.0;
  s.h_m = 20.0;
  s.roughness = [](double x, double) { return static_cast<std::uint8_t>(x > 10.0 ? 200 : 0); };
  s.victims = {{0, 8.0, 6.0, 0.5, 0.3}, {1, 14.0, 12.0, 0.0, 0.0}};
  s.start = {3.0, 5.0, 0.0};
  const World w = makeWorld(s);
  auto run = [&](std::uint64_t seed) {
    Simulator sim(w, SimOptions{}, seed);
    std::vector<StepOutput> outs;
    std::vector<ctxsar::robot::Pose2D> poses, odoms;
    for (int k = 0; k < 1000; ++k) {
      const SimCommand c{0.8 + 0.5 * std::sin(k * 0.01), 0.6 * std::sin(k * 0.023)};
      outs.push_back(sim.step(c));
      poses.push_back(sim.truePose());
      odoms.push_back(sim.odometryPose());
    }
    return std::make_tuple(outs, poses, odoms);
  };
  const auto a = run(42), b = run(42), c = run(43);
  EXPECT_TRUE(std::get<0>(a) == std::get<0>(b));
  EXPECT_TRUE(std::get<1>(a) == std::get<1>(b));
  EXPECT_TRUE(std::get<2>(a) == std::get<2>(b));
  EXPECT_FALSE(std::get<2>(a) == std::get<2>(c));
  EXPECT_FALSE(std::get<0>(a) == std::get<0>(c));
}

TEST(Simulator, CannotPassThroughAWall) {
  WorldSpec s;
  s.wall = [](double x, double) { return x > 5.0 && x < 5.1; };  // one cell thick
  const World w = makeWorld(s);
  Simulator sim(w, fastOptions(), 1);
  bool collided = false;
  for (int k = 0; k < 100; ++k) collided |= sim.step({1.5, 0.0}).collided;
  EXPECT_TRUE(collided);
  EXPECT_LT(sim.truePose().x_m, 5.0 - 0.3 + 1e-9);
  EXPECT_GT(sim.truePose().x_m, 4.5);
  // Rotation in place is still possible, and backing away works.
  for (int k = 0; k < 10; ++k) sim.step({-0.5, 0.0});
  EXPECT_LT(sim.truePose().x_m, 4.4);
}

TEST(Simulator, LaserRangesMatchAHandComputedRoom) {
  WorldSpec s;
  s.start = {5.0, 5.0, 0.0};
  const World w = makeWorld(s);
  SimOptions o;
  o.laser_noise_std_m = 0.0;
  Simulator sim(w, o, 7);
  const auto& scan = sim.step({0.0, 0.0}).scan;
  ASSERT_EQ(scan.ranges_m.size(), 271u);
  EXPECT_NEAR(scan.angle_min_rad, -135.0 * M_PI / 180.0, 1e-12);
  // Inner faces of the border are at 0.1 m and 9.9 m: 4.9 m from the centre.
  EXPECT_NEAR(scan.ranges_m[135], 4.9, 1e-4);                   // ahead (+x)
  EXPECT_NEAR(scan.ranges_m[225], 4.9, 1e-4);                   // left (+y)
  EXPECT_NEAR(scan.ranges_m[45], 4.9, 1e-4);                    // right (-y)
  EXPECT_NEAR(scan.ranges_m[180], 4.9 * std::sqrt(2.0), 1e-3);  // the corner, 45 deg
  // 30 deg: hits the x = 9.9 face at 4.9 / cos 30.
  EXPECT_NEAR(scan.ranges_m[165], 4.9 / std::cos(M_PI / 6), 1e-3);
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) EXPECT_TRUE(scan.isHit(i)) << i;
}

TEST(Simulator, TiltedLaserSeesTheGroundAheadAndHolesBelow) {
  WorldSpec s;
  s.start = {3.0, 5.0, 0.0};
  SimOptions o;
  o.tilted_noise_std_m = 0.0;
  {
    Simulator sim(makeWorld(s), o, 3);
    const auto& tw = sim.step({0.0, 0.0}).tilted;
    ASSERT_EQ(tw.hits.size(), 91u);
    const auto& mid = tw.hits[45];
    EXPECT_NEAR(mid.x_m - 3.0, 0.5 / std::tan(0.165), 0.05);  // ~3 m ahead on flat ground
    EXPECT_NEAR(mid.z_m, 0.0, 1e-6);
    EXPECT_NEAR(tw.sensor_origin.z_m, 0.5, 1e-12);
  }
  s.holes = [](double x, double) {
    return static_cast<std::uint8_t>(x > 5.5 && x < 7.5 ? 0 : 254);
  };
  {
    Simulator sim(makeWorld(s), o, 3);
    const auto& tw = sim.step({0.0, 0.0}).tilted;
    // The centre beam falls into the hole and hits its far side, well below the floor.
    const auto hit = std::find_if(tw.hits.begin(), tw.hits.end(),
                                  [](const Point3d& p) { return std::fabs(p.y_m - 5.0) < 0.05; });
    ASSERT_NE(hit, tw.hits.end());
    EXPECT_NEAR(hit->x_m, 7.5, 0.11);
    EXPECT_LT(hit->z_m, -0.1);
  }
}

TEST(Simulator, RoughGroundAtSpeedCorruptsTheScan) {
  auto corrupted = [](double roughness) {
    WorldSpec s;
    s.w_m = 30.0;
    s.h_m = 10.0;
    s.roughness = uniformRoughness(roughness);
    s.start = {2.0, 5.0, 0.0};
    SimOptions o;
    o.stall_rate_per_s = 0.0;  // keep moving
    Simulator sim(makeWorld(s), o, 11);
    int bad = 0, total = 0;
    for (int k = 0; k < 100; ++k) {
      const auto& out = sim.step({1.5, 0.0});
      const auto& p = sim.truePose();
      // Beam straight ahead should see the far wall (29.9 m) or be out of range.
      const auto& scan = out.scan;
      const float r = scan.ranges_m[135];
      const double expected = 29.9 - p.x_m;
      if (std::fabs(expected - 20.0) < 0.2) continue;  // at the range limit either is right
      ++total;
      if (expected < 20.0 && std::fabs(r - expected) > 0.5) ++bad;
      if (expected > 20.0 && scan.isHit(135)) ++bad;
    }
    return static_cast<double>(bad) / total;
  };
  EXPECT_EQ(corrupted(0.0), 0.0);
  EXPECT_GT(corrupted(1.0), 0.2);
}

TEST(Simulator, OdometryDriftsMoreOnRoughGround) {
  auto drift = [](double roughness) {
    WorldSpec s;
    s.w_m = 30.0;
    s.roughness = uniformRoughness(roughness);
    SimOptions o = fastOptions();
    o.stall_rate_per_s = 0.0;
    double sum = 0.0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      Simulator sim(makeWorld(s), o, seed);
      for (int k = 0; k < 100; ++k) sim.step({1.0, 0.1});
      sum += std::hypot(sim.truePose().x_m - sim.odometryPose().x_m,
                        sim.truePose().y_m - sim.odometryPose().y_m);
    }
    return sum / 20;
  };
  const double smooth = drift(0.0), rough = drift(1.0);
  EXPECT_GT(smooth, 0.0);
  EXPECT_GT(rough, smooth * 3);
}

TEST(Simulator, AHoleEndsTheMission) {
  WorldSpec s;
  s.holes = [](double x, double) {
    return static_cast<std::uint8_t>(x > 7.0 && x < 8.0 ? 0 : 254);
  };
  Simulator sim(makeWorld(s), fastOptions(), 5);
  for (int k = 0; k < 100; ++k) sim.step({1.0, 0.0});
  EXPECT_FALSE(sim.alive());
  EXPECT_EQ(sim.fate(), Fate::kFellInHole);
  ASSERT_TRUE(sim.timeToLive());
  EXPECT_NEAR(*sim.timeToLive(), 5.0, 0.3);
  const auto pose = sim.truePose();
  EXPECT_NEAR(sim.time(), 10.0, 1e-6);  // time still advances
  EXPECT_TRUE(sim.step({1.0, 0.0}).scan.ranges_m.empty());
  EXPECT_EQ(sim.truePose(), pose);
}

// Roll-over follows the base's stability (docs/simulation.md, "Roll-over"): with the default
// P3-AT-class geometry the static pitch limit is atan(0.135 / 0.25) = 28.4 deg and the lateral one
// atan(0.20 / 0.25) = 38.7 deg; below them, the pitch rate of a slope change taken fast tips it.
namespace {
/// A ramp of `slope_deg` rising along +x from x = 8 m (cells of 0.1 m, heights of 1 cm), the
/// robot 2 m before its foot, facing it.
WorldSpec rampWorld(double slope_deg) {
  WorldSpec s;
  s.w_m = 20.0;
  s.height = [slope_deg](double x, double) {
    const double h = std::clamp((x - 8.0) * std::tan(slope_deg * M_PI / 180.0), 0.0, 2.5);
    return static_cast<std::uint8_t>(std::lround(h / 0.01));
  };
  s.start = {6.0, 5.0, 0.0};  // 2 m before the foot
  return s;
}
/// Drives straight at v (heading yaw) for 30 s or until the mission ends: how many of 20 seeds
/// rolled over.
int rolledOver(const World& w, double v, int seeds = 20) {
  int rolled = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    Simulator sim(w, fastOptions(), static_cast<std::uint64_t>(seed));
    for (int k = 0; k < 300 && sim.alive(); ++k) sim.step({v, 0.0});
    rolled += sim.fate() == Fate::kRolledOver;
  }
  return rolled;
}
}  // namespace

TEST(Simulator, ASlopePastTheStaticLimitTipsTheRobotAtAnySpeed) {
  const World steep = makeWorld(rampWorld(32.0));  // past 28.4 deg
  EXPECT_EQ(rolledOver(steep, 0.1), 20);
  const World climbable = makeWorld(rampWorld(19.3));  // the P3-AT's rated 35 % grade
  EXPECT_EQ(rolledOver(climbable, 0.3), 0);
  EXPECT_EQ(rolledOver(climbable, 1.0), 0);
  // Across a slope the track width holds it up to 38.7 deg: a 32 deg side slope is safe, 42 is
  // not. The robot drives along y on a slope rising along x.
  for (const auto& [slope_deg, expected] : {std::pair{32.0, 0}, std::pair{42.0, 5}}) {
    WorldSpec s;
    s.w_m = 20.0;
    s.height_scale_m = 0.05;
    s.height = [slope = slope_deg](double x, double) {
      return static_cast<std::uint8_t>(std::lround(x * std::tan(slope * M_PI / 180.0) / 0.05));
    };
    s.start = {5.0, 2.0, M_PI / 2};
    EXPECT_EQ(rolledOver(makeWorld(s), 0.3, 5), expected) << slope_deg << " deg side slope";
  }
}

TEST(Simulator, ASlopeChangeTakenFastTipsTheRobot) {
  // 26 deg: statically safe (2.4 deg of margin), but entering it the nose pitches up at v times
  // the change of slope per metre; the rotational energy of that lifts the centre of mass past
  // the rear axle from about 0.65 m/s (measured on this ramp).
  const World w = makeWorld(rampWorld(26.0));
  EXPECT_EQ(rolledOver(w, 0.2), 0);
  EXPECT_EQ(rolledOver(w, 0.5), 0);
  // Fast, it tips unless the ramp's foot stalls it first (slopes add to hardness).
  EXPECT_GE(rolledOver(w, 1.0), 16);
  EXPECT_GE(rolledOver(w, 1.5), 16);
}

TEST(Simulator, StallProbabilityGrowsWithSpeedAndRoughness) {
  auto stalledShare = [](double roughness, double v) {
    WorldSpec s;
    s.w_m = 30.0;
    s.roughness = uniformRoughness(roughness);
    const World w = makeWorld(s);
    int n = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      Simulator sim(w, fastOptions(), 1000 + seed);
      for (int k = 0; k < 100; ++k) sim.step({v, 0.0});
      n += !sim.stalls().empty();
    }
    return n;
  };
  const int smooth = stalledShare(0.0, 1.0);
  const int slow = stalledShare(0.5, 0.5);   // expected ~22% of 200
  const int fast = stalledShare(0.5, 1.0);   // ~63%
  const int rough = stalledShare(1.0, 0.5);  // ~39%
  EXPECT_EQ(smooth, 0);
  EXPECT_GT(fast, slow + 40);
  EXPECT_GT(rough, slow + 15);
}

TEST(Simulator, AStalledRobotEscapesByManoeuvringNotByPushing) {
  WorldSpec s;
  s.w_m = 40.0;
  s.roughness = uniformRoughness(1.0);
  const World w = makeWorld(s);
  auto escaped = [&](bool fine, int& timeouts) {
    int n = 0;
    timeouts = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      Simulator sim(w, fastOptions(), 5000 + seed);
      while (!sim.stalled() && sim.time() < 60.0) sim.step({1.5, 0.0});
      if (!sim.stalled()) continue;  // (never happens at this rate)
      for (int k = 0; k < 700 && sim.stalled(); ++k) {
        const SimCommand c = fine ? SimCommand{(k / 2) % 2 ? 0.15 : -0.15, (k / 2) % 2 ? 0.4 : -0.4}
                                  : SimCommand{1.0, 0.0};
        sim.step(c);
      }
      n += sim.alive() && !sim.stalled();
      if (sim.fate() == Fate::kStallTimeout) {
        ++timeouts;
        EXPECT_DOUBLE_EQ(*sim.timeToLive(), sim.stalls().back().start_s);
      }
    }
    return n;
  };
  int fine_timeouts = 0, coarse_timeouts = 0;
  const int fine = escaped(true, fine_timeouts);
  const int coarse = escaped(false, coarse_timeouts);
  EXPECT_GT(fine, 170);
  EXPECT_LT(coarse, 30);
  EXPECT_GT(coarse_timeouts, 150);  // pushing for 60 s: unsolvable
}

TEST(PhotoModel, ElevatedVictimsNeedDistanceAndViewpointsHelpOnlyPastTheOcclusion) {
  const PhotoModel m;
  // An elevated victim (2 m): too close it is out of the frame; far, resolution drops.
  const double near = m.shotProbability(2.0, 1.0);
  const double mid = m.shotProbability(2.0, 4.5);
  const double far = m.shotProbability(2.0, 15.0);
  EXPECT_LT(near, 0.3);
  EXPECT_GT(mid, 0.8);
  EXPECT_LT(far, mid / 2);
  EXPECT_LT(m.shotProbability(2.0, 2.0), mid);
  EXPECT_NEAR(m.shotProbability(0.5, 0.0), 0.95, 1e-12);  // max_success, at the camera's height
  // docs/simulation.md's example: occlusion 0.7 at 2 m, one shot from each of k viewpoints.
  const double q = m.shotProbability(0.0, 2.0);
  EXPECT_NEAR(PhotoModel::expectedSuccess(q, 0.7, 1), 0.28, 0.005);
  EXPECT_NEAR(PhotoModel::expectedSuccess(q, 0.7, 2), 0.49, 0.005);
  EXPECT_NEAR(PhotoModel::expectedSuccess(q, 0.7, 3), 0.63, 0.005);
  EXPECT_EQ(PhotoModel::expectedSuccess(q, 1.0, 5), 0.0);
  EXPECT_EQ(PhotoModel::expectedSuccess(q, 0.3, 0), 0.0);
  EXPECT_THROW(PhotoModel(PhotoModelOptions{.max_success = 1.5}), LogicError);
}

// 10^5 simulated victims per case, each shot once from each of k distinct viewpoints (30 deg
// apart and more), through the VictimPhotos the simulator's takePhoto() uses: the share
// photographed matches 1 - (1 - q(1 - o))^k within 3 standard errors (the bound; the seed
// is fixed, so the check is deterministic). Shots repeated from one
// viewpoint give a new chance only at q: (1 - o)(1 - (1 - q)^k).
TEST(PhotoModel, VictimPhotosDrawTheModelsFormula) {
  constexpr int kVictims = 100000;
  constexpr double kSeparation = 30.0 * M_PI / 180.0;
  constexpr double q = 0.8;
  std::mt19937_64 rng(20090101);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto u01 = [&] { return uniform(rng); };
  for (const double occlusion : {0.2, 0.5, 0.7}) {
    for (int k = 1; k <= 4; ++k) {
      for (const bool distinct : {true, false}) {
        int photographed = 0;
        for (int v = 0; v < kVictims; ++v) {
          VictimPhotos photos;
          bool shown = false;
          for (int shot = 0; shot < k; ++shot) {
            const double bearing =
                distinct ? shot * 1.0 : 0.01 * shot;  // 57 deg apart, or one place
            shown |= photos.shoot(bearing, q, occlusion, kSeparation, u01).shows_victim;
          }
          EXPECT_EQ(photos.distinctViewpoints(), distinct ? k : 1);
          photographed += shown;
        }
        const double expected = distinct ? PhotoModel::expectedSuccess(q, occlusion, k)
                                         : (1.0 - occlusion) * (1.0 - std::pow(1.0 - q, k));
        const double se = std::sqrt(expected * (1.0 - expected) / kVictims);
        EXPECT_NEAR(static_cast<double>(photographed) / kVictims, expected, 3.0 * se)
            << "occlusion " << occlusion << ", k " << k
            << (distinct ? " viewpoints" : " shots from one viewpoint");
      }
    }
  }
}

TEST(Simulator, PhotosCountDistinctViewpoints) {
  WorldSpec s;
  s.victims = {{0, 6.0, 5.0, 0.0, 0.0}};  // unoccluded: every viewpoint sees it
  s.start = {4.0, 5.0, 0.0};
  SimOptions o = fastOptions();
  Simulator sim(makeWorld(s), o, 9);
  EXPECT_THROW(sim.takePhoto(0), LogicError);  // not yet reported
  bool seen = false;
  for (int k = 0; k < 100 && !seen; ++k)
    for (const auto& d : sim.step({0.0, 0.0}).detections) seen |= d.id == 0;
  ASSERT_TRUE(seen);
  const auto a = sim.takePhoto(0);
  EXPECT_TRUE(a.in_view);
  EXPECT_EQ(a.distinct_viewpoints, 1);
  EXPECT_NEAR(a.distance_m, 2.0, 1e-9);
  EXPECT_EQ(sim.takePhoto(0).distinct_viewpoints, 1);  // same place
  // Drive round to the side of the victim: a new viewpoint.
  for (int k = 0; k < 16; ++k) sim.step({0.0, 1.0});  // turn to ~+90 deg
  for (int k = 0; k < 20; ++k) sim.step({1.0, 0.0});  // 2 m up
  const auto b = sim.takePhoto(0);
  EXPECT_EQ(b.distinct_viewpoints, 2);
  // Unoccluded, each shot in view has the shot chance q of its distance.
  const PhotoModel model(o.photo);
  for (const auto& shot : {a, b}) {
    EXPECT_TRUE(shot.in_view);
    EXPECT_GT(shot.probability, 0.5);
    EXPECT_DOUBLE_EQ(shot.probability, model.shotProbability(0.0, shot.distance_m));
  }
}

TEST(Simulator, VictimSensorFindsVictimsWithStableIdsAndFalsePositivesInClutter) {
  auto run = [](double roughness, int& true_hits, int& fps, bool& fp_photo_shows) {
    WorldSpec s;
    s.w_m = 20.0;
    s.roughness = uniformRoughness(roughness);
    s.victims = {{0, 6.0, 5.5, 0.3, 0.2}};
    SimOptions o = fastOptions();
    o.clutter_samples = 16;
    Simulator sim(makeWorld(s), o, 21);
    true_hits = fps = 0;
    fp_photo_shows = false;
    for (int k = 0; k < 3000; ++k) {
      for (const auto& d : sim.step({0.0, 0.0}).detections) {
        if (d.id == 0) {
          ++true_hits;
          // Within 5 standard deviations of the noise at the sensor's range (2x the nominal):
          // hundreds of detections, so a 4-sigma error is expected now and then.
          const double bound = 5.0 * 2.0 * o.victim_pos_noise_std_m;
          EXPECT_NEAR(d.x_m, 6.0, bound);
          EXPECT_NEAR(d.y_m, 5.5, bound);
        } else {
          EXPECT_GE(d.id, 1);
          EXPECT_FALSE(sim.isTrueVictim(d.id));
          ++fps;
          const auto photo = sim.takePhoto(d.id);
          fp_photo_shows |= photo.shows_victim;
          EXPECT_EQ(photo.probability, 0.0);
        }
      }
    }
  };
  int clean_true = 0, clean_fp = 0, clutter_true = 0, clutter_fp = 0;
  bool clean_shows = false, clutter_shows = false;
  run(0.0, clean_true, clean_fp, clean_shows);
  run(1.0, clutter_true, clutter_fp, clutter_shows);
  EXPECT_GT(clean_true, 200);  // 600 runs, p ~ 0.6
  EXPECT_GT(clutter_fp, 40);   // ~0.15 per run
  EXPECT_GT(clutter_fp, clean_fp + 30);
  EXPECT_FALSE(clean_shows);
  EXPECT_FALSE(clutter_shows);
}

TEST(Simulator, BatteryDrainsFasterWhenDrivingAndOnRoughGround) {
  auto level = [](double roughness, double v) {
    WorldSpec s;
    s.w_m = 40.0;
    s.roughness = uniformRoughness(roughness);
    SimOptions o = fastOptions();
    o.stall_rate_per_s = 0.0;
    Simulator sim(makeWorld(s), o, 4);
    for (int k = 0; k < 200; ++k) sim.step({v, 0.0});
    return sim.battery();
  };
  const double idle = level(0.0, 0.0), drive = level(0.0, 1.0), rough = level(1.0, 1.0);
  EXPECT_NEAR(idle, 1.0 - 20.0 / 3600.0, 1e-9);
  EXPECT_LT(drive, idle);
  EXPECT_LT(rough, drive);
  EXPECT_GE(rough, 0.0);
}

TEST(Simulator, CommunicationWithinRangeOfAStation) {
  WorldSpec s;
  s.w_m = 20.0;
  s.stations = {{2.0, 5.0, 3.0}};
  Simulator sim(makeWorld(s), fastOptions(), 1);
  sim.step({0.0, 0.0});
  EXPECT_TRUE(sim.inComm());
  for (int k = 0; k < 50; ++k) sim.step({1.0, 0.0});
  EXPECT_FALSE(sim.inComm());
}

TEST(Simulator, AnEventBlocksAPassageAtItsTime) {
  auto run = [](bool with_event, double& beam_before, double& beam_after) {
    WorldSpec s;
    // A wall at x = 5 with a door for y in [4, 6].
    s.wall = [](double x, double y) { return x > 5.0 && x < 5.1 && (y < 4.0 || y > 6.0); };
    if (with_event) s.events = {{3.0, 5.05, 4.0, 5.05, 6.0, 0.2}};
    SimOptions o = fastOptions();
    o.laser_beams = 3;  // -135, 0, +135 deg
    o.laser_noise_std_m = 0.0;
    Simulator sim(makeWorld(s), o, 8);
    beam_before = sim.step({0.0, 0.0}).scan.ranges_m[1];
    EXPECT_FALSE(sim.isWallAt(5.05, 5.0));
    for (int k = 0; k < 35; ++k) sim.step({0.0, 0.0});
    beam_after = sim.lastOutput().scan.ranges_m[1];
    EXPECT_EQ(sim.isWallAt(5.05, 5.0), with_event);
    for (int k = 0; k < 60; ++k) sim.step({1.0, 0.0});
    return sim.truePose().x_m;
  };
  double before = 0, after = 0;
  EXPECT_GT(run(false, before, after), 6.0);
  EXPECT_NEAR(before, 7.9, 1e-3);
  EXPECT_NEAR(after, 7.9, 1e-3);
  EXPECT_LT(run(true, before, after), 5.0 - 0.2);
  EXPECT_NEAR(before, 7.9, 1e-3);
  EXPECT_LT(after, 3.0);
}

TEST(Simulator, HazardScaleMakesStallsLikelierAndEscapesSlower) {
  WorldSpec s;
  s.w_m = 30.0;
  s.roughness = uniformRoughness(0.5);
  const World w = makeWorld(s);
  auto options = [](double scale) {
    SimOptions o = fastOptions();
    o.hazard_scale = scale;
    return o;
  };
  // Onset: the same seed draws the same numbers until its first stall, and a higher rate turns
  // a draw into a stall sooner: per seed, the first stall comes no later at a higher scale.
  auto firstStall = [&](double scale, std::uint64_t seed) {
    Simulator sim(w, options(scale), 1000 + seed);
    for (int k = 0; k < 100 && sim.stalls().empty(); ++k) sim.step({0.5, 0.0});
    return sim.stalls().empty() ? 1e9 : sim.stalls().front().start_s;
  };
  int half = 0, one = 0, more = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const double a = firstStall(0.5, seed), b = firstStall(1.0, seed), c = firstStall(1.5, seed);
    EXPECT_LE(c, b) << "seed " << seed;
    EXPECT_LE(b, a) << "seed " << seed;
    half += a < 1e9;
    one += b < 1e9;
    more += c < 1e9;
  }
  EXPECT_GT(one, half + 10);  // expected ~24, ~44, ~63 of 200
  EXPECT_GT(more, one + 10);
  // Escape: the fine manoeuvre of the test above frees fewer robots within 3 s at scale 3.
  auto escapes = [&](double scale) {
    WorldSpec r = s;
    r.w_m = 40.0;
    r.roughness = uniformRoughness(1.0);
    const World rough = makeWorld(r);
    int n = 0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      Simulator sim(rough, options(scale), 5000 + seed);
      while (!sim.stalled() && sim.time() < 60.0) sim.step({1.5, 0.0});
      for (int k = 0; k < 30 && sim.stalled(); ++k)
        sim.step({(k / 2) % 2 ? 0.15 : -0.15, (k / 2) % 2 ? 0.4 : -0.4});
      n += sim.alive() && !sim.stalled();
    }
    return n;
  };
  EXPECT_GT(escapes(1.0), escapes(3.0) + 20);
  EXPECT_THROW(Simulator(w, options(0.0), 1), LogicError);
  EXPECT_THROW(Simulator(w, options(-1.0), 1), LogicError);
}

TEST(Simulator, RejectsBadOptionsAndCommands) {
  const World w = makeWorld(WorldSpec{});
  SimOptions o;
  o.dt_s = 1.0;
  EXPECT_THROW(Simulator(w, o, 1), LogicError);
  Simulator sim(w, SimOptions{}, 1);
  EXPECT_THROW(sim.step({std::nan(""), 0.0}), LogicError);
}

TEST(Simulator, RunsOnTheDefaultWorldWithoutLeavingTheFloor) {
  const World w = World::load(std::filesystem::path(CTXSAR_SOURCE_DIR) / "maps" /
                              "german_open_2008" / "world.yaml");
  Simulator sim(w, SimOptions{}, 2008);
  int with_hits = 0;
  for (int k = 0; k < 1200 && sim.alive(); ++k) {
    // A reactive wanderer: turn away when something is close ahead.
    const auto& scan = sim.lastOutput().scan;
    double front = 20.0;
    for (std::size_t i = 115; i < 156 && i < scan.ranges_m.size(); ++i)
      if (scan.isHit(i)) front = std::min(front, static_cast<double>(scan.ranges_m[i]));
    const auto& out = sim.step(front < 1.2 ? SimCommand{0.0, 1.0} : SimCommand{0.5, 0.0});
    if (!sim.alive()) break;
    ASSERT_TRUE(out.scan.valid());
    with_hits += std::any_of(out.scan.ranges_m.begin(), out.scan.ranges_m.end(),
                             [](float r) { return std::isfinite(r); });
    ASSERT_TRUE(w.isFloorAt(sim.truePose().x_m, sim.truePose().y_m) ||
                w.isHoleAt(sim.truePose().x_m, sim.truePose().y_m));
  }
  EXPECT_GT(with_hits, 100);
  EXPECT_GT(sim.distanceTravelled(), 5.0);
  EXPECT_LT(sim.battery(), 1.0);
}

namespace {

/// A random world for the ray-cast equivalence test: walls of random boxes, smooth random
/// ground (up to 0.6 m: the horizontal laser at 0.3 m and the pitched tilted one hit it),
/// rubble (pitch and roll tilt the horizontal laser into the ground) and a few holes.
WorldSpec randomWorld(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  WorldSpec s;
  s.w_m = 30.0;
  s.h_m = 24.0;
  s.res_m = 0.2;
  std::vector<std::array<double, 4>> boxes;
  for (int k = 0; k < 25; ++k) {
    const double x = 1.0 + 28.0 * u(rng), y = 1.0 + 22.0 * u(rng);
    const double a = 0.2 + 3.0 * u(rng), b = 0.2 + 0.6 * u(rng);
    if (std::hypot(x - 3.0, y - 12.0) < 3.0) continue;  // keep the start clear
    boxes.push_back(k % 2 ? std::array{x, y, x + a, y + b} : std::array{x, y, x + b, y + a});
  }
  s.wall = [boxes](double x, double y) {
    for (const auto& b : boxes)
      if (x >= b[0] && x <= b[2] && y >= b[1] && y <= b[3]) return true;
    return false;
  };
  const double f1 = 0.2 + u(rng), f2 = 0.2 + u(rng), p1 = 6.0 * u(rng), p2 = 6.0 * u(rng);
  s.height = [=](double x, double y) {
    const double z = 0.25 * (1.0 + std::sin(f1 * x + p1) * std::cos(f2 * y + p2)) +
                     (x > 15.0 && x < 20.0 ? 0.04 * (x - 15.0) : 0.0);
    return static_cast<std::uint8_t>(std::clamp(z, 0.0, 0.6) / 0.01);
  };
  s.roughness = [=](double x, double y) {
    return static_cast<std::uint8_t>(std::sin(0.7 * x + p2) * std::sin(0.5 * y + p1) > 0.3 ? 200
                                                                                           : 0);
  };
  const double hx = 8.0 + 18.0 * u(rng), hy = 2.0 + 20.0 * u(rng);
  s.holes = [=](double x, double y) {
    return static_cast<std::uint8_t>(std::hypot(x - hx, y - hy) < 0.7 ? 0 : 255);
  };
  s.events = {{3.0, 6.0, 8.0, 6.0, 16.0, 0.3}, {9.0, 4.0, 13.0, 9.0, 13.0, 0.5}};
  s.start = {3.0, 12.0, 0.0};
  return s;
}

}  // namespace

// The ray-cast acceleration (SimOptions::ray_skip_max_cells) only skips cells the plain loop
// would have stepped through: every output of every step is bit-identical to the plain cast's.
TEST(Simulator, SkippingRayCastGivesExactlyThePlainCastsOutputs) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const World w = makeWorld(randomWorld(seed));
    SimOptions plain_o;
    plain_o.ray_skip_max_cells = 0;
    plain_o.tilt_rough_std_rad = 0.2;  // rock the horizontal laser into the ground often
    SimOptions fast_o = plain_o;
    fast_o.ray_skip_max_cells = seed % 2 ? 16 : 5;
    Simulator plain(w, plain_o, seed), fast(w, fast_o, seed);
    std::mt19937_64 rng(100 + seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int ground_hits = 0;
    for (int k = 0; k < 400 && plain.alive(); ++k) {
      const auto& scan = plain.lastOutput().scan;
      double front = 20.0;
      for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
        const double a = scan.angleOf(static_cast<int>(i));
        if (std::fabs(a) < 0.4 && scan.isHit(i))
          front = std::min(front, static_cast<double>(scan.ranges_m[i]));
      }
      const SimCommand cmd = front < 1.0 ? SimCommand{0.0, 1.5} : SimCommand{0.8, 0.6 * u(rng)};
      const StepOutput& a = plain.step(cmd);
      const StepOutput& b = fast.step(cmd);
      ASSERT_TRUE(a == b) << "seed " << seed << ", step " << k;
      ASSERT_EQ(plain.truePose().x_m, fast.truePose().x_m);
      for (std::size_t i = 0; i < a.scan.ranges_m.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a.scan.ranges_m[i]),
                  std::bit_cast<std::uint32_t>(b.scan.ranges_m[i]));
      ground_hits += static_cast<int>(a.tilted.hits.size());
    }
    EXPECT_GT(ground_hits, 1000) << "seed " << seed;
  }
}

TEST(Simulator, SkippingRayCastGivesExactlyThePlainCastsOutputsOnTheDefaultWorld) {
  const World w = World::load(std::filesystem::path(CTXSAR_SOURCE_DIR) / "maps" /
                              "german_open_2008" / "world.yaml");
  SimOptions plain_o;
  plain_o.ray_skip_max_cells = 0;
  Simulator plain(w, plain_o, 2008), fast(w, SimOptions{}, 2008);
  for (int k = 0; k < 600 && plain.alive(); ++k) {
    const auto& scan = plain.lastOutput().scan;
    double front = 20.0;
    for (std::size_t i = 115; i < 156 && i < scan.ranges_m.size(); ++i)
      if (scan.isHit(i)) front = std::min(front, static_cast<double>(scan.ranges_m[i]));
    const SimCommand cmd = front < 1.2 ? SimCommand{0.0, 1.0} : SimCommand{0.5, 0.0};
    ASSERT_TRUE(plain.step(cmd) == fast.step(cmd)) << "step " << k;
  }
  EXPECT_GT(plain.distanceTravelled(), 5.0);
}

// Common random numbers (docs/simulation.md, "Random numbers"): every source draws from its own
// stream, and stall onsets are drawn by place. A laser with twice the beams draws twice the
// range noise, and nothing else moves: the same scripted commands meet the same stalls, the same
// detections and the same photos.
TEST(Simulator, ALaserWithMoreBeamsChangesNoOtherSourcesLuck) {
  WorldSpec s;
  s.w_m = 30.0;
  s.h_m = 20.0;
  s.roughness = [](double x, double y) {
    return static_cast<std::uint8_t>(x > 8.0 && x < 20.0 && y > 4.0 ? 180 : 0);
  };
  s.victims = {{0, 10.0, 8.0, 0.3, 0.4}, {1, 16.0, 12.0, 1.2, 0.1}, {2, 22.0, 6.0, 0.0, 0.6}};
  s.start = {3.0, 8.0, 0.0};
  const World w = makeWorld(s);
  struct Trace {
    std::vector<StallInterval> stalls;
    std::vector<std::vector<VictimDetection>> detections;
    std::vector<bool> photos;
    std::vector<double> photo_chances;
    std::vector<ctxsar::robot::Pose2D> poses;
    double ttl = -1.0;
  };
  auto run = [&](int beams) {
    SimOptions o;
    o.laser_beams = beams;
    Simulator sim(w, o, 77);
    Trace t;
    for (int k = 0; k < 3000 && sim.alive(); ++k) {
      // Wander, and wriggle while stalled, as a scripted robot would.
      const SimCommand c = sim.stalled() ? SimCommand{(k / 3) % 2 ? 0.15 : -0.15, 0.4}
                                         : SimCommand{0.7, 0.5 * std::sin(k * 0.013)};
      const auto& out = sim.step(c);
      t.poses.push_back(sim.truePose());
      if (!out.victim_sensor_ran) continue;
      t.detections.push_back(out.detections);
      for (const auto& d : out.detections) {
        const auto photo = sim.takePhoto(d.id);
        t.photos.push_back(photo.shows_victim);
        t.photo_chances.push_back(photo.probability);
      }
    }
    t.stalls = sim.stalls();
    t.ttl = sim.timeToLive().value_or(-1.0);
    return t;
  };
  const Trace a = run(271), b = run(541);
  ASSERT_FALSE(a.stalls.empty());  // the script does meet stalls and victims
  ASSERT_GT(a.photos.size(), 5u);
  EXPECT_EQ(a.stalls, b.stalls);
  EXPECT_EQ(a.detections, b.detections);
  EXPECT_EQ(a.photos, b.photos);
  EXPECT_EQ(a.photo_chances, b.photo_chances);
  EXPECT_EQ(a.poses, b.poses);
  EXPECT_EQ(a.ttl, b.ttl);
}

// Stalls by place: the luck of a cell is the same whatever drove there before, so two robots
// that reach the same rubble by different paths meet the same stall in it.
TEST(Simulator, StallsAreDrawnByPlace) {
  WorldSpec s;
  s.w_m = 30.0;
  s.roughness = [](double x, double) { return static_cast<std::uint8_t>(x > 15.0 ? 255 : 0); };
  // Two approaches over smooth floor from different starts at different speeds (so a different
  // number of steps, and of odometry draws, before the rubble), then straight on into it at 1 m/s:
  // in the rubble the slip differs too, but each robot enters the same cells in the same order.
  auto stallAt = [&](bool detour) {
    s.start = {detour ? 3.0 : 8.0, 5.0, 0.0};
    Simulator sim(makeWorld(s), fastOptions(), 5);
    for (int k = 0; k < 400 && sim.truePose().x_m < 12.0; ++k) sim.step({detour ? 0.4 : 1.2, 0.0});
    for (int k = 0; k < 400 && sim.alive() && !sim.stalled(); ++k) sim.step({1.0, 0.0});
    return sim.stalled() ? std::floor(sim.truePose().x_m / 0.1) : -1.0;
  };
  const double a = stallAt(false), b = stallAt(true);
  EXPECT_GT(a, 150.0);  // in the rubble
  EXPECT_EQ(a, b);
}

// A raised walkway between walls (the generated worlds' ramps and stairs have walls of height 0
// along them): walls are not ground, so the surface next to them is the walkway's and the body
// does not lean toward the wall. With walls mixed into the surface, the sample half a cell from
// the wall would drop by 0.24 m, a false roll of 22 deg that counts as slope in the stall hazard.
TEST(Simulator, WallsBesideARaisedWalkwayAreNotGround) {
  WorldSpec s;
  s.w_m = 20.0;
  s.wall = [](double, double y) { return y > 4.0 && y < 4.1; };
  // 0.8 m up, the wall at 0 (as the generator writes walls).
  s.height = [](double, double y) { return static_cast<std::uint8_t>(y > 4.0 && y < 4.1 ? 0 : 80); };
  s.start = {2.0, 4.42, 0.0};  // the footprint 2 cm clear of the wall
  const World w = makeWorld(s);
  int stalls = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Simulator sim(w, fastOptions(), seed);
    for (int k = 0; k < 100 && sim.alive(); ++k) sim.step({1.0, 0.0});
    EXPECT_TRUE(sim.alive());
    EXPECT_NEAR(sim.truePose().y_m, 4.42, 1e-9);
    stalls += static_cast<int>(sim.stalls().size());
  }
  EXPECT_EQ(stalls, 0);
}
