#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/frontier_explorer.hpp>
#include <ctxsar/robot/occupancy_mapper.hpp>
#include <limits>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace ctxsar::robot {
namespace {

using world::Cell;
using world::OccupancyGrid;

/// A grid from ASCII art, top row first: '.' free, '#' occupied, '?' unknown, 'R' the robot
/// (free). 1 m cells, origin (0, 0), so cell (ix, iy) has its centre at (ix + 0.5, iy + 0.5).
struct Art {
  OccupancyGrid grid;
  double robot_x = 0.0, robot_y = 0.0;
};
Art art(const std::vector<std::string>& rows) {
  Art a;
  auto& g = a.grid.geometry;
  g.width = static_cast<int>(rows.front().size());
  g.height = static_cast<int>(rows.size());
  g.resolution_m = 1.0;
  a.grid.data.assign(static_cast<std::size_t>(g.width * g.height), OccupancyGrid::kUnknown);
  for (int r = 0; r < g.height; ++r) {
    const int iy = g.height - 1 - r;
    for (int ix = 0; ix < g.width; ++ix) {
      const char ch = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(ix)];
      std::int8_t v = OccupancyGrid::kUnknown;
      if (ch == '.' || ch == 'R') v = OccupancyGrid::kFree;
      if (ch == '#') v = OccupancyGrid::kOccupied;
      if (ch == 'R') {
        a.robot_x = ix + 0.5;
        a.robot_y = iy + 0.5;
      }
      a.grid.at(Cell{ix, iy}) = v;
    }
  }
  return a;
}

std::set<std::pair<int, int>> cellsOf(const Frontier& f) {
  std::set<std::pair<int, int>> s;
  for (const Cell& c : f.cells) s.emplace(c.ix, c.iy);
  return s;
}

FrontierExplorerOptions unitOptions() {
  FrontierExplorerOptions o;
  o.min_frontier_length_m = 1.0;  // one 1 m cell
  return o;
}

TEST(FrontierExplorer, AStraightBoundaryIsOneFrontierExactlyOnTheLastFreeColumn) {
  const Art a = art({
      ".....?????",
      ".....?????",
      ".....?????",
      ".....?????",
      "R....?????",
  });
  FrontierExplorer e(unitOptions());
  const ExplorationResult& r = e.update(a.grid, a.robot_x, a.robot_y);
  ASSERT_EQ(r.frontiers.size(), 1u);
  const Frontier& f = r.frontiers[0];
  EXPECT_EQ(cellsOf(f), (std::set<std::pair<int, int>>{{4, 0}, {4, 1}, {4, 2}, {4, 3}, {4, 4}}));
  EXPECT_EQ(f.size_cells, 5u);
  EXPECT_DOUBLE_EQ(f.centroid_x_m, 4.5);
  EXPECT_DOUBLE_EQ(f.centroid_y_m, 2.5);
  EXPECT_DOUBLE_EQ(f.goal_x_m, 4.5);
  EXPECT_DOUBLE_EQ(f.goal_y_m, 2.5);
  EXPECT_NEAR(f.path_distance_m, 2 * 1.4 + 2 * 1.0, 1e-9);  // two diagonals, two straight
  EXPECT_EQ(r.cells_visited, 25u);
  ASSERT_TRUE(r.goal.has_value());
  EXPECT_EQ(e.goal()->id, f.id);
}

