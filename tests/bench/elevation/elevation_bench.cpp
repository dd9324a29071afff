// Costs of the elevation mapper (docs/elevation.md, "Measured") on the mission's sensor: the
// simulator's tilted laser (91 beams over 90°, 0.5 m high, pitched 0.165 rad down, 8 m range,
// 1 cm range noise) on a robot driving a 2.5-D course of rubble bumps, a 10° ramp, stairs and a
// hole, at 10 Hz.
//   BM_ElevationStep/<cm>     integrate + detectAhead of one sweep, as the mission's S step
//                             calls them, the robot moving <cm> per step (0: standing still)
//   BM_ElevationIsCritical    one isCritical(x, y) of the planner's clearance field (every 0.2 m
//                             cell of a 40 m box) with the course's critical cells marked
//   BM_ElevationCriticalNear  one criticalNear(x, y, 10 m), the snapshot's query
// Everything is generated from fixed seeds.

#include <benchmark/benchmark.h>

#include <cmath>
#include <ctxsar/robot/elevation_mapper.hpp>
#include <random>
#include <vector>

namespace {

using ctxsar::robot::ElevationMapper;
using ctxsar::robot::Pose2D;
using ctxsar::robot::TiltedScanCloud;

constexpr int kBeams = 91;
constexpr double kFovRad = 90.0 * M_PI / 180.0;
constexpr double kRangeM = 8.0;
constexpr double kHeightM = 0.5;
constexpr double kPitchRad = 0.165;
constexpr double kNoiseM = 0.01;

// The course along +x: rubble bumps (5 cm) everywhere, a 10° ramp from x = 8 m up to a 0.5 m
// plateau, 0.17 m stairs down from x = 16 m, a 1 m x 1 m hole at x = 22 m beside the path.
double ground(double x, double y) {
  double z = 0.03 * std::sin(3.1 * x) * std::cos(2.3 * y) + 0.02 * std::sin(7.7 * x + 1.3 * y);
  if (x >= 8.0) z += std::min(0.5, (x - 8.0) * std::tan(10.0 * M_PI / 180.0));
  if (x >= 16.0) z -= 0.17 * std::min(3.0, std::floor((x - 16.0) / 0.3) + 1.0);
  if (x >= 22.0 && x < 23.0 && y >= 0.1 && y < 1.1) z -= 0.6;
  return z;
}

TiltedScanCloud sweep(const Pose2D& pose, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, kNoiseM);
  TiltedScanCloud cloud;
  const double z0 = ground(pose.x_m, pose.y_m) + kHeightM;
  cloud.sensor_origin = {pose.x_m, pose.y_m, z0};
  const double ca = std::cos(kPitchRad), sa = std::sin(kPitchRad);
  for (int i = 0; i < kBeams; ++i) {
    const double phi = -kFovRad / 2.0 + i * kFovRad / (kBeams - 1);
    const double lx = ca * std::cos(phi), ly = std::sin(phi), lz = -sa * std::cos(phi);
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    const double dx = c * lx - s * ly, dy = s * lx + c * ly, dz = lz;
    auto below = [&](double t) {
      return z0 + t * dz <= ground(pose.x_m + t * dx, pose.y_m + t * dy);
    };
    double t = 0.0;
    bool hit = false;
    for (; t <= kRangeM; t += 0.02) {
      if (below(t)) {
        hit = true;
        break;
      }
    }
    if (!hit) {
      cloud.no_returns.push_back(
          {pose.x_m + kRangeM * dx, pose.y_m + kRangeM * dy, z0 + kRangeM * dz});
      continue;
    }
    double lo = std::max(0.0, t - 0.02), hi = t;
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      (below(mid) ? hi : lo) = mid;
    }
    hi += noise(rng);
    cloud.hits.push_back({pose.x_m + hi * dx, pose.y_m + hi * dy, z0 + hi * dz});
  }
  return cloud;
}

struct Course {
  std::vector<Pose2D> poses;
  std::vector<TiltedScanCloud> clouds;
};

