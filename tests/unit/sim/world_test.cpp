#include <gtest/gtest.h>

#include "support/expect_error.hpp"

#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/world.hpp>
#include <ctxsar/world/apriori_map.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using ctxsar::InputError;
using ctxsar::LogicError;
using ctxsar::sim::World;

namespace {

const fs::path kWorlds = fs::path(CTXSAR_TEST_DATA_DIR) / "worlds";
using ctxsar::testing::contains;
using ctxsar::testing::inputError;

int count(const World& w, std::int8_t value) {
  int n = 0;
  for (auto v : w.walls().data) n += v == value;
  return n;
}

}  // namespace

TEST(World, LoadsTheSmallWorld) {
  const World w = World::load(kWorlds / "small" / "world.yaml");
  EXPECT_EQ(w.geometry().width, 160);
  EXPECT_EQ(w.geometry().height, 80);
  EXPECT_DOUBLE_EQ(w.geometry().resolution_m, 0.25);
  EXPECT_TRUE(w.source().is_absolute());
  EXPECT_EQ(w.aprioriPath(),
            (fs::path(CTXSAR_SOURCE_DIR) / "maps" / "example" / "apriori.yaml").lexically_normal());
  // The a priori map it names loads and shares the frame.
  const auto apriori = ctxsar::world::AprioriMap::load(w.aprioriPath());
  EXPECT_DOUBLE_EQ(apriori.geometry().width * apriori.geometry().resolution_m,
                   w.geometry().width * w.geometry().resolution_m);

  EXPECT_DOUBLE_EQ(w.start().x_m, 2.0);
  EXPECT_DOUBLE_EQ(w.start().y_m, 2.0);
  EXPECT_DOUBLE_EQ(w.start().yaw_rad, 1.57);

  ASSERT_EQ(w.victims().size(), 3u);
  EXPECT_EQ(w.victims()[1].id, 1);
  EXPECT_DOUBLE_EQ(w.victims()[0].occlusion, 0.2);
  EXPECT_DOUBLE_EQ(w.victims()[1].z_m, 1.2);
  EXPECT_DOUBLE_EQ(w.victims()[1].occlusion, 0.0);  // default
  EXPECT_DOUBLE_EQ(w.victims()[2].z_m, 0.0);        // default
  EXPECT_DOUBLE_EQ(w.victims()[2].x_m, 34.0);

  ASSERT_EQ(w.commStations().size(), 2u);
  EXPECT_DOUBLE_EQ(w.commStations()[1].range_m, 10.0);

  ASSERT_EQ(w.events().size(), 2u);  // sorted by time
  EXPECT_DOUBLE_EQ(w.events()[0].at_s, 120.5);
  EXPECT_DOUBLE_EQ(w.events()[0].x1_m, 22.0);
  EXPECT_DOUBLE_EQ(w.events()[1].at_s, 400.0);
  EXPECT_DOUBLE_EQ(w.events()[1].width_m, 0.4);
}

TEST(World, WallsOutsideAndFloor) {
  const World w = World::load(kWorlds / "small" / "world.yaml");
  EXPECT_TRUE(w.isWallAt(0.1, 5.0));      // border
  EXPECT_TRUE(w.isWallAt(19.75, 5.0));    // interior wall
  EXPECT_TRUE(w.isFloorAt(19.75, 13.0));  // above the interior wall's end
  EXPECT_TRUE(w.isFloorAt(5.0, 5.0));
  EXPECT_TRUE(w.isOutsideAt(38.0, 18.0));  // unknown corner
  EXPECT_FALSE(w.isWallAt(38.0, 18.0));
  EXPECT_TRUE(w.isOutsideAt(-1.0, 5.0));  // off the grid
  EXPECT_FALSE(w.isWallAt(-1.0, 5.0));
  EXPECT_FALSE(w.isFloorAt(-1.0, 5.0));
  EXPECT_TRUE(w.isOutside({-1, 0}));
  EXPECT_FALSE(w.isWall({160, 0}));
  // 16 x 16 outside cells in the corner; border and interior wall counted independently.
  EXPECT_EQ(count(w, -1), 16 * 16);
}

