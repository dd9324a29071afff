#include <gtest/gtest.h>

#include "support/expect_error.hpp"

#include <algorithm>
#include <ctxsar/core/error.hpp>
#include <ctxsar/world/nav2_map.hpp>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using ctxsar::InputError;
using ctxsar::world::loadNav2Map;
using ctxsar::world::loadNav2MapMetadata;
using ctxsar::world::MapMode;
using ctxsar::world::OccupancyGrid;

namespace {

const fs::path kNav2 = fs::path(CTXSAR_CONFORMANCE_DIR) / "nav2";
const fs::path kMaps = fs::path(CTXSAR_TEST_DATA_DIR) / "maps";

std::vector<int> cells(const OccupancyGrid& g) { return {g.data.begin(), g.data.end()}; }

std::map<int, int> histogram(const OccupancyGrid& g) {
  std::map<int, int> h;
  for (auto v : g.data) ++h[v];
  return h;
}

/// Runs f, expects an InputError, and returns it.
using ctxsar::testing::contains;
using ctxsar::testing::inputError;

// nav2_map_server/test/unit/test_map_io.cpp, row-major from the lower-left pixel.
const std::vector<int> kTestMapCells = {0,   0,   0,   0,   0, 0, 0,   0,   0,   0,  //
                                        100, 100, 100, 100, 0, 0, 100, 100, 100, 0,  //
                                        100, 100, 100, 100, 0, 0, 100, 100, 100, 0,  //
                                        100, 0,   0,   0,   0, 0, 0,   0,   0,   0,  //
                                        100, 0,   0,   0,   0, 0, 0,   0,   0,   0,  //
                                        100, 0,   0,   0,   0, 0, 100, 100, 0,   0,  //
                                        100, 0,   0,   0,   0, 0, 100, 100, 0,   0,  //
                                        100, 0,   0,   0,   0, 0, 100, 100, 0,   0,  //
                                        100, 0,   0,   0,   0, 0, 100, 100, 0,   0,  //
                                        100, 0,   0,   0,   0, 0, 0,   0,   0,   0};

}  // namespace

// ---- conformance: nav2's own test map and the maps nav2 ships ----

