#include <gtest/gtest.h>

#include "support/expect_error.hpp"
#include <unistd.h>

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
const fs::path kDepot = fs::path(CTXSAR_CONFORMANCE_DIR) / "nav2" / "bringup_maps";

using ctxsar::testing::contains;
using ctxsar::testing::inputError;

int count(const World& w, std::int8_t value) {
  int n = 0;
  for (auto v : w.walls().data) n += v == value;
  return n;
}

/// A folder of its own under the test temp dir, removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::path(::testing::TempDir()) /
              ("ctxsar_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return path_ / name;
  }

 private:
  fs::path path_;
};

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

// A world built on nav2's depot map, referenced by a relative path from a YAML written here.
TEST(World, BuiltOnTheNav2DepotMap) {
  const TempDir dir("depot_world");
  const std::string rel = fs::relative(kDepot, dir.path()).string();
  ASSERT_FALSE(fs::path(rel).is_absolute());
  const fs::path by_path =
      dir.write("world.yaml", "walls: " + rel +
                                  "/depot.yaml\n"
                                  "victims:\n  - {pos: [10.0, 7.0], z: 0.5}\n"
                                  "comm_stations:\n  - {pos: [5.0, 5.0], range_m: 20.0}\n"
                                  "start: [5.0, 5.0, 0.0]\n");
  const World w = World::load(by_path);
  EXPECT_EQ(w.geometry().width, 604);
  EXPECT_EQ(w.geometry().height, 307);
  EXPECT_DOUBLE_EQ(w.geometry().resolution_m, 0.05);
  // depot.yaml's free_thresh 0.25 makes its 205 gray free: no outside cell.
  EXPECT_EQ(count(w, 100), 5947);
  EXPECT_EQ(count(w, -1), 0);
  EXPECT_TRUE(w.isWallAt(1.425, 0.125));
  EXPECT_TRUE(w.isFloorAt(5.0, 5.0));

  // The same image with the keys inline and free_thresh 0.196: the 8894 gray-205 pixels are
  // now outside the world.
  const fs::path inline_keys =
      dir.write("inline.yaml", "walls:\n  image: " + rel +
                                   "/depot.pgm\n"
                                   "  resolution: 0.05\n  origin: [0.0, 0.0, 0]\n  negate: 0\n"
                                   "  occupied_thresh: 0.65\n  free_thresh: 0.196\n"
                                   "start: [5.0, 5.0, 0.0]\n");
  const World w2 = World::load(inline_keys);
  EXPECT_EQ(count(w2, -1), 8894);
  EXPECT_EQ(count(w2, 100), 5947);
  EXPECT_TRUE(w2.isOutsideAt(0.025, 0.025));

  // A start in one of those outside cells is rejected.
  const fs::path outside =
      dir.write("outside.yaml", "walls:\n  image: " + rel +
                                    "/depot.pgm\n"
                                    "  resolution: 0.05\n  origin: [0.0, 0.0, 0]\n  negate: 0\n"
                                    "  occupied_thresh: 0.65\n  free_thresh: 0.196\n"
                                    "start: [0.025, 0.025, 0.0]\n");
  const InputError e = inputError([&] { World::load(outside); });
  EXPECT_EQ(e.line(), 8);
  EXPECT_TRUE(contains(e.what(), "outside the world")) << e.what();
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
