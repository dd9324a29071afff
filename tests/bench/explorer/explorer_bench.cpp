// Costs of the mapping S modules on an arena of the paper's scale (docs/mapping.md §4).
//   BM_FrontierDetection_Full     one explorer cycle on a 250 m x 250 m grid at 0.2 m (and 0.1 m),
//                                 30% known
//   BM_FrontierDetection_Mission  one explorer cycle on the mission's 1020 x 1020 grid at 0.2 m,
//                                 5% and 20% known
//   BM_ScanMatch                  point-to-line ICP of a 360-beam scan, offset (0.2 m, 0.1 m, 3°)
//   BM_MapperIntegrate            one 360-beam, 20 m scan into a 250 m x 250 m grid at 0.1 m
// Every world is generated from a fixed seed.

#include <benchmark/benchmark.h>

#include <cmath>
#include <ctxsar/robot/frontier_explorer.hpp>
#include <ctxsar/robot/occupancy_mapper.hpp>
#include <ctxsar/robot/scan_matcher.hpp>
#include <limits>
#include <random>
#include <vector>

namespace {

using ctxsar::robot::Pose2D;
using ctxsar::world::Cell;
using ctxsar::world::OccupancyGrid;

/// A rubble field partially explored: ground truth is free space strewn with boxes of rubble
/// (0.4–2 m, ~12% of the area) and wall pieces; the known part is the union of 6–14 m discs
/// revealed along a random walk from the centre until `known_fraction` of the grid is known.
struct Arena {
  OccupancyGrid grid;
  double robot_x_m = 0.0, robot_y_m = 0.0;
};

Arena makeArena(double size_m, double resolution_m, double known_fraction, unsigned seed) {
  std::mt19937 rng(seed);
  Arena a;
  auto& g = a.grid.geometry;
  g.width = g.height = static_cast<int>(std::lround(size_m / resolution_m));
  g.resolution_m = resolution_m;
  const int w = g.width;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(w);
  std::vector<std::int8_t> truth(n, OccupancyGrid::kFree);
  std::uniform_real_distribution<double> pos(0.0, size_m), piece(0.4, 2.0), wall(3.0, 12.0);
  auto fill = [&](double x0, double y0, double x1, double y1) {
    const int ix0 = std::max(0, static_cast<int>(x0 / resolution_m)),
              iy0 = std::max(0, static_cast<int>(y0 / resolution_m));
    const int ix1 = std::min(w - 1, static_cast<int>(x1 / resolution_m)),
              iy1 = std::min(w - 1, static_cast<int>(y1 / resolution_m));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix)
        truth[static_cast<std::size_t>(iy) * w + ix] = OccupancyGrid::kOccupied;
  };
  const int boxes = static_cast<int>(0.12 * size_m * size_m / 1.44);
  for (int k = 0; k < boxes; ++k) {
    const double x = pos(rng), y = pos(rng);
    fill(x, y, x + piece(rng), y + piece(rng));
  }
  for (int k = 0; k < static_cast<int>(size_m * size_m / 400.0); ++k) {
    const double x = pos(rng), y = pos(rng), l = wall(rng);
    if (rng() % 2)
      fill(x, y, x + l, y + 0.2);
    else
      fill(x, y, x + 0.2, y + l);
  }
  a.grid.data.assign(n, OccupancyGrid::kUnknown);
  std::size_t known = 0;
  double cx = size_m / 2, cy = size_m / 2;
  std::uniform_real_distribution<double> radius(6.0, 14.0), turn(-M_PI, M_PI);
  while (static_cast<double>(known) < known_fraction * static_cast<double>(n)) {
    const double r = radius(rng);
    const int ix0 = std::max(0, static_cast<int>((cx - r) / resolution_m)),
              ix1 = std::min(w - 1, static_cast<int>((cx + r) / resolution_m));
    const int iy0 = std::max(0, static_cast<int>((cy - r) / resolution_m)),
              iy1 = std::min(w - 1, static_cast<int>((cy + r) / resolution_m));
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const double dx = (ix + 0.5) * resolution_m - cx, dy = (iy + 0.5) * resolution_m - cy;
        if (dx * dx + dy * dy > r * r) continue;
        const std::size_t i = static_cast<std::size_t>(iy) * w + ix;
        if (a.grid.data[i] == OccupancyGrid::kUnknown) ++known;
        a.grid.data[i] = truth[i];
      }
    }
    const double heading = turn(rng);
    cx = std::clamp(cx + 0.8 * r * std::cos(heading), 10.0, size_m - 10.0);
    cy = std::clamp(cy + 0.8 * r * std::sin(heading), 10.0, size_m - 10.0);
  }
  // The robot stands on a known free cell near the centre.
  a.robot_x_m = a.robot_y_m = size_m / 2;
  for (int k = 0; k < w; ++k) {
    const std::size_t i = static_cast<std::size_t>(w / 2) * w + static_cast<std::size_t>(w / 2 + k);
    if (a.grid.data[i] == OccupancyGrid::kFree) {
      a.robot_x_m = (w / 2 + k + 0.5) * resolution_m;
      break;
    }
  }
  return a;
}