TEST(FrontierExplorer, ClustersAreConnectedComponentsAboveTheMinimumSize) {
  const Art a = art({
      "......????",
      "......????",
      "..........",
      "..?.......",
      "..........",
      "R.......??",
      "........??",
      "........??",
      "........??",
  });
  FrontierExplorer e(unitOptions());
  const ExplorationResult& r = e.update(a.grid, a.robot_x, a.robot_y);
  ASSERT_EQ(r.frontiers.size(), 3u);
  std::vector<std::set<std::pair<int, int>>> got;
  for (const Frontier& f : r.frontiers) got.push_back(cellsOf(f));
  const std::set<std::pair<int, int>> upper{{5, 8}, {5, 7}, {6, 6}, {7, 6}, {8, 6}, {9, 6}};
  const std::set<std::pair<int, int>> lower{{7, 0}, {7, 1}, {7, 2}, {7, 3}, {8, 4}, {9, 4}};
  const std::set<std::pair<int, int>> pocket{{1, 5}, {3, 5}, {2, 4}, {2, 6}};
  EXPECT_NE(std::find(got.begin(), got.end(), upper), got.end());
  EXPECT_NE(std::find(got.begin(), got.end(), lower), got.end());
  EXPECT_NE(std::find(got.begin(), got.end(), pocket), got.end());
  EXPECT_EQ(r.frontier_cells, 16u);

  FrontierExplorerOptions o = unitOptions();
  o.min_frontier_length_m = 4.5;  // 5 cells: the 4-cell pocket goes
  FrontierExplorer e5(o);
  const ExplorationResult& r5 = e5.update(a.grid, a.robot_x, a.robot_y);
  ASSERT_EQ(r5.frontiers.size(), 2u);
  for (const Frontier& f : r5.frontiers) EXPECT_GE(f.size_cells, 5u);
}

TEST(FrontierExplorer, TheWavefrontDoesNotCrossWallsNorTheirDiagonalCorners) {
  const Art a = art({
      "R..#....",
      "..#.....",
      ".#......",
      "#.....??",
  });
  FrontierExplorer e(unitOptions());
  const ExplorationResult& r = e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_TRUE(r.frontiers.empty()) << "the free space beyond the diagonal wall must not be reached";
  EXPECT_FALSE(r.goal.has_value());
  EXPECT_EQ(r.cells_visited, 6u);
  EXPECT_EQ(e.update(a.grid, 5.5, 2.5).frontiers.size(), 1u) << "from the other side it is found";
}

TEST(FrontierExplorer, UnreachableFreeSpaceGivesNoFrontier) {
  const Art a = art({
      "R..#..????",
      "...#..????",
      "####..????",
      "......????",
  });
  FrontierExplorer e(unitOptions());
  EXPECT_TRUE(e.update(a.grid, a.robot_x, a.robot_y).frontiers.empty());
  // From the other side it is found.
  EXPECT_EQ(e.update(a.grid, 4.5, 0.5).frontiers.size(), 1u);
}

/// A 40 m x 3 m corridor: unknown left of x = 10 and right of x = 35; the robot at x = 15.
/// Frontier A (x = 10.5) is near, frontier B (x = 34.5) far.
Art corridorArt() {
  std::string row(40, '?');
  for (int i = 10; i < 35; ++i) row[static_cast<std::size_t>(i)] = '.';
  std::string mid = row;
  mid[15] = 'R';
  return art({row, mid, row});
}

const Frontier* nearestTo(const ExplorationResult& r, double x) {
  const Frontier* best = nullptr;
  for (const Frontier& f : r.frontiers)
    if (best == nullptr || std::abs(f.centroid_x_m - x) < std::abs(best->centroid_x_m - x))
      best = &f;
  return best;
}

TEST(FrontierExplorer, AWeightChangeFlipsTheChoiceBetweenHardNearAndEasyFar) {
  const Art a = corridorArt();
  FrontierTerms terms;
  terms.mobility_cost = [](double x, double) {
    return x < 15.0 ? 1.0 : 0.0;
  };  // hard left, easy right
  FrontierExplorer e(unitOptions(), terms);
  e.setParams({.expl_enabled = true, .mob_weight = 1.0, .vict_weight = 0.5, .dist_weight = 0.3});
  const ExplorationResult& r1 = e.update(a.grid, a.robot_x, a.robot_y);
  ASSERT_EQ(r1.frontiers.size(), 2u);
  const Frontier* near = nearestTo(r1, 10.5);
  const Frontier* far = nearestTo(r1, 34.5);
  EXPECT_NEAR(near->path_distance_m, 5.0, 1e-9);
  EXPECT_NEAR(far->path_distance_m, 19.0, 1e-9);
  EXPECT_DOUBLE_EQ(near->mobility_cost, 1.0);
  EXPECT_DOUBLE_EQ(far->mobility_cost, 0.0);
  // U = 0.5 * 0 - 1.0 * mob - 0.3 * d / 20.
  EXPECT_NEAR(near->utility, -1.0 - 0.3 * 5.0 / 20.0, 1e-9);
  EXPECT_NEAR(far->utility, -0.3 * 19.0 / 20.0, 1e-9);
  const FrontierId far_id = far->id, near_id = near->id;
  ASSERT_NE(e.goal(), nullptr);
  EXPECT_EQ(e.goal()->id, far_id) << "high mobility weight: the easy, far frontier";

  e.setParams({.expl_enabled = true, .mob_weight = 0.1, .vict_weight = 0.5, .dist_weight = 1.0});
  e.update(a.grid, a.robot_x, a.robot_y);
  ASSERT_NE(e.goal(), nullptr);
  EXPECT_EQ(e.goal()->id, near_id)
      << "low mobility weight, high distance weight: the hard, near frontier";
}

