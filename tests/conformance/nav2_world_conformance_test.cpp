// The optional conformance stage (label `conformance`): a simulator world whose walls are nav2's
// depot map (nav2_bringup), referenced by a relative path and inline, read from
// CTXSAR_CONFORMANCE_DIR/nav2. Skipped, with the reason, when that folder is absent.
#include <gtest/gtest.h>

#include "support/conformance.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

#include <cstdint>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/world.hpp>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using ctxsar::InputError;
using ctxsar::sim::World;
using ctxsar::testing::contains;
using ctxsar::testing::inputError;
using ctxsar::testing::TempDir;

namespace {

using Nav2WorldConformance = ctxsar::testing::ConformanceTest<ctxsar::testing::Nav2Files>;

int count(const World& w, std::int8_t value) {
  int n = 0;
  for (auto v : w.walls().data) n += v == value;
  return n;
}

}  // namespace

// A world built on nav2's depot map, referenced by a relative path from a YAML written here.
TEST_F(Nav2WorldConformance, BuiltOnTheNav2DepotMap) {
  const TempDir dir("depot_world");
  const std::string rel = fs::relative(files() / "bringup_maps", dir.path()).string();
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
