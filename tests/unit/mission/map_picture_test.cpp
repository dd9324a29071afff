// writeMapPicture draws real PNGs; the tests read them back with cairo and look at pixels.
#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/map_picture.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "support/expect_error.hpp"
#include "support/png_image.hpp"

using namespace ctxsar;
using mission::MapPicture;
using mission::MapPoint;
namespace fs = std::filesystem;

namespace {

using ctxsar::testing::readPng;
using Png = ctxsar::testing::PngImage;

/// 100 x 80 cells of 0.1 m from (-2, -3): free, with an occupied block at cells x 10..19,
/// y 50..59 and unknown cells x 60..99, y 0..29.
world::OccupancyGrid testGrid() {
  world::OccupancyGrid g;
  g.geometry.width = 100;
  g.geometry.height = 80;
  g.geometry.resolution_m = 0.1;
  g.geometry.origin_x_m = -2.0;
  g.geometry.origin_y_m = -3.0;
  g.data.assign(100 * 80, world::OccupancyGrid::kFree);
  for (int iy = 50; iy < 60; ++iy)
    for (int ix = 10; ix < 20; ++ix) g.at({ix, iy}) = world::OccupancyGrid::kOccupied;
  for (int iy = 0; iy < 30; ++iy)
    for (int ix = 60; ix < 100; ++ix) g.at({ix, iy}) = world::OccupancyGrid::kUnknown;
  return g;
}

/// Centre of cell (ix, iy) of testGrid() in the world.
MapPoint centre(int ix, int iy) { return {-2.0 + (ix + 0.5) * 0.1, -3.0 + (iy + 0.5) * 0.1}; }

class MapPictureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("ctxsar_map_picture_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(MapPictureTest, SizeFollowsTheLayoutAndTheLongerMapSideIsMaxPixels) {
  const auto grid = testGrid();
  MapPicture p;
  p.robot_map = &grid;
  p.max_pixels = 400;
  const auto L = mission::mapPictureLayout(p);
  EXPECT_EQ(L.map_width_px, 400);  // 100 cells wide, the longer side
  EXPECT_EQ(L.map_height_px, 320);
  EXPECT_DOUBLE_EQ(L.px_per_m, 40.0);
  const fs::path png = dir_ / "map.png";
  mission::writeMapPicture(p, png);
  ASSERT_TRUE(fs::exists(png));
  const Png img = readPng(png);
  EXPECT_EQ(img.width, L.width_px);
  EXPECT_EQ(img.height, L.height_px);
  EXPECT_GT(L.width_px, L.map_width_px);  // a legend panel beside the map, not over it
}

TEST_F(MapPictureTest, OccupiedIsBlackFreeIsWhiteUnknownIsLightGrey) {
  const auto grid = testGrid();
  MapPicture p;
  p.robot_map = &grid;
  p.max_pixels = 400;
  p.end = centre(40, 10);
  const auto L = mission::mapPictureLayout(p);
  const fs::path png = dir_ / "map.png";
  mission::writeMapPicture(p, png);
  const Png img = readPng(png);
  auto px = [&](MapPoint w) {
    return img.at(static_cast<int>(L.column(w.x_m)), static_cast<int>(L.row(w.y_m)));
  };
  EXPECT_EQ(px(centre(15, 55)), 0x000000u);  // the occupied block
  EXPECT_EQ(px(centre(40, 70)), 0xffffffu);  // free
  const std::uint32_t unknown = px(centre(80, 15));
  EXPECT_EQ(unknown >> 16, unknown & 0xff);  // grey: r == b
  EXPECT_GT(unknown & 0xff, 0xb0u);          // light
  EXPECT_LT(unknown & 0xff, 0xf0u);          // but not white
  // y grows up: the block (rows 50..59 from the bottom) is in the upper part of the map.
  EXPECT_LT(L.row(centre(15, 55).y_m), L.map_top_px + L.map_height_px / 2);
}

TEST_F(MapPictureTest, VictimsAndMarksLandWhereTheyAre) {
  const auto grid = testGrid();
  MapPicture p;
  p.robot_map = &grid;
  p.max_pixels = 400;
  p.victims_found = {centre(30, 20)};
  p.victims_missed = {centre(50, 40)};
  p.frontier_goals = {centre(70, 60)};
  p.trajectory = {centre(5, 5), centre(5, 45)};
  p.end = centre(90, 70);
  p.ended_fatally = true;
  const auto L = mission::mapPictureLayout(p);
  const fs::path png = dir_ / "map.png";
  mission::writeMapPicture(p, png);
  const Png img = readPng(png);
  auto col = [&](MapPoint w) { return static_cast<int>(L.column(w.x_m)); };
  auto row = [&](MapPoint w) { return static_cast<int>(L.row(w.y_m)); };
  // Photographed: a green disc.
  const MapPoint f = p.victims_found[0];
  EXPECT_GT(img.green(col(f), row(f)), 150);
  EXPECT_LT(img.red(col(f), row(f)), 60);
  EXPECT_LT(img.blue(col(f), row(f)), 60);
  // Missed: a red ring, hollow (white at its centre, red on its circle of 7 px).
  const MapPoint m = p.victims_missed[0];
  EXPECT_EQ(img.at(col(m), row(m)), 0xffffffu);
  EXPECT_GT(img.red(col(m) + 7, row(m)), 180);
  EXPECT_LT(img.green(col(m) + 7, row(m)), 80);
  // Frontier goal: magenta.
  const MapPoint g = p.frontier_goals[0];
  EXPECT_GT(img.red(col(g), row(g)), 180);
  EXPECT_GT(img.blue(col(g), row(g)), 180);
  EXPECT_LT(img.green(col(g), row(g)), 80);
  // The estimated path: blue halfway along it.
  const MapPoint mid = centre(5, 25);
  EXPECT_GT(img.blue(col(mid), row(mid)), 200);
  EXPECT_LT(img.red(col(mid), row(mid)), 100);
  // A fatal end: black at the cross's centre, white where a non-fatal ring would be hollow.
  EXPECT_LT(img.red(col(p.end), row(p.end)), 60);
  EXPECT_LT(img.blue(col(p.end), row(p.end)), 60);
}

TEST_F(MapPictureTest, AprioriZonesTintFreeCellsAndLeaveWallsBlack) {
  auto grid = testGrid();
  // The a priori map: 50 x 40 cells of 0.2 m, same origin; mobility hard on its left half,
  // easy on its right half.
  world::OccupancyGrid occ;
  occ.geometry = {50, 40, 0.2, -2.0, -3.0, 0.0};
  occ.data.assign(50 * 40, world::OccupancyGrid::kUnknown);
  world::GridLayer<world::Mobility> mob{occ.geometry, {}};
  world::GridLayer<world::VictimDifficulty> vic{occ.geometry, {}};
  mob.data.assign(50 * 40, world::Mobility::Easy);
  vic.data.assign(50 * 40, world::VictimDifficulty::Easy);
  for (int iy = 0; iy < 40; ++iy)
    for (int ix = 0; ix < 25; ++ix) mob.at({ix, iy}) = world::Mobility::Hard;
  const world::AprioriMap apriori(occ, mob, vic, {{3.0, 2.0}});
  MapPicture p;
  p.robot_map = &grid;
  p.apriori = &apriori;
  p.max_pixels = 400;
  p.comm_range_m = 2.0;
  p.end = centre(40, 10);
  const auto L = mission::mapPictureLayout(p);
  const fs::path png = dir_ / "map.png";
  mission::writeMapPicture(p, png);
  const Png img = readPng(png);
  auto at = [&](MapPoint w) {
    return std::pair{static_cast<int>(L.column(w.x_m)), static_cast<int>(L.row(w.y_m))};
  };
  const auto [hx, hy] = at(centre(30, 65));  // free, hard mobility
  EXPECT_GT(img.red(hx, hy), img.green(hx, hy) + 40);
  EXPECT_GT(img.red(hx, hy), img.blue(hx, hy) + 40);
  const auto [ex, ey] = at(centre(75, 65));  // free, easy mobility
  EXPECT_GT(img.green(ex, ey), img.red(ex, ey) + 40);
  const auto [bx, by] = at(centre(15, 55));  // occupied stays black under a hard zone
  EXPECT_EQ(img.at(bx, by), 0x000000u);
  const auto [ux, uy] = at(centre(80, 15));  // unknown is not tinted
  EXPECT_EQ(img.red(ux, uy), img.green(ux, uy));
  // The comm point: a blue square.
  const auto cx = static_cast<int>(L.column(3.0)), cy = static_cast<int>(L.row(2.0));
  EXPECT_GT(img.blue(cx, cy), 150);
  EXPECT_LT(img.red(cx, cy), 60);
}

TEST_F(MapPictureTest, HardVictimZonesAreHatched) {
  auto grid = testGrid();
  world::OccupancyGrid occ;
  occ.geometry = grid.geometry;
  occ.data.assign(grid.data.size(), world::OccupancyGrid::kUnknown);
  world::GridLayer<world::Mobility> mob{occ.geometry, {}};
  world::GridLayer<world::VictimDifficulty> vic{occ.geometry, {}};
  mob.data.assign(occ.data.size(), world::Mobility::Unknown);
  vic.data.assign(occ.data.size(), world::VictimDifficulty::Hard);
  const world::AprioriMap apriori(occ, mob, vic, {});
  MapPicture p;
  p.robot_map = &grid;
  p.apriori = &apriori;
  p.max_pixels = 400;
  p.end = centre(95, 5);
  const auto L = mission::mapPictureLayout(p);
  const fs::path png = dir_ / "map.png";
  mission::writeMapPicture(p, png);
  const Png img = readPng(png);
  // Along a free row, some pixels are hatch (purple) and most stay white.
  const int y = static_cast<int>(L.row(centre(0, 70).y_m));
  int hatched = 0, white = 0;
  for (int x = static_cast<int>(L.column(centre(30, 0).x_m));
       x < static_cast<int>(L.column(centre(90, 0).x_m)); ++x) {
    if (img.at(x, y) == 0xffffffu)
      ++white;
    else if (img.blue(x, y) > img.green(x, y) + 40)
      ++hatched;
  }
  EXPECT_GT(hatched, 10);
  EXPECT_GT(white, 3 * hatched);
}

TEST_F(MapPictureTest, FineOccupiedCellsSurviveDownscaling) {
  // 2000 x 20 cells drawn 500 pixels wide: 4 cells per pixel; one occupied cell still shows.
  world::OccupancyGrid grid;
  grid.geometry = {2000, 20, 0.05, 0.0, 0.0, 0.0};
  grid.data.assign(2000 * 20, world::OccupancyGrid::kFree);
  grid.at({1001, 10}) = world::OccupancyGrid::kOccupied;
  // The true walls, finer still (0.025 m): one wall cell far from the occupied one.
  world::OccupancyGrid walls;
  walls.geometry = {4000, 40, 0.025, 0.0, 0.0, 0.0};
  walls.data.assign(4000 * 40, world::OccupancyGrid::kFree);
  walls.at({1001, 3}) = world::OccupancyGrid::kOccupied;
  MapPicture p;
  p.robot_map = &grid;
  p.true_walls = &walls;
  p.max_pixels = 500;
  p.end = {99.0, 0.9};
  const auto L = mission::mapPictureLayout(p);
  ASSERT_EQ(L.map_width_px, 500);
  ASSERT_EQ(L.map_height_px, 5);
  const fs::path png = dir_ / "map.png";
  mission::writeMapPicture(p, png);
  const Png img = readPng(png);
  const double x = (1001 + 0.5) * 0.05, y = (10 + 0.5) * 0.05;
  EXPECT_EQ(img.at(static_cast<int>(L.column(x)), static_cast<int>(L.row(y))), 0x000000u);
  // The true wall cell: faint blue-grey over free, neither white nor black.
  const double wx = (1001 + 0.5) * 0.025, wy = (3 + 0.5) * 0.025;
  const auto wall = img.at(static_cast<int>(L.column(wx)), static_cast<int>(L.row(wy)));
  EXPECT_NE(wall, 0xffffffu);
  EXPECT_GT(wall & 0xff, (wall >> 16) & 0xff);  // bluish
  EXPECT_GT((wall >> 16) & 0xff, 0x60u);        // faint, not a mapped wall
}

TEST_F(MapPictureTest, NullRobotMapIsALogicError) {
  MapPicture p;
  EXPECT_THROW(mission::writeMapPicture(p, dir_ / "map.png"), LogicError);
  EXPECT_FALSE(fs::exists(dir_ / "map.png"));
}

TEST_F(MapPictureTest, UnwritablePathIsAnInputErrorNamingIt) {
  const auto grid = testGrid();
  MapPicture p;
  p.robot_map = &grid;
  p.max_pixels = 100;
  const fs::path png = dir_ / "no_such_folder" / "map.png";
  const InputError e = ctxsar::testing::inputError([&] { mission::writeMapPicture(p, png); });
  EXPECT_EQ(e.file(), png.string());
  EXPECT_TRUE(ctxsar::testing::contains(e.message(), "cannot write")) << e.what();
}

}  // namespace