TEST(FrontierExplorer, VictimWeightPullsTowardsEasyVictimZones) {
  const Art a = corridorArt();
  FrontierTerms terms;
  terms.victim_value = [](double x, double) { return x > 15.0 ? 1.0 : 0.0; };
  FrontierExplorer e(unitOptions(), terms);
  e.setParams({.expl_enabled = true, .mob_weight = 1.0, .vict_weight = 0.0, .dist_weight = 1.0});
  e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_LT(e.goal()->centroid_x_m, 15.0);
  e.setParams({.expl_enabled = true, .mob_weight = 1.0, .vict_weight = 1.0, .dist_weight = 1.0});
  e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_GT(e.goal()->centroid_x_m, 15.0);
}

TEST(FrontierExplorer, InvalidatedFrontiersAreAskedOnceEachAndNeverChosen) {
  const Art a = corridorArt();
  FrontierExplorer e(unitOptions());
  int asked = 0;
  e.setInvalidator([&](const Frontier& f) {
    ++asked;
    return f.centroid_x_m < 15.0;  // the near one is "critical"
  });
  const ExplorationResult& r = e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_EQ(asked, 2);
  ASSERT_NE(e.goal(), nullptr);
  EXPECT_GT(e.goal()->centroid_x_m, 15.0);
  EXPECT_TRUE(nearestTo(r, 10.5)->invalidated);
  e.setInvalidator([](const Frontier&) { return true; });
  e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_EQ(e.goal(), nullptr);
}

TEST(FrontierExplorer, BlacklistedFrontiersAreNeverChosenNorAsked) {
  const Art a = corridorArt();
  FrontierExplorer e(unitOptions());
  e.update(a.grid, a.robot_x, a.robot_y);
  const FrontierId first = e.goal()->id;
  EXPECT_LT(e.goal()->centroid_x_m, 15.0) << "the near one, by distance";
  ASSERT_TRUE(e.blacklist(first));
  EXPECT_FALSE(e.blacklist(FrontierId{9999}));
  int asked = 0;
  e.setInvalidator([&](const Frontier&) {
    ++asked;
    return false;
  });
  e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_EQ(asked, 1);
  ASSERT_NE(e.goal(), nullptr);
  EXPECT_NE(e.goal()->id, first);
  e.blacklist(34.0, 1.5, 2.0);  // by position
  const ExplorationResult& r = e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_EQ(e.goal(), nullptr);
  for (const Frontier& f : r.frontiers) EXPECT_TRUE(f.blacklisted);
  e.clearBlacklist();
  e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_EQ(e.goal()->id, first);
}

TEST(FrontierExplorer, ExplorationDisabledChoosesNothingAndAsksNothing) {
  const Art a = corridorArt();
  FrontierExplorer e(unitOptions());
  bool asked = false;
  e.setInvalidator([&](const Frontier&) { return asked = true; });
  e.setParams({.expl_enabled = false});
  const ExplorationResult& r = e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_EQ(r.frontiers.size(), 2u);
  EXPECT_FALSE(r.goal.has_value());
  EXPECT_EQ(e.goal(), nullptr);
  EXPECT_FALSE(asked);
}

