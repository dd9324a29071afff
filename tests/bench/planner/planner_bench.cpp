// The navigator's two OMPL setups on a realistic map: 100 m x 100 m at 0.1 m (10^6 cells), rooms
// with doorways plus rubble (random boxes and discs, fixed seed). Each benchmark iteration is one
// full plan() call (clearance field + search + simplification) with a fresh request seed.
//
//   ctxsar_planner_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <ctxsar/robot/clearance_field.hpp>
#include <ctxsar/robot/ompl_planner.hpp>
#include <random>
#include <string>

namespace {

using ctxsar::robot::ClearanceField;
using ctxsar::robot::OmplPlanner;
using ctxsar::robot::OmplPlannerOptions;
using ctxsar::robot::PlanRequest;
using ctxsar::robot::PlanStatus;
using ctxsar::world::OccupancyGrid;

constexpr double kSize = 100.0, kRes = 0.1;

void fill(OccupancyGrid& g, double x0, double y0, double x1, double y1, std::int8_t v) {
  const int w = g.geometry.width, h = g.geometry.height;
  for (int iy = std::max(0, int(y0 / kRes)); iy <= std::min(h - 1, int(y1 / kRes)); ++iy)
    for (int ix = std::max(0, int(x0 / kRes)); ix <= std::min(w - 1, int(x1 / kRes)); ++ix)
      g.data[std::size_t(iy) * w + ix] = v;
}

const OccupancyGrid& rubbleMap() {
  static const OccupancyGrid map = [] {
    OccupancyGrid g;
    g.geometry.width = g.geometry.height = int(kSize / kRes);
    g.geometry.resolution_m = kRes;
    g.data.assign(std::size_t(g.geometry.width) * g.geometry.height, OccupancyGrid::kFree);
    std::mt19937 rng(2009);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // Rooms: walls every 12.5 m both ways, 0.2 m thick, each wall piece with a 2 m doorway.
    for (int i = 0; i <= 8; ++i) {
      const double c = i * 12.5;
      for (int j = 0; j < 8; ++j) {
        const double a = j * 12.5, door = a + 2.0 + u(rng) * 8.5;
        fill(g, c - 0.1, a, c + 0.1, door, OccupancyGrid::kOccupied);
        fill(g, c - 0.1, door + 2.0, c + 0.1, a + 12.5, OccupancyGrid::kOccupied);
        fill(g, a, c - 0.1, door, c + 0.1, OccupancyGrid::kOccupied);
        fill(g, door + 2.0, c - 0.1, a + 12.5, c + 0.1, OccupancyGrid::kOccupied);
      }
    }
    // Rubble: 500 boxes 0.2–1.2 m and 500 discs of radius 0.1–0.5 m.
    for (int k = 0; k < 500; ++k) {
      const double x = u(rng) * kSize, y = u(rng) * kSize;
      fill(g, x, y, x + 0.2 + u(rng), y + 0.2 + u(rng), OccupancyGrid::kOccupied);
    }
    for (int k = 0; k < 500; ++k) {
      const double x = u(rng) * kSize, y = u(rng) * kSize, r = 0.1 + 0.4 * u(rng);
      for (double dy = -r; dy <= r; dy += kRes)
        for (double dx = -r; dx <= r; dx += kRes)
          if (dx * dx + dy * dy <= r * r)
            fill(g, x + dx, y + dy, x + dx, y + dy, OccupancyGrid::kOccupied);
    }
    // Unexplored quarter (unknown cells count as free for planning).
    fill(g, 75.0, 75.0, 100.0, 100.0, OccupancyGrid::kUnknown);
    // Clear the start and goal spots of the queries below.
    for (const auto& [x, y] : {std::pair{6.0, 6.0}, std::pair{30.0, 20.0}, std::pair{94.0, 94.0}})
      fill(g, x - 0.8, y - 0.8, x + 0.8, y + 0.8, OccupancyGrid::kFree);
    return g;
  }();
  return map;
}

PlanRequest query(bool far, std::uint64_t seed) {
  PlanRequest r;
  r.start = {6.0, 6.0, 0.0};
  r.goal = far ? ctxsar::robot::Waypoint{94.0, 94.0} : ctxsar::robot::Waypoint{30.0, 20.0};
  r.seed = seed;
  return r;
}

void runPlanner(benchmark::State& state, const OmplPlannerOptions& options) {
  const OmplPlanner planner(options);
  const auto& map = rubbleMap();
  const bool far = state.range(0) != 0;
  std::uint64_t seed = 1, solved = 0, runs = 0;
  double length = 0.0, clearance = 0.0;
  for (auto _ : state) {
    const auto r = planner.plan(map, query(far, seed++));
    benchmark::DoNotOptimize(r.path.data());
    ++runs;
    if (runs == 1) state.SetLabel(std::string(ctxsar::robot::toString(r.status)));
    if (r.status == PlanStatus::Solved) {
      ++solved;
      length += r.length_m;
      clearance += r.min_clearance_m;
    }
  }
  state.counters["solved_pct"] = 100.0 * double(solved) / double(runs);
  state.counters["length_m"] = solved ? length / double(solved) : 0.0;
  state.counters["min_clear_m"] = solved ? clearance / double(solved) : 0.0;
}

void BM_Plan_Coarse(benchmark::State& state) { runPlanner(state, OmplPlannerOptions::coarse()); }
void BM_Plan_Fine(benchmark::State& state) { runPlanner(state, OmplPlannerOptions::fine()); }

void BM_ClearanceField(benchmark::State& state) {
  const auto& map = rubbleMap();
  for (auto _ : state) {
    const ClearanceField field(map, {});
    benchmark::DoNotOptimize(field.clearanceAt(50.0, 50.0));
  }
}

// Arg 0: a ~28 m query across three rooms; arg 1: the 125 m diagonal.
BENCHMARK(BM_Plan_Coarse)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plan_Fine)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClearanceField)->Unit(benchmark::kMillisecond);

}  // namespace