TEST(World, TerrainLayers) {
  const World w = World::load(kWorlds / "small" / "world.yaml");
  ASSERT_TRUE(w.terrain().height && w.terrain().roughness && w.terrain().holes);
  EXPECT_DOUBLE_EQ(w.terrain().height_scale_m, 0.01);
  EXPECT_DOUBLE_EQ(w.groundHeightAt(5.0, 5.0), 0.0);
  EXPECT_NEAR(w.groundHeightAt(12.6, 5.0), 0.52,
              1e-9);  // ramp, cell centre 12.625: floor(52.5) = 52
  EXPECT_NEAR(w.groundHeightAt(30.0, 5.0), 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(w.groundHeightAt(-5.0, 5.0), 0.0);
  EXPECT_NEAR(w.roughnessAt(25.0, 10.0), 200.0 / 255.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.roughnessAt(5.0, 10.0), 0.0);
  EXPECT_TRUE(w.isHoleAt(25.5, 5.5));
  EXPECT_FALSE(w.isHoleAt(26.1, 5.5));
  EXPECT_FALSE(w.isHoleAt(-1.0, 5.5));
}

TEST(World, WallsAsTheePathOfANav2MapAndNothingOptional) {
  const World w = World::load(kWorlds / "small" / "minimal.yaml");
  EXPECT_EQ(w.geometry().width, 160);
  EXPECT_TRUE(w.aprioriPath().empty());
  EXPECT_TRUE(w.victims().empty());
  EXPECT_TRUE(w.commStations().empty());
  EXPECT_TRUE(w.events().empty());
  EXPECT_FALSE(w.terrain().height || w.terrain().roughness || w.terrain().holes);
  EXPECT_DOUBLE_EQ(w.groundHeightAt(5.0, 5.0), 0.0);
  EXPECT_FALSE(w.isHoleAt(25.5, 5.5));
}

// Every file of tests/data/worlds/bad (listed in expected.tsv with the line and a phrase).
TEST(World, BadWorldsNameFileLineAndProblem) {
  std::ifstream table(kWorlds / "bad" / "expected.tsv");
  ASSERT_TRUE(table) << "missing expected.tsv";
  std::string row;
  int checked = 0;
  while (std::getline(table, row)) {
    if (row.empty()) continue;
    std::istringstream fields(row);
    std::string file, line, phrase;
    std::getline(fields, file, '\t');
    std::getline(fields, line, '\t');
    std::getline(fields, phrase);
    const fs::path yaml = kWorlds / "bad" / file;
    SCOPED_TRACE(file);
    const InputError e = inputError([&] { World::load(yaml); });
    if (std::stoi(line) > 0) {
      EXPECT_EQ(e.file(), yaml.string()) << e.what();
      EXPECT_EQ(e.line(), std::stoi(line)) << e.what();
    }
    EXPECT_TRUE(contains(e.what(), phrase)) << e.what();
    ++checked;
  }
  EXPECT_EQ(checked, 24);
}

TEST(World, TerrainOfAnotherSizeNamesBothSizes) {
  const InputError e = inputError([] { World::load(kWorlds / "bad" / "terrain_mismatch.yaml"); });
  EXPECT_EQ(e.file(), (kWorlds / "small" / "height_small.pgm").lexically_normal().string());
  EXPECT_TRUE(contains(e.what(), "80 x 40")) << e.what();
  EXPECT_TRUE(contains(e.what(), "'walls.pgm' is 160 x 80")) << e.what();
}

// Every shipped world loads, and the a priori map it names loads too.
TEST(World, EveryShippedWorldLoads) {
  for (const auto& entry : fs::directory_iterator(fs::path(CTXSAR_SOURCE_DIR) / "maps")) {
    const fs::path yaml = entry.path() / "world.yaml";
    if (!fs::exists(yaml)) continue;
    SCOPED_TRACE(yaml.string());
    try {
      const World w = World::load(yaml);
      EXPECT_TRUE(w.isFloorAt(w.start().x_m, w.start().y_m));
      if (!w.aprioriPath().empty()) ctxsar::world::AprioriMap::load(w.aprioriPath());
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(World, MissingFileIsAnInputError) {
  const InputError e = inputError([] { World::load(kWorlds / "no_such_world.yaml"); });
  EXPECT_TRUE(contains(e.what(), "does not exist")) << e.what();
}

TEST(World, ConstructorChecksLayerGeometry) {
  const World w = World::load(kWorlds / "small" / "world.yaml");
  ctxsar::sim::Terrain terrain = w.terrain();
  terrain.roughness->geometry.origin_x_m = 1.0;
  EXPECT_THROW(World(w.walls(), terrain, {}, {}, {}, {}), LogicError);
  EXPECT_NO_THROW(World(w.walls(), w.terrain(), {}, {}, {}, {}));
}