// A drive of `steps` S steps, `step_m` per step, weaving gently (±0.3 rad) along the course.
Course drive(double step_m, int steps, unsigned seed) {
  std::mt19937 rng(seed);
  Course c;
  Pose2D p{0.0, 0.0, 0.0};
  for (int k = 0; k < steps; ++k) {
    p.yaw_rad = 0.3 * std::sin(0.02 * k);
    c.poses.push_back(p);
    c.clouds.push_back(sweep(p, rng));
    p.x_m += step_m * std::cos(p.yaw_rad);
    p.y_m += step_m * std::sin(p.yaw_rad);
  }
  return c;
}

// The mission's S step: integrate, and read the corridor ahead when the sweep was integrated.
void BM_ElevationStep(benchmark::State& state) {
  const double step_m = static_cast<double>(state.range(0)) / 100.0;
  // 25 m of course at 5 cm per step (500 steps); standing still: 100 sweeps at the start.
  const int steps = step_m > 0.0 ? static_cast<int>(25.0 / step_m) : 100;
  const Course c = drive(step_m, steps, 7);
  ElevationMapper m;
  std::size_t k = 0, integrated = 0, calls = 0, holes = 0, ramps = 0;
  for (auto _ : state) {
    const TiltedScanCloud& cloud = c.clouds[k];
    if (m.integrate(cloud)) {
      ++integrated;
      const auto& d = m.detectAhead(c.poses[k], cloud.sensor_origin.z_m);
      holes += d.hole_ahead;
      ramps += d.small_ramp || d.big_ramp;
    }
    ++calls;
    if (++k == c.clouds.size()) k = 0;  // the same course again: the tree stops growing
  }
  state.counters["integrated_fraction"] =
      static_cast<double>(integrated) / static_cast<double>(std::max<std::size_t>(1, calls));
  state.counters["leaves"] = static_cast<double>(m.octreeLeafCount());
  state.counters["critical"] = static_cast<double>(m.criticalCount());
  const double detected = static_cast<double>(std::max<std::size_t>(1, integrated));
  state.counters["ramp_fraction"] = static_cast<double>(ramps) / detected;
  state.counters["hole_fraction"] = static_cast<double>(holes) / detected;
}
BENCHMARK(BM_ElevationStep)
    ->Arg(5)
    ->Arg(10)
    ->Arg(0)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// A mapper that has driven the whole course once (the stairs and the hole are marked).
ElevationMapper& drivenMapper() {
  static ElevationMapper m = [] {
    ElevationMapper em;
    const Course c = drive(0.05, 500, 7);
    for (std::size_t k = 0; k < c.clouds.size(); ++k) {
      if (em.integrate(c.clouds[k])) em.detectAhead(c.poses[k], c.clouds[k].sensor_origin.z_m);
    }
    return em;
  }();
  return m;
}

void BM_ElevationIsCritical(benchmark::State& state) {
  const ElevationMapper& m = drivenMapper();
  // The clearance field of a plan around the stairs: every 0.2 m cell of a 40 m x 40 m box.
  const double x0 = 0.0, y0 = -20.0, res = 0.2;
  const int side = 200;
  std::size_t hits = 0, calls = 0;
  int i = 0;
  for (auto _ : state) {
    const double x = x0 + (i % side + 0.5) * res, y = y0 + (i / side + 0.5) * res;
    hits += m.isCritical(x, y);
    ++calls;
    if (++i == side * side) i = 0;
  }
  state.counters["critical"] = static_cast<double>(m.criticalCount());
  state.counters["hit_fraction"] =
      static_cast<double>(hits) / static_cast<double>(std::max<std::size_t>(1, calls));
}
BENCHMARK(BM_ElevationIsCritical)
    ->Unit(benchmark::kNanosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_ElevationCriticalNear(benchmark::State& state) {
  const ElevationMapper& m = drivenMapper();
  std::size_t found = 0;
  double x = 10.0;
  for (auto _ : state) {
    const auto near = m.criticalNear(x, 0.0, 10.0);
    found = near.size();
    benchmark::DoNotOptimize(near.data());
    x = x < 20.0 ? x + 0.1 : 10.0;
  }
  state.counters["found"] = static_cast<double>(found);
}
BENCHMARK(BM_ElevationCriticalNear)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