TEST(FrontierExplorer, IdsAreStableAcrossCyclesAndFrontiersThatRecede) {
  Art a = corridorArt();
  FrontierExplorer e(unitOptions());
  e.update(a.grid, a.robot_x, a.robot_y);
  const FrontierId near_id = nearestTo(e.result(), 10.5)->id;
  const FrontierId far_id = nearestTo(e.result(), 34.5)->id;
  EXPECT_NE(near_id, far_id);
  e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_EQ(nearestTo(e.result(), 10.5)->id, near_id);
  EXPECT_EQ(nearestTo(e.result(), 34.5)->id, far_id);
  // The robot looks right: the far frontier recedes by one metre, shares no cell, keeps its id.
  for (int iy = 0; iy < 3; ++iy) a.grid.at(Cell{35, iy}) = OccupancyGrid::kFree;
  e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_EQ(nearestTo(e.result(), 35.5)->id, far_id);
  EXPECT_EQ(nearestTo(e.result(), 10.5)->id, near_id);
  // The left end is closed by a wall: that frontier disappears, its id is not reused.
  for (int iy = 0; iy < 3; ++iy) a.grid.at(Cell{9, iy}) = OccupancyGrid::kOccupied;
  const ExplorationResult& r = e.update(a.grid, a.robot_x, a.robot_y);
  ASSERT_EQ(r.frontiers.size(), 1u);
  EXPECT_EQ(r.frontiers[0].id, far_id);
  for (int iy = 0; iy < 3; ++iy) a.grid.at(Cell{9, iy}) = OccupancyGrid::kUnknown;
  e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_NE(nearestTo(e.result(), 10.5)->id, near_id);
}

TEST(FrontierExplorer, IsDeterministic) {
  const Art a = art({
      "..??....??....",
      "..??....??..?.",
      "..............",
      "R......#......",
      ".......#...???",
      "??.....#...???",
  });
  FrontierExplorer e1(unitOptions()), e2(unitOptions());
  const ExplorationResult& r1 = e1.update(a.grid, a.robot_x, a.robot_y);
  const ExplorationResult& r2 = e2.update(a.grid, a.robot_x, a.robot_y);
  ASSERT_EQ(r1.frontiers.size(), r2.frontiers.size());
  ASSERT_GE(r1.frontiers.size(), 3u);
  for (std::size_t i = 0; i < r1.frontiers.size(); ++i) {
    EXPECT_EQ(r1.frontiers[i].id, r2.frontiers[i].id);
    EXPECT_EQ(cellsOf(r1.frontiers[i]), cellsOf(r2.frontiers[i]));
    EXPECT_EQ(r1.frontiers[i].utility, r2.frontiers[i].utility);
  }
  EXPECT_EQ(r1.goal, r2.goal);
}

TEST(FrontierExplorer, AprioriTermsReadTheMapsLayers) {
  const Art a = corridorArt();
  // Hard mobility and hard victims left of x = 15, easy right of it.
  world::GridLayer<world::Mobility> mob{a.grid.geometry, {}};
  world::GridLayer<world::VictimDifficulty> vic{a.grid.geometry, {}};
  for (int iy = 0; iy < a.grid.geometry.height; ++iy) {
    for (int ix = 0; ix < a.grid.geometry.width; ++ix) {
      mob.data.push_back(ix < 15 ? world::Mobility::Hard : world::Mobility::Easy);
      vic.data.push_back(ix < 15 ? world::VictimDifficulty::Hard : world::VictimDifficulty::Easy);
    }
  }
  const world::AprioriMap map(a.grid, mob, vic, {});
  FrontierExplorer e(unitOptions(), aprioriTerms(map));
  const ExplorationResult& r = e.update(a.grid, a.robot_x, a.robot_y);
  EXPECT_DOUBLE_EQ(nearestTo(r, 10.5)->mobility_cost, 1.0);
  EXPECT_DOUBLE_EQ(nearestTo(r, 10.5)->victim_value, 0.0);
  EXPECT_DOUBLE_EQ(nearestTo(r, 34.5)->mobility_cost, 0.0);
  EXPECT_DOUBLE_EQ(nearestTo(r, 34.5)->victim_value, 1.0);
  EXPECT_DOUBLE_EQ(mobilityCostOf(world::Mobility::Unknown), 0.5);
  EXPECT_DOUBLE_EQ(victimValueOf(world::VictimDifficulty::Medium), 0.5);
}

