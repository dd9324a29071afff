#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/occupancy_mapper.hpp>
#include <limits>

namespace ctxsar::robot {
namespace {

using world::Cell;
using world::OccupancyGrid;

OccupancyMapperOptions smallMap() {
  OccupancyMapperOptions o;
  o.resolution_m = 0.1;
  o.size_x_m = 10.0;
  o.size_y_m = 5.0;
  o.no_return_clear_range_m = 1.0;
  return o;
}

LaserScan oneBeam(float range, double angle = 0.0) {
  LaserScan s;
  s.angle_min_rad = angle;
  s.angle_increment_rad = 0.0;
  s.range_max_m = 20.0;
  s.ranges_m = {range};
  return s;
}

std::int8_t at(const OccupancyMapper& m, int ix, int iy) { return m.grid().at(Cell{ix, iy}); }

TEST(OccupancyMapper, GeometryFollowsTheOptions) {
  OccupancyMapper m(smallMap());
  EXPECT_EQ(m.geometry().width, 100);
  EXPECT_EQ(m.geometry().height, 50);
  EXPECT_EQ(m.grid().data.size(), 5000u);
  EXPECT_TRUE(std::all_of(m.grid().data.begin(), m.grid().data.end(),
                          [](std::int8_t v) { return v == OccupancyGrid::kUnknown; }));
  EXPECT_EQ(m.knownCellCount(), 0u);
}

TEST(OccupancyMapper, RejectsBadOptions) {
  auto bad = smallMap();
  bad.resolution_m = 0.0;
  EXPECT_THROW(OccupancyMapper{bad}, LogicError);
  bad = smallMap();
  bad.log_odds_miss = 0.3;
  EXPECT_THROW(OccupancyMapper{bad}, LogicError);
  bad = smallMap();
  bad.occupied_above_log_odds = 4.0;  // above the clamp: nothing could ever be occupied
  EXPECT_THROW(OccupancyMapper{bad}, LogicError);
  bad = smallMap();
  bad.size_x_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(OccupancyMapper{bad}, LogicError);
}

TEST(OccupancyMapper, OneBeamClearsItsCellsAndMarksItsEnd) {
  OccupancyMapper m(smallMap());
  ASSERT_TRUE(m.integrate(oneBeam(2.0f), Pose2D{1.05, 1.05, 0.0}));
  for (int ix = 10; ix < 30; ++ix) EXPECT_EQ(at(m, ix, 10), OccupancyGrid::kFree) << ix;
  EXPECT_EQ(at(m, 30, 10), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(m, 31, 10), OccupancyGrid::kUnknown);
  EXPECT_EQ(at(m, 9, 10), OccupancyGrid::kUnknown);
  EXPECT_EQ(at(m, 20, 11), OccupancyGrid::kUnknown);
  EXPECT_EQ(m.knownCellCount(), 21u);
  EXPECT_NEAR(m.knownAreaM2(), 0.21, 1e-9);
  EXPECT_NEAR(m.logOdds(Cell{30, 10}), 0.85, 1e-3);
  EXPECT_NEAR(m.logOdds(Cell{15, 10}), -0.4, 1e-3);
}

TEST(OccupancyMapper, TheSensorMountingIsApplied) {
  OccupancyMapper m(smallMap());
  LaserScan s = oneBeam(1.0f);
  s.sensor_in_robot = Pose2D{0.0, 0.5, M_PI / 2};  // 0.5 m to the left, looking left
  ASSERT_TRUE(m.integrate(s, Pose2D{2.05, 1.05, 0.0}));
  EXPECT_EQ(at(m, 20, 15), OccupancyGrid::kFree);
  EXPECT_EQ(at(m, 20, 25), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(m, 20, 10), OccupancyGrid::kUnknown);
}

TEST(OccupancyMapper, NoReturnClearsUpToTheClearRangeWithoutAHit) {
  OccupancyMapper m(smallMap());
  ASSERT_TRUE(
      m.integrate(oneBeam(std::numeric_limits<float>::quiet_NaN()), Pose2D{1.05, 1.05, 0.0}));
  for (int ix = 10; ix <= 20; ++ix) EXPECT_EQ(at(m, ix, 10), OccupancyGrid::kFree) << ix;
  EXPECT_EQ(at(m, 21, 10), OccupancyGrid::kUnknown);
  EXPECT_EQ(m.knownCellCount(), 11u);
  // A reading at or beyond range_max is "no return" too.
  OccupancyMapper m2(smallMap());
  ASSERT_TRUE(m2.integrate(oneBeam(20.0f), Pose2D{1.05, 1.05, 0.0}));
  EXPECT_EQ(m2.knownCellCount(), 11u);
  EXPECT_EQ(at(m2, 20, 10), OccupancyGrid::kFree);
}

TEST(OccupancyMapper, MapDisabledIntegratesNothing) {
  OccupancyMapper m(smallMap());
  m.setParams({.map_enabled = false});
  EXPECT_FALSE(m.integrate(oneBeam(2.0f), Pose2D{1.05, 1.05, 0.0}));
  EXPECT_EQ(m.knownCellCount(), 0u);
  EXPECT_TRUE(m.takeChanges().empty());
  m.setParams({.map_enabled = true});
  EXPECT_TRUE(m.integrate(oneBeam(2.0f), Pose2D{1.05, 1.05, 0.0}));
  EXPECT_EQ(m.knownCellCount(), 21u);
}

TEST(OccupancyMapper, ChangesListEachChangedCellOnceWithTheirBox) {
  OccupancyMapper m(smallMap());
  m.integrate(oneBeam(2.0f), Pose2D{1.05, 1.05, 0.0});
  m.integrate(oneBeam(2.0f), Pose2D{1.05, 1.05, 0.0});  // same values again: no new change
  MapChanges c = m.takeChanges();
  EXPECT_EQ(c.cells.size(), 21u);
  EXPECT_EQ(c.min_ix, 10);
  EXPECT_EQ(c.max_ix, 30);
  EXPECT_EQ(c.min_iy, 10);
  EXPECT_EQ(c.max_iy, 10);
  EXPECT_TRUE(m.takeChanges().empty());
  m.integrate(oneBeam(2.0f), Pose2D{1.05, 1.05, 0.0});
  EXPECT_TRUE(m.takeChanges().empty()) << "values did not change";
  m.integrate(oneBeam(1.0f, M_PI / 2), Pose2D{1.05, 1.05, 0.0});
  c = m.takeChanges();
  EXPECT_EQ(c.cells.size(),
            10u);  // (10, 11..19) free, (10, 20) occupied; (10, 10) was free already
  EXPECT_EQ(c.min_iy, 11);
  EXPECT_EQ(c.max_iy, 20);
}

TEST(OccupancyMapper, LogOddsClampAndAnOccupiedCellClearsAfterEightMisses) {
  OccupancyMapper m(smallMap());
  const Pose2D pose{1.05, 1.05, 0.0};
  for (int k = 0; k < 20; ++k) m.integrate(oneBeam(2.0f), pose);
  EXPECT_NEAR(m.logOdds(Cell{30, 10}), 3.5, 1e-3);
  EXPECT_NEAR(m.logOdds(Cell{15, 10}), -2.0, 1e-3);
  for (int k = 1; k <= 10; ++k) {
    m.integrate(oneBeam(3.0f), pose);  // passes through (30, 10)
    const std::int8_t v = at(m, 30, 10);
    if (k <= 7) {
      EXPECT_EQ(v, OccupancyGrid::kOccupied) << k;
    } else if (k <= 9) {
      EXPECT_EQ(v, OccupancyGrid::kUnknown) << k;
    } else {
      EXPECT_EQ(v, OccupancyGrid::kFree) << k;
    }
  }
}

TEST(OccupancyMapper, ExploredAreaNeverShrinksWhenACellTurnsUnknownAgain) {
  OccupancyMapper m(smallMap());
  const Pose2D pose{1.05, 1.05, 0.0};
  for (int k = 0; k < 20; ++k) m.integrate(oneBeam(2.0f), pose);
  const std::size_t known = m.knownCellCount(), explored = m.exploredCellCount();
  EXPECT_EQ(known, explored);
  for (int k = 1; k <= 8; ++k) m.integrate(oneBeam(3.0f), pose);  // (30, 10) is unknown again
  ASSERT_EQ(at(m, 30, 10), OccupancyGrid::kUnknown);
  EXPECT_EQ(m.exploredCellCount(), m.knownCellCount() + 1);  // counted once, still counted
  EXPECT_GT(m.exploredCellCount(), explored);  // the longer beam explored ten more cells
  const double r = m.geometry().resolution_m;
  EXPECT_DOUBLE_EQ(m.exploredAreaM2(), m.exploredCellCount() * r * r);
  // The explored box is the box of every cell ever known: it keeps (30, 10), unknown again.
  world::CellBox want;
  const auto& g = m.grid().geometry;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix)
      if (at(m, ix, iy) != OccupancyGrid::kUnknown) want.add(ix, iy);
  want.add(30, 10);
  EXPECT_EQ(m.exploredBox(), want);
  m.clear();
  EXPECT_EQ(m.exploredCellCount(), 0u);
  EXPECT_TRUE(m.exploredBox().empty());
}

TEST(OccupancyMapper, AHitWinsOverAMissInTheSameScanAndEachCellUpdatesOnce) {
  OccupancyMapper m(smallMap());
  LaserScan s = oneBeam(2.0f);
  s.ranges_m = {2.0f, 3.0f, 3.0f};  // three beams on the same bearing
  m.integrate(s, Pose2D{1.05, 1.05, 0.0});
  EXPECT_EQ(at(m, 30, 10), OccupancyGrid::kOccupied);
  EXPECT_NEAR(m.logOdds(Cell{30, 10}), 0.85, 1e-3);
  EXPECT_NEAR(m.logOdds(Cell{20, 10}), -0.4, 1e-3) << "crossed by three beams, updated once";
}

TEST(OccupancyMapper, BeamsAreClippedAtTheBorder) {
  OccupancyMapper m(smallMap());
  m.integrate(oneBeam(15.0f), Pose2D{8.05, 1.05, 0.0});  // ends 13 m beyond a 10 m map
  EXPECT_EQ(at(m, 99, 10), OccupancyGrid::kFree);
  // From outside the grid, the part of the beam inside is still integrated.
  OccupancyMapper m2(smallMap());
  m2.integrate(oneBeam(3.0f), Pose2D{-1.0, 1.05, 0.0});
  EXPECT_EQ(at(m2, 0, 10), OccupancyGrid::kFree);
  EXPECT_EQ(at(m2, 20, 10), OccupancyGrid::kOccupied);
}

TEST(OccupancyMapper, AnAbsurdlyLongBeamStopsAtTheBorderAndAMissingBeamDoesNothing) {
  auto o = smallMap();
  o.no_return_clear_range_m = 1e9;
  OccupancyMapper m(o);
  LaserScan s = oneBeam(1e8f);
  s.range_max_m = 1e9;
  m.integrate(s, Pose2D{1.05, 1.05, 0.0});  // 1e9 cells long: must not walk them
  EXPECT_EQ(at(m, 99, 10), OccupancyGrid::kFree) << "a hit beyond the border is no hit";
  EXPECT_EQ(m.knownCellCount(), 90u);
  OccupancyMapper m2(smallMap());
  m2.integrate(oneBeam(3.0f, M_PI), Pose2D{-1.0, 1.05, 0.0});  // outside, looking away
  EXPECT_EQ(m2.knownCellCount(), 0u);
  auto huge = smallMap();
  huge.resolution_m = 0.0002;  // 50 000 x 25 000 cells
  EXPECT_THROW(OccupancyMapper{huge}, LogicError);
}

TEST(OccupancyMapper, ASquareRoomIsMappedClosed) {
  OccupancyMapper m(smallMap());
  // Room [1.05, 4.05]² m (walls through cell centres), robot at its centre; exact ranges.
  const double cx = 2.55, cy = 2.55;
  LaserScan s;
  s.angle_min_rad = -M_PI;
  s.angle_increment_rad = 2 * M_PI / 720;
  s.range_max_m = 20.0;
  for (int i = 0; i < 720; ++i) {
    const double a = s.angleOf(i), c = std::cos(a), sn = std::sin(a);
    double r = 1e9;
    if (c > 1e-9) r = std::min(r, (4.05 - cx) / c);
    if (c < -1e-9) r = std::min(r, (1.05 - cx) / c);
    if (sn > 1e-9) r = std::min(r, (4.05 - cy) / sn);
    if (sn < -1e-9) r = std::min(r, (1.05 - cy) / sn);
    s.ranges_m.push_back(static_cast<float>(r));
  }
  m.integrate(s, Pose2D{cx, cy, 0.0});
  for (int i = 12; i <= 38; ++i) {
    EXPECT_EQ(at(m, i, 25), OccupancyGrid::kFree) << i;
    EXPECT_EQ(at(m, 25, i), OccupancyGrid::kFree) << i;
  }
  EXPECT_EQ(at(m, 40, 25), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(m, 10, 25), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(m, 25, 10), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(m, 25, 40), OccupancyGrid::kOccupied);
  EXPECT_EQ(at(m, 45, 25), OccupancyGrid::kUnknown);  // behind the wall
  EXPECT_EQ(at(m, 70, 40), OccupancyGrid::kUnknown);
}

TEST(OccupancyMapper, BadInputIsAnInputError) {
  OccupancyMapper m(smallMap());
  LaserScan s = oneBeam(1.0f);
  s.range_max_m = -1.0;
  EXPECT_THROW(m.integrate(s, Pose2D{}), InputError);
  EXPECT_THROW(
      m.integrate(oneBeam(1.0f), Pose2D{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}),
      InputError);
}

TEST(OccupancyMapper, ClearForgetsEverything) {
  OccupancyMapper m(smallMap());
  m.integrate(oneBeam(2.0f), Pose2D{1.05, 1.05, 0.0});
  m.clear();
  EXPECT_EQ(m.knownCellCount(), 0u);
  EXPECT_TRUE(m.takeChanges().empty());
  EXPECT_EQ(at(m, 30, 10), OccupancyGrid::kUnknown);
  EXPECT_EQ(m.logOdds(Cell{30, 10}), 0.0);
}

}  // namespace
}  // namespace ctxsar::robot