/// One explorer update per iteration on `a`, with a priori terms split at the arena's middle.
void runFrontierDetection(benchmark::State& state, const Arena& a, double middle_m) {
  ctxsar::robot::FrontierTerms terms;
  terms.mobility_cost = [middle_m](double x, double) { return x < middle_m ? 0.5 : 0.0; };
  terms.victim_value = [middle_m](double, double y) { return y < middle_m ? 1.0 : 0.5; };
  ctxsar::robot::FrontierExplorer explorer({}, terms);
  explorer.setInvalidator([](const ctxsar::robot::Frontier& f) { return f.size_cells < 4; });
  std::size_t frontiers = 0, visited = 0;
  for (auto _ : state) {
    const auto& r = explorer.update(a.grid, a.robot_x_m, a.robot_y_m);
    frontiers = r.frontiers.size();
    visited = r.cells_visited;
    benchmark::DoNotOptimize(r.goal);
  }
  state.counters["frontiers"] = static_cast<double>(frontiers);
  state.counters["cells_visited"] = static_cast<double>(visited);
}

// Argument: cell size in centimetres (20: the benchmark of record; 10: the mapper's default).
void BM_FrontierDetection_Full(benchmark::State& state) {
  const Arena a = makeArena(250.0, static_cast<double>(state.range(0)) / 100.0, 0.3, 42);
  runFrontierDetection(state, a, 125.0);
}
BENCHMARK(BM_FrontierDetection_Full)
    ->Arg(20)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The mission's grid (docs/performance.md): the default world's 1020 x 1020 cells at 0.2 m
// (204 m x 204 m), of which <argument> per cent are known, as after the first minutes (5%: about
// 2000 m², what seed 1 explored in 900 s) or late in a long mission (20%).
void BM_FrontierDetection_Mission(benchmark::State& state) {
  const Arena a = makeArena(204.0, 0.2, static_cast<double>(state.range(0)) / 100.0, 42);
  runFrontierDetection(state, a, 102.0);
}
BENCHMARK(BM_FrontierDetection_Mission)
    ->Arg(5)
    ->Arg(20)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

struct Segment {
  double x0, y0, x1, y1;
};

ctxsar::robot::LaserScan cast(const std::vector<Segment>& world, const Pose2D& pose) {
  ctxsar::robot::LaserScan scan;
  scan.angle_min_rad = -M_PI;
  scan.angle_increment_rad = 2 * M_PI / 360;
  scan.range_max_m = 20.0;
  for (int i = 0; i < 360; ++i) {
    const double a = pose.yaw_rad + scan.angleOf(static_cast<std::size_t>(i));
    const double dx = std::cos(a), dy = std::sin(a);
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : world) {
      const double ex = s.x1 - s.x0, ey = s.y1 - s.y0, den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double wx = s.x0 - pose.x_m, wy = s.y0 - pose.y_m;
      const double t = (wx * ey - wy * ex) / den, u = (wx * dy - wy * dx) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    scan.ranges_m.push_back(best < scan.range_max_m ? static_cast<float>(best)
                                                    : std::numeric_limits<float>::quiet_NaN());
  }
  return scan;
}

std::vector<Segment> rubbleRoom(unsigned seed) {
  std::vector<Segment> s = {{0, 0, 16, 0}, {16, 0, 16, 12}, {16, 12, 0, 12}, {0, 12, 0, 0}};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(1.0, 15.0), y(1.0, 11.0), l(0.2, 0.8);
  for (int k = 0; k < 25; ++k) {
    const double x0 = x(rng), y0 = y(rng), x1 = x0 + l(rng), y1 = y0 + l(rng);
    s.insert(s.end(), {{x0, y0, x1, y0}, {x1, y0, x1, y1}, {x1, y1, x0, y1}, {x0, y1, x0, y0}});
  }
  return s;
}

void BM_ScanMatch(benchmark::State& state) {
  const auto world = rubbleRoom(3);
  const Pose2D truth{7.3, 5.2, 0.4};
  ctxsar::robot::ScanMatcher matcher;
  matcher.addKeyframe(cast(world, Pose2D{7.0, 5.0, 0.35}), Pose2D{7.0, 5.0, 0.35});
  const auto scan = cast(world, truth);
  const Pose2D guess{truth.x_m + 0.2, truth.y_m + 0.1, truth.yaw_rad + 3 * M_PI / 180};
  double error_m = 0.0;
  int iterations = 0;
  for (auto _ : state) {
    const auto r = matcher.align(scan, guess);
    error_m = std::hypot(r.pose.x_m - truth.x_m, r.pose.y_m - truth.y_m);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["error_m"] = error_m;
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_ScanMatch)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_MapperIntegrate(benchmark::State& state) {
  const auto world = rubbleRoom(5);
  ctxsar::robot::OccupancyMapper mapper;  // 250 m x 250 m at 0.1 m
  const Pose2D pose{7.3, 5.2, 0.4};
  const auto scan = cast(world, pose);
  for (auto _ : state) {
    benchmark::DoNotOptimize(mapper.integrate(scan, pose));
  }
  state.counters["known_m2"] = mapper.knownAreaM2();
}
BENCHMARK(BM_MapperIntegrate)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