TEST(FrontierExplorer, OnAMappedRoomTheOnlyFrontiersAreBeyondItsDoor) {
  // The mapper's grid (0.1 m) of a closed room [1.05, 4.05]² with a 1 m door in the east wall
  // (y in [2.05, 3.05]), scanned once from the centre; the explorer must find frontiers only
  // outside, through the door.
  OccupancyMapperOptions mo;
  mo.size_x_m = 10.0;
  mo.size_y_m = 6.0;
  OccupancyMapper mapper(mo);
  const double cx = 2.55, cy = 2.55;
  LaserScan scan;
  scan.angle_min_rad = -M_PI;
  scan.angle_increment_rad = 2 * M_PI / 720;
  scan.range_max_m = 20.0;
  for (int i = 0; i < 720; ++i) {
    const double a = scan.angleOf(static_cast<std::size_t>(i)), c = std::cos(a), sn = std::sin(a);
    double r = std::numeric_limits<double>::infinity();
    if (c > 1e-9) {
      const double t = (4.05 - cx) / c, y = cy + t * sn;
      if (y < 2.05 || y > 3.05) r = std::min(r, t);  // the door
    }
    if (c < -1e-9) r = std::min(r, (1.05 - cx) / c);
    if (sn > 1e-9) r = std::min(r, (4.05 - cy) / sn);
    if (sn < -1e-9) r = std::min(r, (1.05 - cy) / sn);
    scan.ranges_m.push_back(std::isfinite(r) ? static_cast<float>(r)
                                             : std::numeric_limits<float>::quiet_NaN());
  }
  mapper.integrate(scan, Pose2D{cx, cy, 0.0});
  FrontierExplorer e;
  const ExplorationResult& r = e.update(mapper.grid(), cx, cy);
  ASSERT_FALSE(r.frontiers.empty());
  for (const Frontier& f : r.frontiers) {
    for (const Cell& c : f.cells) EXPECT_GT(c.ix, 40) << "frontier cell inside the room";
    EXPECT_GT(f.path_distance_m, 1.5);
  }
  ASSERT_NE(e.goal(), nullptr);
  EXPECT_GT(e.goal()->goal_x_m, 4.05);
}

/// The same ASCII art at 0.1 m cells.
OccupancyGrid fine(const std::vector<std::string>& rows) {
  OccupancyGrid g = art(rows).grid;
  g.geometry.resolution_m = 0.1;
  return g;
}

TEST(FrontierExplorer, TheWavefrontKeepsClearOfGapsNarrowerThanTheClearance) {
  // A wall at x = 1 m with a 0.3 m (3-cell) gap; unknown beyond. The robot sits at (0.05, 0.45).
  std::vector<std::string> rows(10, std::string(10, '.') + "#" + std::string(9, '.') + "?????");
  rows[4].replace(10, 1, ".");
  rows[5].replace(10, 1, ".");
  rows[6].replace(10, 1, ".");
  const OccupancyGrid g = fine(rows);
  FrontierExplorerOptions o;
  o.min_clearance_m = 0.2;
  FrontierExplorer tight(o);
  EXPECT_TRUE(tight.update(g, 0.05, 0.45).frontiers.empty()) << "0.3 m gap, 0.2 m clearance";
  o.min_clearance_m = 0.1;
  FrontierExplorer loose(o);
  EXPECT_EQ(loose.update(g, 0.05, 0.45).frontiers.size(), 1u) << "0.3 m gap, 0.1 m clearance";
  o.min_clearance_m = 0.0;
  FrontierExplorer none(o);
  EXPECT_EQ(none.update(g, 0.05, 0.45).frontiers.size(), 1u);
}

TEST(FrontierExplorer, ARobotHuggingAWallStillLeavesIt) {
  std::vector<std::string> rows(10, "#" + std::string(19, '.') + "?????");
  const OccupancyGrid g = fine(rows);
  FrontierExplorer e;  // default clearance 0.2 m: the robot's own cell and its neighbours are tight
  const ExplorationResult& r = e.update(g, 0.15, 0.45);
  ASSERT_EQ(r.frontiers.size(), 1u);
  EXPECT_NEAR(r.frontiers[0].goal_x_m, 1.95, 1e-9);
}

