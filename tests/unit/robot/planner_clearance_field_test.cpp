#include <gtest/gtest.h>

#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/clearance_field.hpp>
#include <random>
#include <utility>
#include <vector>

#include "planner_test_grids.hpp"

namespace ctxsar::robot {
namespace {

using testing::makeGrid;
using world::OccupancyGrid;

TEST(ClearanceField, MatchesBruteForceOnARandomGrid) {
  auto g = makeGrid(6.0, 4.0, 0.1);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> pick(0, 99);
  for (auto& v : g.data) {
    const int p = pick(rng);
    v = p < 4 ? OccupancyGrid::kOccupied
              : (p < 10 ? OccupancyGrid::kUnknown : OccupancyGrid::kFree);
  }
  const ClearanceField field(g, {});
  const double res = 0.1;
  for (int iy = 0; iy < g.geometry.height; ++iy)
    for (int ix = 0; ix < g.geometry.width; ++ix) {
      double best = 1e9;
      for (int jy = 0; jy < g.geometry.height; ++jy)
        for (int jx = 0; jx < g.geometry.width; ++jx)
          if (g.at({jx, jy}) == OccupancyGrid::kOccupied)
            best = std::min(best, std::hypot(ix - jx, iy - jy));
      const double expected = best == 0.0 ? 0.0 : (best - 0.5) * res;
      ASSERT_NEAR(field.clearanceAt((ix + 0.5) * res, (iy + 0.5) * res), expected, 1e-5)
          << ix << ", " << iy;
    }
}

TEST(ClearanceField, MatchesBruteForceWhereMostColumnsAndRowsHoldNoObstacle) {
  // Three obstacle cells in a 70 x 30 grid (and then one): the column pass leaves most
  // columns without a finite value, so every distance comes from the row pass.
  for (const std::vector<std::pair<int, int>>& obstacles :
       std::vector<std::vector<std::pair<int, int>>>{{{5, 3}, {60, 25}, {33, 14}}, {{69, 0}}}) {
    auto g = makeGrid(7.0, 3.0, 0.1);
    for (const auto& [x, y] : obstacles) g.at({x, y}) = OccupancyGrid::kOccupied;
    const ClearanceField field(g, {});
    for (int iy = 0; iy < g.geometry.height; ++iy)
      for (int ix = 0; ix < g.geometry.width; ++ix) {
        double best = 1e9;
        for (const auto& [x, y] : obstacles) best = std::min(best, std::hypot(ix - x, iy - y));
        const double expected = best == 0.0 ? 0.0 : (best - 0.5) * 0.1;
        ASSERT_NEAR(field.clearanceAt((ix + 0.5) * 0.1, (iy + 0.5) * 0.1), expected, 1e-5)
            << ix << ", " << iy;
      }
  }
}

TEST(ClearanceField, UnknownCriticalAndOffGridCells) {
  auto g = makeGrid(2.0, 1.0, 0.1);
  g.at({10, 5}) = OccupancyGrid::kUnknown;
  const ClearanceField free_unknown(g, {});
  EXPECT_TRUE(std::isinf(free_unknown.clearanceAt(1.05, 0.55)));  // no obstacle at all
  ClearanceFieldOptions strict;
  strict.unknown_is_free = false;
  const ClearanceField obstacle_unknown(g, strict);
  EXPECT_EQ(obstacle_unknown.clearanceAt(1.05, 0.55), 0.0);
  EXPECT_TRUE(obstacle_unknown.isObstacleAt(1.05, 0.55));
  EXPECT_NEAR(obstacle_unknown.clearanceAt(1.35, 0.55), 0.25,
              1e-6);  // 3 cells away: 2.5 cells to its face
  const ClearanceField critical(g, {}, [](double x, double) { return x < 0.1; });
  EXPECT_NEAR(critical.clearanceAt(0.55, 0.3), 0.45, 1e-6);
  EXPECT_FALSE(critical.contains(-0.01, 0.5));
  EXPECT_EQ(critical.clearanceAt(-0.01, 0.5), 0.0);
  EXPECT_EQ(critical.clearanceAt(0.5, std::nan("")), 0.0);
}

TEST(ClearanceField, RejectsInconsistentGrids) {
  OccupancyGrid empty;
  EXPECT_THROW(ClearanceField(empty, {}), LogicError);
  auto g = makeGrid(1.0, 1.0, 0.1);
  g.data.pop_back();
  EXPECT_THROW(ClearanceField(g, {}), LogicError);
  ClearanceFieldOptions bad;
  bad.occupied_threshold = 0;
  EXPECT_THROW(ClearanceField(makeGrid(1.0, 1.0, 0.1), bad), LogicError);
}

}  // namespace
}  // namespace ctxsar::robot
