#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/frontier_explorer.hpp>
#include <ctxsar/robot/occupancy_mapper.hpp>
#include <limits>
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
