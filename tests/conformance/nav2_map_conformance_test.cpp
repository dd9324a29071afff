// The optional conformance stage (label `conformance`): ctxsar's nav2 map loader on the real maps
// that nav2 ships (nav2_bringup's depot, warehouse and tb3_sandbox, with their keepout and speed
// masks), read from CTXSAR_CONFORMANCE_DIR/nav2. Skipped, with the reason, when that folder is
// absent (tests/support/conformance.hpp). The same decoding rules are covered for every clone by
// the project's own fixtures in tests/unit/world/nav2_map_test.cpp.
#include <gtest/gtest.h>

#include "support/conformance.hpp"

#include <ctxsar/world/nav2_map.hpp>
#include <filesystem>
#include <map>

namespace fs = std::filesystem;
using ctxsar::world::loadNav2Map;
using ctxsar::world::loadNav2MapMetadata;
using ctxsar::world::MapMode;
using ctxsar::world::OccupancyGrid;

namespace {

using Nav2MapConformance = ctxsar::testing::ConformanceTest<ctxsar::testing::Nav2Files>;

std::map<int, int> histogram(const OccupancyGrid& g) {
  std::map<int, int> h;
  for (auto v : g.data) ++h[v];
  return h;
}

}  // namespace

// Counts computed independently with python3 from the PGM bytes (occ = 1 - v/255, strict
// thresholds of each YAML).
TEST_F(Nav2MapConformance, DepotLoads) {
  const OccupancyGrid g = loadNav2Map(files() / "bringup_maps" / "depot.yaml");
  EXPECT_EQ(g.geometry.width, 604);
  EXPECT_EQ(g.geometry.height, 307);
  EXPECT_DOUBLE_EQ(g.geometry.resolution_m, 0.05);
  // free_thresh 0.25 makes the 205 gray (occ 0.196) free: depot has no unknown cell.
  EXPECT_EQ(histogram(g), (std::map<int, int>{{0, 179481}, {100, 5947}}));
}

TEST_F(Nav2MapConformance, WarehouseLoads) {
  const OccupancyGrid g = loadNav2Map(files() / "bringup_maps" / "warehouse.yaml");
  EXPECT_EQ(g.geometry.width, 1006);
  EXPECT_EQ(g.geometry.height, 1674);
  EXPECT_DOUBLE_EQ(g.geometry.resolution_m, 0.03);
  EXPECT_DOUBLE_EQ(g.geometry.origin_x_m, -15.1);
  EXPECT_DOUBLE_EQ(g.geometry.origin_y_m, -25.0);
  EXPECT_EQ(histogram(g), (std::map<int, int>{{-1, 230801}, {0, 1422292}, {100, 30951}}));
}

TEST_F(Nav2MapConformance, Tb3SandboxWithoutModeKeyIsTrinary) {
  const fs::path yaml = files() / "bringup_maps" / "tb3_sandbox.yaml";
  EXPECT_EQ(loadNav2MapMetadata(yaml).mode, MapMode::Trinary);
  const OccupancyGrid g = loadNav2Map(yaml);
  EXPECT_EQ(g.geometry.width, 384);
  EXPECT_EQ(g.geometry.height, 384);
  EXPECT_DOUBLE_EQ(g.geometry.origin_x_m, -10.0);
  EXPECT_EQ(histogram(g), (std::map<int, int>{{-1, 138683}, {0, 7903}, {100, 870}}));
}

TEST_F(Nav2MapConformance, KeepoutMasksLoad) {
  EXPECT_EQ(histogram(loadNav2Map(files() / "bringup_maps" / "depot_keepout.yaml")),
            (std::map<int, int>{{0, 154215}, {100, 31213}}));
  EXPECT_EQ(histogram(loadNav2Map(files() / "bringup_maps" / "warehouse_keepout.yaml")),
            (std::map<int, int>{{-1, 229037}, {0, 1388265}, {100, 66742}}));
}

TEST_F(Nav2MapConformance, SpeedMasksDecodeInScaleMode) {
  const fs::path yaml = files() / "bringup_maps" / "depot_speed.yaml";
  EXPECT_EQ(loadNav2MapMetadata(yaml).mode, MapMode::Scale);
  // Thresholds 0 and 1: cell = rint((1 - v/255) * 100): 254 -> 0, 205 -> 20, 191 -> 25, 127 -> 50.
  EXPECT_EQ(histogram(loadNav2Map(yaml)),
            (std::map<int, int>{{0, 123746}, {20, 4228}, {25, 25017}, {50, 28702}, {100, 3735}}));
  EXPECT_EQ(histogram(loadNav2Map(files() / "bringup_maps" / "warehouse_speed.yaml")),
            (std::map<int, int>{{0, 1354817}, {20, 299780}, {100, 29447}}));
}
