#include <gtest/gtest.h>

#include "support/expect_error.hpp"

#include <algorithm>
#include <ctxsar/core/error.hpp>
#include <ctxsar/world/nav2_map.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using ctxsar::InputError;
using ctxsar::world::loadNav2Map;
using ctxsar::world::loadNav2MapMetadata;
using ctxsar::world::MapMode;
using ctxsar::world::OccupancyGrid;

namespace {

const fs::path kMaps = fs::path(CTXSAR_TEST_DATA_DIR) / "maps";
const fs::path kNav2TestMap = kMaps / "nav2_testmap";

std::vector<int> cells(const OccupancyGrid& g) { return {g.data.begin(), g.data.end()}; }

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

// ---- nav2_map_server's own test map (a copy in tests/data/maps/nav2_testmap, NOTICE) ----

TEST(Nav2TestMap, TestMapPngGivesNav2sCells) {
  const fs::path yaml = kNav2TestMap / "testmap.yaml";
  const auto meta = loadNav2MapMetadata(yaml);
  EXPECT_EQ(meta.image, (kNav2TestMap / "testmap.png").lexically_normal());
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

TEST(Nav2TestMap, PgmAndBmpVariantsGiveTheSameCells) {
  for (const char* image : {"testmap.pgm", "testmap.bmp"}) {
    auto meta = loadNav2MapMetadata(kNav2TestMap / "testmap.yaml");
    meta.image = kNav2TestMap / image;
    const OccupancyGrid g = ctxsar::world::decodeNav2Map(meta);
    EXPECT_EQ(g.geometry.width, 10) << image;
    EXPECT_EQ(g.geometry.height, 10) << image;
    EXPECT_EQ(cells(g), kTestMapCells) << image;
  }
}

TEST(Nav2TestMap, InvalidImageNamesTheMissingImage) {
  const fs::path yaml = kNav2TestMap / "invalid_image.yaml";
  const InputError e = inputError([&] { loadNav2Map(yaml); });
  EXPECT_EQ(e.file(), yaml.string());
  EXPECT_EQ(e.line(), 1);  // the `image:` key
  EXPECT_TRUE(contains(e.what(), "invalid.png")) << e.what();
  EXPECT_TRUE(contains(e.what(), "does not exist")) << e.what();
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

TEST(Nav2MapDecoding, AnUncompressedBmpGivesTheSameCellsAsThePgm) {
  // tiny.bmp is tiny.pgm saved as a 24-bit BI_RGB BMP (rows stored bottom-up, padded to 4 bytes).
  const OccupancyGrid bmp = loadNav2Map(kMaps / "tiny_bmp.yaml");
  EXPECT_EQ(bmp.geometry.width, 4);
  EXPECT_EQ(bmp.geometry.height, 3);
  EXPECT_EQ(cells(bmp), cells(loadNav2Map(kMaps / "tiny.yaml")));
}

// Masks as nav2's costmap filters read them (nav2_bringup's depot_keepout.yaml, depot_speed.yaml).
TEST(Nav2MapDecoding, AKeepoutMaskMarksItsBlackCellsOccupied) {
  const OccupancyGrid g = loadNav2Map(kMaps / "keepout_mask.yaml");
  ASSERT_EQ(g.geometry.width, 5);
  ASSERT_EQ(g.geometry.height, 3);
  EXPECT_DOUBLE_EQ(g.geometry.resolution_m, 0.05);
  // free_thresh 0.25 makes the 205 gray (occ 0.196) free: a mask has no unknown cell.
  EXPECT_EQ(cells(g), (std::vector<int>{0, 0, 0, 0, 0,  //
                                        0, 0, 100, 100, 0,  //
                                        0, 0, 100, 100, 0}));
}

TEST(Nav2MapDecoding, ASpeedMaskDecodesInScaleModeToPercentages) {
  const fs::path yaml = kMaps / "speed_mask.yaml";
  EXPECT_EQ(loadNav2MapMetadata(yaml).mode, MapMode::Scale);
  // Thresholds 0 and 1: cell = rint((1 - v/255) * 100); white (occ 0) is not below free_thresh 0
  // and black (occ 1) is not above occupied_thresh 1, so both are scaled too.
  EXPECT_EQ(cells(loadNav2Map(yaml)), (std::vector<int>{0, 0, 20, 50, 50,  //
                                                        0, 20, 25, 50, 100}));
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
