#include <gtest/gtest.h>

#include <cmath>

#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/clearance_field.hpp>
#include <ctxsar/robot/ompl_planner.hpp>

#include "planner_test_grids.hpp"

namespace ctxsar::robot {
namespace {

using testing::addBorder;
using testing::bruteForceClearance;
using testing::fillRect;
using testing::firstCrossing;
using testing::makeGrid;
using world::OccupancyGrid;

PlanRequest request(double sx, double sy, double gx, double gy, std::uint64_t seed = 7) {
  PlanRequest r;
  r.start = {sx, sy, 0.0};
  r.goal = {gx, gy};
  r.seed = seed;
  return r;
}

/// A 12 m x 6 m room split by a wall at x = 6 with one gap of `gap_m` centred at y = 3.
OccupancyGrid wallWithGap(double gap_m) {
  auto g = makeGrid(12.0, 6.0, 0.05);
  addBorder(g);
  fillRect(g, 5.9, 0.0, 6.1, 3.0 - gap_m / 2);
  fillRect(g, 5.9, 3.0 + gap_m / 2, 6.1, 6.0);
  return g;
}

/// An S-shaped corridor 1.6 m wide in an 8 m x 8 m block.
OccupancyGrid sCorridor() {
  auto g = makeGrid(8.0, 8.0, 0.1);
  addBorder(g);
  fillRect(g, 0.0, 2.6, 6.4, 3.0);  // lower baffle, open on the right
  fillRect(g, 1.6, 5.0, 8.0, 5.4);  // upper baffle, open on the left
  return g;
}

void expectSoundPath(const OccupancyGrid& g, const PlanResult& r, const PlanRequest& q,
                     double radius_m) {
  ASSERT_EQ(r.status, PlanStatus::Solved);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_DOUBLE_EQ(r.path.front().x_m, q.start.x_m);
  EXPECT_DOUBLE_EQ(r.path.front().y_m, q.start.y_m);
  EXPECT_DOUBLE_EQ(r.path.back().x_m, q.goal.x_m);
  EXPECT_DOUBLE_EQ(r.path.back().y_m, q.goal.y_m);
  EXPECT_EQ(firstCrossing(g, r.path), "");
  // Footprint clearance, checked by brute force (the field is exact to within one cell).
  EXPECT_GE(bruteForceClearance(g, r.path), radius_m - g.geometry.resolution_m);
  EXPECT_NEAR(r.length_m, pathLength(r.path), 1e-9);
}

TEST(OmplPlanner, BothSetupsSolveAnSCorridorWithoutCrossingWalls) {
  const auto g = sCorridor();
  const auto q = request(1.0, 1.0, 1.0, 7.0);
  for (const auto& options : {OmplPlannerOptions::coarse(), OmplPlannerOptions::fine()}) {
    const OmplPlanner planner(options);
    const auto r = planner.plan(g, q);
    SCOPED_TRACE(std::string(planner.name()));
    expectSoundPath(g, r, q, options.robot_radius_m);
    // The corridor forces a detour: the path is much longer than the 6 m straight line.
    EXPECT_GT(r.length_m, 12.0);
    // Coarse stops at its first solution; fine (anytime RRT*) spends its whole budget.
    if (options.setup == OmplSetup::Coarse)
      EXPECT_LT(r.iterations, options.max_iterations);
    else
      EXPECT_EQ(r.iterations, options.max_iterations);
    for (std::size_t i = 1; i < r.path.size(); ++i)
      EXPECT_LE(std::hypot(r.path[i].x_m - r.path[i - 1].x_m, r.path[i].y_m - r.path[i - 1].y_m),
                options.waypoint_spacing_m + 1e-9);
  }
}

TEST(OmplPlanner, GapNarrowerThanTheCoarseInflationIsPassableOnlyForTheFineSetup) {
  // 0.8 m gap: the coarse setup needs 2 * (0.25 + 0.30) = 1.1 m, the fine one 2 * (0.25 + 0.05).
  const auto g = wallWithGap(0.8);
  const auto q = request(2.0, 3.0, 10.0, 3.0);
  const OmplPlanner coarse(OmplPlannerOptions::coarse()), fine(OmplPlannerOptions::fine());
  const auto rc = coarse.plan(g, q);
  EXPECT_EQ(rc.status, PlanStatus::NoPathFound);
  EXPECT_TRUE(rc.path.empty());
  EXPECT_EQ(rc.iterations, 0u);  // no chain of cells with 0.55 m clearance: no search at all
  const auto rf = fine.plan(g, q);
  expectSoundPath(g, rf, q, 0.25);
  EXPECT_GE(rf.min_clearance_m, 0.25 + 0.05 - 1e-9);
}

TEST(OmplPlanner, APocketWhoseOnlyWayOutIsTooNarrowCostsNoSearch) {
  // The mission's 0.2 m grid. The robot stands in a closed 1.4 m room whose one way out, a
  // mouth 0.8 m to its right, has 0.5 m of clearance: less than the 0.55 m the coarse setup
  // needs away from the start and the goal. The start's clearance (0.62 m, set by a pillar in
  // the room's far corner) is above the requirement, so no point near it may need less than
  // 0.55 m. A looser bound of the requirement near the start (its value less half a cell
  // diagonal: 0.48 m) let the mouth's cells pass, and the coarse setup then spent its whole
  // budget searching (in a mission: a robot in such a pocket did so for every frontier).
  auto g = makeGrid(12.0, 8.0, 0.2);
  addBorder(g);
  // Cells by their centres, inclusive.
  auto cells = [&g](double x0, double y0, double x1, double y1,
                    std::int8_t value = world::OccupancyGrid::kOccupied) {
    fillRect(g, x0 - 0.01, y0 - 0.01, x1 + 0.01, y1 + 0.01, value);
  };
  cells(2.3, 3.3, 2.3, 4.9);  // left wall
  cells(2.3, 3.3, 3.9, 3.3);  // bottom wall
  cells(2.3, 4.9, 3.9, 4.9);  // top wall
  cells(3.9, 3.3, 3.9, 3.5);  // right wall, below the mouth
  cells(3.9, 4.7, 3.9, 4.9);  // right wall, above it
  cells(2.5, 4.5, 2.5, 4.5);  // the pillar
  const ClearanceField field(g, OmplPlannerOptions::coarse().cells);
  const auto q = request(3.1, 4.1, 9.0, 4.1);
  const double cs = field.clearanceAt(q.start.x_m, q.start.y_m);
  ASSERT_NEAR(cs, 0.2 * std::sqrt(13.0) - 0.1, 1e-6);   // the pillar, 3 cells left and 2 up
  ASSERT_LT(cs - 0.71 * 0.2, 0.5);                      // the loose bound fell below the mouth's
  ASSERT_NEAR(field.clearanceAt(3.9, 4.1), 0.5, 1e-6);  // the mouth
  const OmplPlanner coarse(OmplPlannerOptions::coarse());
  const auto r = coarse.plan(g, q);
  EXPECT_EQ(r.status, PlanStatus::NoPathFound);
  EXPECT_EQ(r.iterations, 0u);
  // The same room with the mouth widened to the whole right side is left by a path.
  cells(3.9, 3.5, 3.9, 3.5, world::OccupancyGrid::kFree);
  cells(3.9, 4.7, 3.9, 4.7, world::OccupancyGrid::kFree);
  expectSoundPath(g, coarse.plan(g, q), q, 0.25);
}

TEST(OmplPlanner, AWalledInStartSkipsTheWiderRetryBoxAnOpenOneGetsIt) {
  // A 100 m arena on the mission's grid: the coarse setup's first box is the start and goal's
  // bounding box grown by 15 m, its retry box by 45 m.
  const OmplPlanner coarse(OmplPlannerOptions::coarse());
  {
    // The pocket of the test above, 40 m into the arena: walled in well inside the first box.
    auto g = makeGrid(100.0, 100.0, 0.2);
    addBorder(g);
    auto cells = [&g](double x0, double y0, double x1, double y1) {
      fillRect(g, 40.0 + x0 - 0.01, 40.0 + y0 - 0.01, 40.0 + x1 + 0.01, 40.0 + y1 + 0.01);
    };
    cells(2.3, 3.3, 2.3, 4.9);
    cells(2.3, 3.3, 3.9, 3.3);
    cells(2.3, 4.9, 3.9, 4.9);
    cells(3.9, 3.3, 3.9, 3.5);
    cells(3.9, 4.7, 3.9, 4.9);
    cells(2.5, 4.5, 2.5, 4.5);
    const auto r = coarse.plan(g, request(43.1, 44.1, 53.0, 44.1));
    EXPECT_EQ(r.status, PlanStatus::NoPathFound);
    EXPECT_EQ(r.iterations, 0u);
    EXPECT_EQ(r.attempts, 1u);  // the retry box could only have found the same walls
  }
  {
    // A wall between start and goal whose only gap (y 80 to 84) lies outside the first box
    // (y up to 59) but inside the retry box (y up to 89): the start's cells reach the first
    // box's edge, so the retry runs, and finds the detour.
    auto g = makeGrid(100.0, 100.0, 0.2);
    addBorder(g);
    fillRect(g, 47.8, 0.0, 48.2, 80.0);
    fillRect(g, 47.8, 84.0, 48.2, 100.0);
    const auto q = request(43.0, 44.0, 53.0, 44.0);
    const auto r = coarse.plan(g, q);
    expectSoundPath(g, r, q, 0.25);
    EXPECT_EQ(r.attempts, 2u);
    EXPECT_GT(r.length_m, 70.0);  // up to the gap and back down
  }
}

TEST(OmplPlanner, WideGapIsPassableForBothAndCoarseKeepsItsInflation) {
  const auto g = wallWithGap(1.6);
  const auto q = request(2.0, 1.5, 10.0, 4.5);
  const OmplPlanner coarse(OmplPlannerOptions::coarse());
  const auto r = coarse.plan(g, q);
  expectSoundPath(g, r, q, 0.25);
  EXPECT_GE(r.min_clearance_m, 0.55 - 1e-9);
}

TEST(OmplPlanner, FineSetupBuysClearanceWithLength) {
  // A pillar in the middle of an open room: the fine planner's objective keeps away from it.
  auto g = makeGrid(10.0, 6.0, 0.05);
  addBorder(g);
  fillRect(g, 4.5, 2.0, 5.5, 4.0);
  const auto q = request(1.0, 3.0, 9.0, 3.0);
  const OmplPlanner fine(OmplPlannerOptions::fine());
  const auto r = fine.plan(g, q);
  expectSoundPath(g, r, q, 0.25);
  EXPECT_GT(r.min_clearance_m, 0.6);  // well above the 0.30 it must keep
}

TEST(OmplPlanner, SameSeedSameMapGivesTheSamePathDifferentSeedsDiffer) {
  const auto g = sCorridor();
  for (const auto& options : {OmplPlannerOptions::coarse(), OmplPlannerOptions::fine()}) {
    const OmplPlanner planner(options);
    SCOPED_TRACE(std::string(planner.name()));
    const auto a = planner.plan(g, request(1.0, 1.0, 1.0, 7.0, 42));
    const auto other = planner.plan(g, request(1.0, 1.0, 1.0, 7.0, 43));  // interleaved on purpose
    const auto b = planner.plan(g, request(1.0, 1.0, 1.0, 7.0, 42));
    ASSERT_EQ(a.status, PlanStatus::Solved);
    ASSERT_EQ(b.status, PlanStatus::Solved);
    ASSERT_EQ(other.status, PlanStatus::Solved);
    EXPECT_EQ(a.path, b.path);  // bit-identical doubles
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_NE(a.path, other.path);
  }
}

TEST(OmplPlanner, StartAndGoalProblemsAreTypedStatuses) {
  const auto g = wallWithGap(1.6);
  const OmplPlanner planner(OmplPlannerOptions::coarse());
  EXPECT_EQ(planner.plan(g, request(6.0, 1.0, 10.0, 3.0)).status,
            PlanStatus::StartInCollision);  // in the wall
  EXPECT_EQ(planner.plan(g, request(6.0 - 0.1 - 0.2, 1.0, 10.0, 3.0)).status,
            PlanStatus::StartInCollision);  // 0.2 m from the wall < 0.25 m radius
  EXPECT_EQ(planner.plan(g, request(-1.0, 1.0, 10.0, 3.0)).status, PlanStatus::StartOffMap);
  EXPECT_EQ(planner.plan(g, request(2.0, 3.0, 6.0, 5.0)).status, PlanStatus::GoalInCollision);
  EXPECT_EQ(planner.plan(g, request(2.0, 3.0, 13.0, 3.0)).status, PlanStatus::GoalOffMap);
  EXPECT_EQ(toString(PlanStatus::StartInCollision), "start_in_collision");
}

TEST(OmplPlanner, StartInsideTheInflationButOutsideTheFootprintCanLeave) {
  const auto g = wallWithGap(1.6);
  const OmplPlanner planner(OmplPlannerOptions::coarse());
  // 0.35 m from the wall face: inside the 0.55 m inflated zone, clear of the 0.25 m footprint.
  const auto q = request(5.9 - 0.35, 1.0, 2.0, 1.0);
  const auto r = planner.plan(g, q);
  expectSoundPath(g, r, q, 0.25);
}

TEST(OmplPlanner, UnknownCellsAreFreeOrObstaclesAsConfigured) {
  auto g = wallWithGap(1.6);
  fillRect(g, 4.0, 0.0, 8.0, 6.0, OccupancyGrid::kUnknown);  // the wall is unexplored
  const auto q = request(2.0, 3.0, 10.0, 3.0);
  auto options = OmplPlannerOptions::coarse();
  EXPECT_EQ(OmplPlanner(options).plan(g, q).status, PlanStatus::Solved);
  options.cells.unknown_is_free = false;
  EXPECT_EQ(OmplPlanner(options).plan(g, q).status, PlanStatus::NoPathFound);
}

TEST(OmplPlanner, CriticalCellsAreAvoided) {
  auto g = makeGrid(10.0, 6.0, 0.1);
  addBorder(g);
  auto q = request(1.0, 3.0, 9.0, 3.0);
  // A "hole" across the room except for a 1.5 m passage at the top.
  q.is_critical = [](double x, double y) { return x > 4.5 && x < 5.5 && y < 4.3; };
  const OmplPlanner planner(OmplPlannerOptions::coarse());
  const auto r = planner.plan(g, q);
  ASSERT_EQ(r.status, PlanStatus::Solved);
  for (const auto& w : r.path)
    EXPECT_FALSE(w.x_m > 4.2 && w.x_m < 5.8 && w.y_m < 4.5) << w.x_m << ", " << w.y_m;
  q.is_critical = [](double x, double) { return x > 4.5 && x < 5.5; };  // no way across
  EXPECT_EQ(planner.plan(g, q).status, PlanStatus::NoPathFound);
}

TEST(OmplPlanner, RetriesOnTheWholeGridWhenTheLocalWindowHasNoPath) {
  // Start and goal 2 m apart across a wall whose only gap is 8 m away.
  auto g = makeGrid(20.0, 20.0, 0.1);
  addBorder(g);
  fillRect(g, 9.9, 0.0, 10.1, 17.0);
  auto options = OmplPlannerOptions::coarse();
  options.planning_margin_m = 3.0;
  const auto q = request(9.0, 5.0, 11.0, 5.0);
  const auto r = OmplPlanner(options).plan(g, q);
  expectSoundPath(g, r, q, 0.25);
  EXPECT_GT(r.length_m, 2 * 12.0);
}

TEST(OmplPlanner, RejectsNonsenseOptionsAndTooCoarseMaps) {
  auto bad = OmplPlannerOptions::coarse();
  bad.robot_radius_m = -1.0;
  EXPECT_THROW(OmplPlanner{bad}, LogicError);
  bad = OmplPlannerOptions::fine();
  bad.max_iterations = 0;
  EXPECT_THROW(OmplPlanner{bad}, LogicError);
  bad = OmplPlannerOptions::fine();
  bad.goal_bias = 1.0;
  EXPECT_THROW(OmplPlanner{bad}, LogicError);
  bad = OmplPlannerOptions::coarse();
  bad.range_m = std::nan("");
  EXPECT_THROW(OmplPlanner{bad}, LogicError);
  bad = OmplPlannerOptions::fine();
  bad.rewire_factor = 0.0;
  EXPECT_THROW(OmplPlanner{bad}, LogicError);

  const auto coarse_map = makeGrid(20.0, 20.0, 0.5);  // 0.5 m cells for a 0.25 m robot
  const OmplPlanner planner(OmplPlannerOptions::coarse());
  EXPECT_THROW(planner.plan(coarse_map, request(2, 2, 10, 10)), LogicError);
  OccupancyGrid empty;
  EXPECT_THROW(planner.plan(empty, request(2, 2, 10, 10)), LogicError);
  EXPECT_THROW(planner.plan(sCorridor(), request(std::nan(""), 2, 10, 10)), LogicError);
}

}  // namespace
}  // namespace ctxsar::robot