TEST(Nav2MapConformance, TestMapPngGivesNav2sCells) {
  const fs::path yaml = kNav2 / "map_server_test" / "testmap.yaml";
  const auto meta = loadNav2MapMetadata(yaml);
  EXPECT_EQ(meta.image, (kNav2 / "map_server_test" / "testmap.png").lexically_normal());
  EXPECT_EQ(meta.mode, MapMode::Trinary);
  EXPECT_FALSE(meta.negate);

  const OccupancyGrid g = loadNav2Map(yaml);
  EXPECT_EQ(g.geometry.width, 10);
  EXPECT_EQ(g.geometry.height, 10);
  EXPECT_DOUBLE_EQ(g.geometry.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(g.geometry.origin_x_m, 2.0);
  EXPECT_DOUBLE_EQ(g.geometry.origin_y_m, 3.0);
  EXPECT_DOUBLE_EQ(g.geometry.origin_yaw_rad, 1.0);
  EXPECT_EQ(cells(g), kTestMapCells);
}

TEST(Nav2MapConformance, PgmAndBmpVariantsGiveTheSameCells) {
  for (const char* image : {"testmap.pgm", "testmap.bmp"}) {
    auto meta = loadNav2MapMetadata(kNav2 / "map_server_test" / "testmap.yaml");
    meta.image = kNav2 / "map_server_test" / image;
    const OccupancyGrid g = ctxsar::world::decodeNav2Map(meta);
    EXPECT_EQ(g.geometry.width, 10) << image;
    EXPECT_EQ(g.geometry.height, 10) << image;
    EXPECT_EQ(cells(g), kTestMapCells) << image;
  }
}

TEST(Nav2MapConformance, InvalidImageNamesTheMissingImage) {
  const fs::path yaml = kNav2 / "map_server_test" / "invalid_image.yaml";
  const InputError e = inputError([&] { loadNav2Map(yaml); });
  EXPECT_EQ(e.file(), yaml.string());
  EXPECT_EQ(e.line(), 1);  // the `image:` key
  EXPECT_TRUE(contains(e.what(), "invalid.png")) << e.what();
  EXPECT_TRUE(contains(e.what(), "does not exist")) << e.what();
}

// Counts computed independently with python3 from the PGM bytes (occ = 1 - v/255, strict
// thresholds of each YAML).
TEST(Nav2MapConformance, DepotLoads) {
  const OccupancyGrid g = loadNav2Map(kNav2 / "bringup_maps" / "depot.yaml");
  EXPECT_EQ(g.geometry.width, 604);
  EXPECT_EQ(g.geometry.height, 307);
  EXPECT_DOUBLE_EQ(g.geometry.resolution_m, 0.05);
  // free_thresh 0.25 makes the 205 gray (occ 0.196) free: depot has no unknown cell.
  EXPECT_EQ(histogram(g), (std::map<int, int>{{0, 179481}, {100, 5947}}));
}

TEST(Nav2MapConformance, WarehouseLoads) {
  const OccupancyGrid g = loadNav2Map(kNav2 / "bringup_maps" / "warehouse.yaml");
  EXPECT_EQ(g.geometry.width, 1006);
  EXPECT_EQ(g.geometry.height, 1674);
  EXPECT_DOUBLE_EQ(g.geometry.resolution_m, 0.03);
  EXPECT_DOUBLE_EQ(g.geometry.origin_x_m, -15.1);
  EXPECT_DOUBLE_EQ(g.geometry.origin_y_m, -25.0);
  EXPECT_EQ(histogram(g), (std::map<int, int>{{-1, 230801}, {0, 1422292}, {100, 30951}}));
}

TEST(Nav2MapConformance, Tb3SandboxWithoutModeKeyIsTrinary) {
  const fs::path yaml = kNav2 / "bringup_maps" / "tb3_sandbox.yaml";
  EXPECT_EQ(loadNav2MapMetadata(yaml).mode, MapMode::Trinary);
  const OccupancyGrid g = loadNav2Map(yaml);
  EXPECT_EQ(g.geometry.width, 384);
  EXPECT_EQ(g.geometry.height, 384);
  EXPECT_DOUBLE_EQ(g.geometry.origin_x_m, -10.0);
  EXPECT_EQ(histogram(g), (std::map<int, int>{{-1, 138683}, {0, 7903}, {100, 870}}));
}

TEST(Nav2MapConformance, KeepoutMasksLoad) {
  EXPECT_EQ(histogram(loadNav2Map(kNav2 / "bringup_maps" / "depot_keepout.yaml")),
            (std::map<int, int>{{0, 154215}, {100, 31213}}));
  EXPECT_EQ(histogram(loadNav2Map(kNav2 / "bringup_maps" / "warehouse_keepout.yaml")),
            (std::map<int, int>{{-1, 229037}, {0, 1388265}, {100, 66742}}));
}

TEST(Nav2MapConformance, SpeedMasksDecodeInScaleMode) {
  const fs::path yaml = kNav2 / "bringup_maps" / "depot_speed.yaml";
  EXPECT_EQ(loadNav2MapMetadata(yaml).mode, MapMode::Scale);
  // Thresholds 0 and 1: cell = rint((1 - v/255) * 100): 254 -> 0, 205 -> 20, 191 -> 25, 127 -> 50.
  EXPECT_EQ(histogram(loadNav2Map(yaml)),
            (std::map<int, int>{{0, 123746}, {20, 4228}, {25, 25017}, {50, 28702}, {100, 3735}}));
  EXPECT_EQ(histogram(loadNav2Map(kNav2 / "bringup_maps" / "warehouse_speed.yaml")),
            (std::map<int, int>{{0, 1354817}, {20, 299780}, {100, 29447}}));
}

// ---- decoding rules on small maps ----

TEST(Nav2MapDecoding, RowsAreFlippedSoCellZeroIsTheLowerLeftPixel) {
  const OccupancyGrid g = loadNav2Map(kMaps / "tiny.yaml");
  ASSERT_EQ(g.geometry.width, 4);
  ASSERT_EQ(g.geometry.height, 3);
  EXPECT_EQ(cells(g), (std::vector<int>{100, 0, 0, 0, -1, -1, -1, -1, 100, 100, 100, 100}));
  EXPECT_EQ(g.at({0, 0}), OccupancyGrid::kOccupied);
  EXPECT_EQ(g.at({1, 0}), OccupancyGrid::kFree);
}

TEST(Nav2MapDecoding, ThresholdsAreStrict) {
  // free_thresh 0, occupied_thresh 1: white (occ = 0) and black (occ = 1) are both unknown.
  EXPECT_EQ(cells(loadNav2Map(kMaps / "strict.yaml")), (std::vector<int>{-1, -1, -1}));
}

TEST(Nav2MapDecoding, NegateSwapsBlackAndWhite) {
  // occ = shade: 0 -> free, 254 -> occupied, and 205 (shade 0.80) -> occupied too.
  EXPECT_EQ(cells(loadNav2Map(kMaps / "tiny_negate.yaml")),
            (std::vector<int>{0, 100, 100, 100, 100, 100, 100, 100, 0, 0, 0, 0}));
}

TEST(Nav2MapDecoding, RawKeepsZeroToHundred) {
  EXPECT_EQ(cells(loadNav2Map(kMaps / "raw.yaml")), (std::vector<int>{0, 50, 100, -1, -1}));
}

TEST(Nav2MapDecoding, ScaleInterpolatesBetweenThresholds) {
  // rint((occ - 0.196) / (0.65 - 0.196) * 100) with occ = 1 - v/255.
  EXPECT_EQ(cells(loadNav2Map(kMaps / "scale.yaml")), (std::vector<int>{0, 4, 67, 91, 100}));
}

TEST(Nav2MapDecoding, AlphaIsAveragedInForTrinaryAndUnknownForScale) {
  EXPECT_EQ(cells(loadNav2Map(kMaps / "alpha.yaml")), (std::vector<int>{0, -1, 100, 100}));
  EXPECT_EQ(cells(loadNav2Map(kMaps / "alpha_scale.yaml")), (std::vector<int>{0, -1, -1, 100}));
}

TEST(Nav2MapDecoding, PgmMaxvalIsScaled) {
  EXPECT_EQ(cells(loadNav2Map(kMaps / "maxval1.yaml")), (std::vector<int>{100, 0}));
}

TEST(Nav2MapDecoding, GrayLayerKeepsTheStoredValues) {
  const auto meta = loadNav2MapMetadata(kMaps / "tiny.yaml");
  const OccupancyGrid g = ctxsar::world::decodeNav2Map(meta);
  const auto layer = ctxsar::world::loadGrayLayer(kMaps / "tiny.pgm", g.geometry);
  EXPECT_EQ(std::vector<int>(layer.data.begin(), layer.data.end()),
            (std::vector<int>{0, 254, 254, 254, 205, 205, 205, 205, 0, 0, 0, 0}));
  EXPECT_EQ(layer.geometry, g.geometry);
}

// ---- bad input ----

struct BadMap {
  const char* file;
  int line;                     // expected line, 0 = unknown
  const char* needle;           // expected in the message
  bool error_in_image = false;  // InputError names the image rather than the YAML
};

class Nav2MapBadInput : public ::testing::TestWithParam<BadMap> {};

TEST_P(Nav2MapBadInput, ThrowsInputErrorNamingFileLineAndProblem) {
  const BadMap& bad = GetParam();
  const fs::path yaml = kMaps / bad.file;
  const InputError e = inputError([&] { loadNav2Map(yaml); });
  if (!bad.error_in_image) {
    EXPECT_EQ(e.file(), yaml.string());
    EXPECT_EQ(e.line(), bad.line) << e.what();
  }
  EXPECT_TRUE(contains(e.what(), bad.needle)) << e.what();
}

INSTANTIATE_TEST_SUITE_P(
    Files, Nav2MapBadInput,
    ::testing::Values(BadMap{"missing_resolution.yaml", 1, "missing key 'resolution'"},
                      BadMap{"nan_origin.yaml", 3, "finite"},
                      BadMap{"short_origin.yaml", 3, "3 numbers"},
                      BadMap{"text_resolution.yaml", 2, "must be a number, got 'fine'"},
                      BadMap{"negative_resolution.yaml", 2, "positive"},
                      BadMap{"bad_mode.yaml", 7, "expected trinary, scale or raw"},
                      BadMap{"swapped_thresholds.yaml", 6, "less than 'occupied_thresh'"},
                      BadMap{"syntax_error.yaml", 3, "YAML syntax error"},
                      BadMap{"does_not_exist.yaml", 0, "does not exist"},
                      BadMap{"not_an_image.yaml", 0, "not a readable image", true},
                      // 22 bytes of TGA declaring 4000 x 4000 pixels: refused by its first
                      // bytes, not decoded into 48 MB of zeros
                      BadMap{"huge_tga.yaml", 0, "PGM/PPM, PNG or BMP expected", true},
                      // 100 bytes of BMP declaring 11011 x 4098 pixels with a compression
                      // field of 0xff000000, which stb_image decodes as uncompressed zeros
                      BadMap{"bmp_bad_compression.yaml", 0, "BMP compression 4278190080", true},
                      // 73 bytes of PNG whose IDAT chunk declares 1.4 GB of data
                      BadMap{"png_huge_chunk.yaml", 0,
                             "truncated PNG: chunk 'IDAT' at byte 33 declares 1392508944 bytes",
                             true},
                      BadMap{"png_no_iend.yaml", 0, "ends before its IEND chunk", true},
                      BadMap{"png_cut_idat.yaml", 0, "truncated PNG: chunk 'IDAT' at byte 33",
                             true},
                      BadMap{"truncated.yaml", 0, "truncated PNM", true},
                      BadMap{"ascii.yaml", 0, "P2 is not supported", true},
                      BadMap{"huge.yaml", 0, "30000 x 30000", true}),
    [](const ::testing::TestParamInfo<BadMap>& p) {
      std::string name = p.param.file;
      name = name.substr(0, name.find('.'));
      return name;
    });

TEST(Nav2MapBadInput, ImageErrorsNameTheImage) {
  const InputError e = inputError([&] { loadNav2Map(kMaps / "truncated.yaml"); });
  EXPECT_EQ(e.file(), (kMaps / "truncated.pgm").string());
  EXPECT_TRUE(contains(e.what(), "need 12 bytes")) << e.what();
}

TEST(Nav2MapBadInput, GrayLayerOfAnotherSizeNamesBothSizes) {
  const OccupancyGrid g = loadNav2Map(kMaps / "tiny.yaml");
  const InputError e = inputError(
      [&] { ctxsar::world::loadGrayLayer(kMaps / "small_layer.pgm", g.geometry, "the walls"); });
  EXPECT_TRUE(contains(e.what(), "3 x 2")) << e.what();
  EXPECT_TRUE(contains(e.what(), "the walls is 4 x 3")) << e.what();
}