// A plain reference of docs/mapping.md §3 (steps 1-4): a brute-force clearance test, Dijkstra
// with a priority queue, frontier cells, 8-connected clusters. The explorer's windowed Dial
// wavefront must find exactly the same frontiers, distances and counts.
struct RefFrontier {
  std::vector<std::pair<int, int>> cells;  // sorted (iy, ix): row-major
  std::pair<int, int> goal;
  std::uint32_t dist_tenths = 0;
  bool operator<(const RefFrontier& o) const { return cells < o.cells; }
};
struct RefResult {
  std::vector<RefFrontier> frontiers;  // sorted by cells
  std::size_t visited = 0, frontier_cells = 0;
};
RefResult reference(const OccupancyGrid& map, double rx, double ry, double clearance_m,
                    double min_length_m) {
  const auto& g = map.geometry;
  const int w = g.width, h = g.height;
  auto at = [&](int x, int y) { return map.data[static_cast<std::size_t>(y) * w + x]; };
  auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
  auto free = [&](int x, int y) { return inside(x, y) && at(x, y) >= 0 && at(x, y) <= 50; };
  auto unknown = [&](int x, int y) { return inside(x, y) && at(x, y) < 0; };
  const double reach = (clearance_m + 0.5 * g.resolution_m) / g.resolution_m;
  const int rc = static_cast<int>(std::ceil(reach));
  auto tight = [&](int x, int y) {
    if (clearance_m <= 0.0) return false;
    for (int dy = -rc; dy <= rc; ++dy)
      for (int dx = -rc; dx <= rc; ++dx)
        if ((dx != 0 || dy != 0) && dx * dx + dy * dy < reach * reach && inside(x + dx, y + dy) &&
            at(x + dx, y + dy) > 50)
          return true;
    return false;
  };
  RefResult out;
  const int sx = static_cast<int>(std::floor((rx - g.origin_x_m) / g.resolution_m));
  const int sy = static_cast<int>(std::floor((ry - g.origin_y_m) / g.resolution_m));
  if (!inside(sx, sy)) return out;
  const auto escape = static_cast<std::uint32_t>(std::ceil((reach + 1.0) * 10));
  const std::uint32_t inf = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> dist(static_cast<std::size_t>(w) * h, inf);
  std::vector<char> done(dist.size(), 0), frontier(dist.size(), 0);
  using Item = std::pair<std::uint32_t, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dist[static_cast<std::size_t>(sy) * w + sx] = 0;
  q.push({0, sy * w + sx});
  while (!q.empty()) {
    const auto [d, u] = q.top();
    q.pop();
    if (done[u] || d != dist[u]) continue;
    done[u] = 1;
    ++out.visited;
    const int ux = u % w, uy = u / w;
    if (free(ux, uy) && (unknown(ux - 1, uy) || unknown(ux + 1, uy) || unknown(ux, uy - 1) ||
                         unknown(ux, uy + 1))) {
      frontier[u] = 1;
      ++out.frontier_cells;
    }
    auto pass = [&](int x, int y) { return free(x, y) && (d < escape || !tight(x, y)); };
    auto relax = [&](int x, int y, std::uint32_t cost) {
      const int v = y * w + x;
      if (d + cost < dist[v]) {
        dist[v] = d + cost;
        q.push({d + cost, v});
      }
    };
    const bool l = pass(ux - 1, uy), r = pass(ux + 1, uy), dn = pass(ux, uy - 1),
               up = pass(ux, uy + 1);
    if (l) relax(ux - 1, uy, 10);
    if (r) relax(ux + 1, uy, 10);
    if (dn) relax(ux, uy - 1, 10);
    if (up) relax(ux, uy + 1, 10);
    if (l && dn && pass(ux - 1, uy - 1)) relax(ux - 1, uy - 1, 14);
    if (r && dn && pass(ux + 1, uy - 1)) relax(ux + 1, uy - 1, 14);
    if (l && up && pass(ux - 1, uy + 1)) relax(ux - 1, uy + 1, 14);
    if (r && up && pass(ux + 1, uy + 1)) relax(ux + 1, uy + 1, 14);
  }
  const auto min_cells =
      static_cast<std::size_t>(std::max(1.0, std::ceil(min_length_m / g.resolution_m - 1e-9)));
  std::vector<char> seen(dist.size(), 0);
  for (int i = 0; i < static_cast<int>(dist.size()); ++i) {
    if (!frontier[i] || seen[i]) continue;
    RefFrontier f;
    std::vector<int> stack{i};
    seen[i] = 1;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      f.cells.push_back({u / w, u % w});
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = u % w + dx, y = u / w + dy;
          if (inside(x, y) && frontier[y * w + x] && !seen[y * w + x]) {
            seen[y * w + x] = 1;
            stack.push_back(y * w + x);
          }
        }
    }
    if (f.cells.size() < min_cells) continue;
    std::sort(f.cells.begin(), f.cells.end());
    // In metres, summed in row-major order, as the explorer does: ties between cells equally
    // near the centroid go to the first in row-major order in both.
    auto mx = [&](int x) { return g.origin_x_m + (x + 0.5) * g.resolution_m; };
    auto my = [&](int y) { return g.origin_y_m + (y + 0.5) * g.resolution_m; };
    double cx = 0, cy = 0;
    for (const auto& [y, x] : f.cells) cx += mx(x), cy += my(y);
    cx /= static_cast<double>(f.cells.size()), cy /= static_cast<double>(f.cells.size());
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [y, x] : f.cells) {
      const double d2 = (mx(x) - cx) * (mx(x) - cx) + (my(y) - cy) * (my(y) - cy);
      if (d2 < best) best = d2, f.goal = {y, x};
    }
    f.dist_tenths = dist[static_cast<std::size_t>(f.goal.first) * w + f.goal.second];
    out.frontiers.push_back(std::move(f));
  }
  std::sort(out.frontiers.begin(), out.frontiers.end());
  return out;
}

// Random rubble grids with unknown patches, known cells on the grid's border, robots on free,
// unknown and occupied cells and on the border, at three resolutions (clearance discs of
// 3 x 3 cells, radius 3, none).
TEST(FrontierExplorer, MatchesAPlainReferenceOnRandomGrids) {
  std::mt19937 rng(11);
  int compared = 0, with_frontiers = 0;
  for (const double res : {0.2, 0.1, 1.0}) {
    for (int trial = 0; trial < 40; ++trial) {
      OccupancyGrid map;
      map.geometry.width = 30 + static_cast<int>(rng() % 50);
      map.geometry.height = 20 + static_cast<int>(rng() % 50);
      map.geometry.resolution_m = res;
      map.geometry.origin_x_m = -3.0;
      map.geometry.origin_y_m = 1.5;
      const int w = map.geometry.width, h = map.geometry.height;
      map.data.assign(static_cast<std::size_t>(w) * h, OccupancyGrid::kUnknown);
      // Known: a few rectangles (some touching the border), with rubble and other values.
      const int rects = 1 + static_cast<int>(rng() % 4);
      for (int r = 0; r < rects; ++r) {
        const int x0 = static_cast<int>(rng() % w), y0 = static_cast<int>(rng() % h);
        const int x1 = std::min(w, x0 + 5 + static_cast<int>(rng() % w)),
                  y1 = std::min(h, y0 + 5 + static_cast<int>(rng() % h));
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const unsigned k = rng() % 100;
            map.data[static_cast<std::size_t>(y) * w + x] =
                k < 8 ? OccupancyGrid::kOccupied
                      : (k < 10 ? std::int8_t{70} : (k < 12 ? std::int8_t{30} : std::int8_t{0}));
          }
      }
      for (int k = 0; k < w * h / 40; ++k)  // unknown specks and odd negative values
        map.data[rng() % map.data.size()] =
            (k % 3 == 0) ? std::int8_t{-7} : OccupancyGrid::kUnknown;
      for (int probe = 0; probe < 3; ++probe) {
        // Probe 0 on a free cell, 1 anywhere, 2 on the grid's left border.
        int sx = probe == 2 ? 0 : static_cast<int>(rng() % w);
        int sy = static_cast<int>(rng() % h);
        for (int tries = 0; probe == 0 && tries < 1000; ++tries) {
          if (map.data[static_cast<std::size_t>(sy) * w + sx] == 0) break;
          sx = static_cast<int>(rng() % w), sy = static_cast<int>(rng() % h);
        }
        const double rx = map.geometry.origin_x_m + (sx + 0.3) * res;
        const double ry = map.geometry.origin_y_m + (sy + 0.6) * res;
        FrontierExplorerOptions o;
        o.min_frontier_length_m = 3.0 * res;
        FrontierExplorer e(o);
        const auto& got = e.update(map, rx, ry);
        const RefResult want = reference(map, rx, ry, o.min_clearance_m, o.min_frontier_length_m);
        SCOPED_TRACE("res " + std::to_string(res) + " trial " + std::to_string(trial) + " probe " +
                     std::to_string(probe));
        EXPECT_EQ(got.cells_visited, want.visited);
        EXPECT_EQ(got.frontier_cells, want.frontier_cells);
        std::vector<RefFrontier> mine;
        for (const Frontier& f : got.frontiers) {
          RefFrontier m;
          for (const Cell& c : f.cells) m.cells.push_back({c.iy, c.ix});
          m.goal = {static_cast<int>(std::lround((f.goal_y_m - 1.5) / res - 0.5)),
                    static_cast<int>(std::lround((f.goal_x_m + 3.0) / res - 0.5))};
          m.dist_tenths = static_cast<std::uint32_t>(std::lround(f.path_distance_m / res * 10));
          EXPECT_TRUE(std::is_sorted(m.cells.begin(), m.cells.end()));
          mine.push_back(std::move(m));
        }
        std::sort(mine.begin(), mine.end());
        ASSERT_EQ(mine.size(), want.frontiers.size());
        for (std::size_t i = 0; i < mine.size(); ++i) {
          EXPECT_EQ(mine[i].cells, want.frontiers[i].cells);
          EXPECT_EQ(mine[i].goal, want.frontiers[i].goal);
          EXPECT_EQ(mine[i].dist_tenths, want.frontiers[i].dist_tenths);
        }
        // A bound of the known cells (the exact box, the whole grid, a box reaching past the
        // grid) gives the same result as scanning the grid for them.
        world::CellBox exact;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            if (map.data[static_cast<std::size_t>(y) * w + x] != OccupancyGrid::kUnknown)
              exact.add(x, y);
        const world::CellBox whole{0, 0, w - 1, h - 1}, past{-5, -3, w + 7, h + 2};
        for (const world::CellBox& bound : {exact, whole, past}) {
          FrontierExplorer b(o);
          const auto& r = b.update(map, rx, ry, &bound);
          EXPECT_EQ(r.cells_visited, got.cells_visited);
          EXPECT_EQ(r.frontier_cells, got.frontier_cells);
          EXPECT_EQ(r.goal, got.goal);
          ASSERT_EQ(r.frontiers.size(), got.frontiers.size());
          for (std::size_t i = 0; i < r.frontiers.size(); ++i) {
            EXPECT_EQ(r.frontiers[i].id, got.frontiers[i].id);
            EXPECT_EQ(r.frontiers[i].cells, got.frontiers[i].cells);
            EXPECT_EQ(r.frontiers[i].path_distance_m, got.frontiers[i].path_distance_m);
            EXPECT_EQ(r.frontiers[i].goal_x_m, got.frontiers[i].goal_x_m);
            EXPECT_EQ(r.frontiers[i].goal_y_m, got.frontiers[i].goal_y_m);
          }
        }
        ++compared;
        with_frontiers += !mine.empty();
      }
    }
  }
  EXPECT_EQ(compared, 360);
  EXPECT_GT(with_frontiers, 120);  // the comparison is not vacuous
}

TEST(FrontierExplorer, RobotOffTheGridFindsNothing) {
  const Art a = corridorArt();
  FrontierExplorer e(unitOptions());
  EXPECT_TRUE(e.update(a.grid, -5.0, 1.0).frontiers.empty());
  EXPECT_TRUE(e.update(a.grid, std::nan(""), 1.0).frontiers.empty());
}

TEST(FrontierExplorer, MisuseThrows) {
  FrontierExplorerOptions o;
  o.distance_normaliser_m = 0.0;
  EXPECT_THROW(FrontierExplorer{o}, LogicError);
  o = {};
  o.min_clearance_m = -0.1;
  EXPECT_THROW(FrontierExplorer{o}, LogicError);
  FrontierExplorer e;
  EXPECT_THROW(e.setParams({.expl_enabled = true, .mob_weight = -1.0}), LogicError);
  OccupancyGrid broken;
  broken.geometry.width = 3;
  broken.geometry.height = 3;
  broken.geometry.resolution_m = 1.0;
  broken.data.assign(4, 0);
  EXPECT_THROW(e.update(broken, 0.5, 0.5), LogicError);
}

}  // namespace
}  // namespace ctxsar::robot
