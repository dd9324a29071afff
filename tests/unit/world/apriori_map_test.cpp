#include <gtest/gtest.h>

#include "support/expect_error.hpp"

#include <ctxsar/core/error.hpp>
#include <ctxsar/world/apriori_map.hpp>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using ctxsar::InputError;
using ctxsar::LogicError;
using ctxsar::world::AprioriMap;
using ctxsar::world::GridLayer;
using ctxsar::world::Mobility;
using ctxsar::world::VictimDifficulty;

namespace {

const fs::path kMaps = fs::path(CTXSAR_TEST_DATA_DIR) / "maps";
const fs::path kExample = fs::path(CTXSAR_SOURCE_DIR) / "maps" / "example" / "apriori.yaml";

using ctxsar::testing::contains;
using ctxsar::testing::inputError;

}  // namespace

TEST(AprioriMap, AtomsAreTheRuleLanguagesNames) {
  EXPECT_EQ(toAtom(Mobility::Easy), "easyMobility");
  EXPECT_EQ(toAtom(Mobility::Medium), "mediumMobility");
  EXPECT_EQ(toAtom(Mobility::Hard), "hardMobility");
  EXPECT_EQ(toAtom(Mobility::Unknown), "unknown");
  EXPECT_EQ(toAtom(VictimDifficulty::Easy), "easyIdVictims");
  EXPECT_EQ(toAtom(VictimDifficulty::Medium), "mediumIdVictims");
  EXPECT_EQ(toAtom(VictimDifficulty::Hard), "hardIdVictims");
  EXPECT_EQ(toAtom(VictimDifficulty::Unknown), "unknown");
}

// tiny: 4 x 3 cells of 0.5 m from (1, -2). Mobility by column: easy, medium, hard, unknown.
// Victims by image row (top first): hard; medium; easy easy easy unknown.
TEST(AprioriMap, LoadsLayersWithRowsFlipped) {
  const AprioriMap map = AprioriMap::load(kMaps / "apriori_tiny.yaml");
  EXPECT_EQ(map.geometry().width, 4);
  EXPECT_EQ(map.geometry().height, 3);
  EXPECT_TRUE(map.source().is_absolute());
  EXPECT_EQ(map.source().filename(), "apriori_tiny.yaml");

  EXPECT_EQ(map.mobilityAt(1.25, -1.75), Mobility::Easy);
  EXPECT_EQ(map.mobilityAt(1.75, -0.75), Mobility::Medium);
  EXPECT_EQ(map.mobilityAt(2.25, -1.25), Mobility::Hard);
  EXPECT_EQ(map.mobilityAt(2.75, -1.25), Mobility::Unknown);

  EXPECT_EQ(map.victimsAt(1.25, -1.75), VictimDifficulty::Easy);  // cell (0, 0): bottom image row
  EXPECT_EQ(map.victimsAt(2.75, -1.75), VictimDifficulty::Unknown);  // cell (3, 0)
  EXPECT_EQ(map.victimsAt(2.25, -1.25), VictimDifficulty::Medium);   // cell (2, 1)
  EXPECT_EQ(map.victimsAt(1.25, -0.75), VictimDifficulty::Hard);     // cell (0, 2): top image row

  ASSERT_EQ(map.commPoints().size(), 2u);
  EXPECT_DOUBLE_EQ(map.commPoints()[1].x_m, 2.0);
  EXPECT_DOUBLE_EQ(map.commPoints()[1].y_m, -0.5);
  EXPECT_EQ(map.occupancy().at({0, 0}), ctxsar::world::OccupancyGrid::kOccupied);
}

TEST(AprioriMap, OffTheMapIsUnknown) {
  const AprioriMap map = AprioriMap::load(kMaps / "apriori_tiny.yaml");
  EXPECT_EQ(map.mobilityAt(0.9, -1.75), Mobility::Unknown);
  EXPECT_EQ(map.mobilityAt(1.25, 0.0), Mobility::Unknown);
  EXPECT_EQ(map.victimsAt(1.25, -2.1), VictimDifficulty::Unknown);
  EXPECT_EQ(map.victimsAt(3.0, -1.0), VictimDifficulty::Unknown);
}

TEST(AprioriMap, MissingLayersAreUnknownEverywhere) {
  const AprioriMap map = AprioriMap::load(kMaps / "apriori_no_layers.yaml");
  EXPECT_EQ(map.mobilityAt(1.25, -1.75), Mobility::Unknown);
  EXPECT_EQ(map.victimsAt(1.25, -1.75), VictimDifficulty::Unknown);
  EXPECT_TRUE(map.commPoints().empty());
  EXPECT_EQ(map.mobility().data.size(), 12u);
}

TEST(AprioriMap, LayerOfAnotherSizeNamesBothSizes) {
  const InputError e = inputError([] { AprioriMap::load(kMaps / "apriori_mismatch.yaml"); });
  EXPECT_EQ(e.file(), (kMaps / "small_layer.pgm").string());
  EXPECT_TRUE(contains(e.what(), "3 x 2")) << e.what();
  EXPECT_TRUE(contains(e.what(), "'tiny.pgm' is 4 x 3")) << e.what();
}

TEST(AprioriMap, GrayValueOutsideTheFourLevelsNamesThePixel) {
  const InputError e = inputError([] { AprioriMap::load(kMaps / "apriori_gray50.yaml"); });
  EXPECT_EQ(e.file(), (kMaps / "gray50_victims.pgm").string());
  EXPECT_TRUE(contains(e.what(), "pixel (2, 1)")) << e.what();
  EXPECT_TRUE(contains(e.what(), "gray value 50")) << e.what();
}

TEST(AprioriMap, UnknownKeyIsRejectedWithItsLine) {
  const InputError e = inputError([] { AprioriMap::load(kMaps / "apriori_unknown_key.yaml"); });
  EXPECT_EQ(e.line(), 8);
  EXPECT_TRUE(contains(e.what(), "unknown key 'mobilty'")) << e.what();
}

TEST(AprioriMap, MissingLayerFileNamesTheKeyLine) {
  const InputError e = inputError([] { AprioriMap::load(kMaps / "apriori_missing_layer.yaml"); });
  EXPECT_EQ(e.file(), (kMaps / "apriori_missing_layer.yaml").string());
  EXPECT_EQ(e.line(), 8);
  EXPECT_TRUE(contains(e.what(), "no_such_layer.pgm")) << e.what();
}

TEST(AprioriMap, BadCommPointNamesItsLine) {
  const InputError e = inputError([] { AprioriMap::load(kMaps / "apriori_bad_comm.yaml"); });
  EXPECT_EQ(e.line(), 8);
  EXPECT_TRUE(contains(e.what(), "comm_points[1]")) << e.what();
}

TEST(AprioriMap, NavKeysAreCheckedAsInAnyNav2Map) {
  const InputError e = inputError([] { AprioriMap::load(kMaps / "nan_origin.yaml"); });
  EXPECT_EQ(e.line(), 3);
}

TEST(AprioriMap, ConstructorRejectsLayersOfAnotherGeometry) {
  const AprioriMap map = AprioriMap::load(kMaps / "apriori_tiny.yaml");
  GridLayer<Mobility> mobility = map.mobility();
  mobility.geometry.resolution_m = 0.25;
  EXPECT_THROW(AprioriMap(map.occupancy(), mobility, map.victims(), {}), LogicError);
  GridLayer<VictimDifficulty> victims = map.victims();
  victims.data.pop_back();
  EXPECT_THROW(AprioriMap(map.occupancy(), map.mobility(), victims, {}), LogicError);
  EXPECT_NO_THROW(AprioriMap(map.occupancy(), map.mobility(), map.victims(), {}));
}

// Every shipped a priori map loads (Cartographer's configuration_files_test).
TEST(AprioriMap, EveryShippedMapLoads) {
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(CTXSAR_SOURCE_DIR) / "maps")) {
    const fs::path yaml = entry.path() / "apriori.yaml";
    if (!fs::exists(yaml)) continue;
    SCOPED_TRACE(yaml.string());
    EXPECT_NO_THROW({
      const AprioriMap map = AprioriMap::load(yaml);
      EXPECT_GT(map.geometry().width, 0);
    });
    ++loaded;
  }
  EXPECT_GE(loaded, 1);  // at least maps/example
}

// ---- maps/example: the committed example other tests build on ----

TEST(AprioriMapExample, GeometryAndCommPoints) {
  const AprioriMap map = AprioriMap::load(kExample);
  EXPECT_EQ(map.geometry().width, 80);
  EXPECT_EQ(map.geometry().height, 40);
  EXPECT_DOUBLE_EQ(map.geometry().resolution_m, 0.5);
  EXPECT_DOUBLE_EQ(map.geometry().origin_x_m, 0.0);
  EXPECT_DOUBLE_EQ(map.geometry().origin_y_m, 0.0);
  ASSERT_EQ(map.commPoints().size(), 2u);
  EXPECT_DOUBLE_EQ(map.commPoints()[0].x_m, 2.0);
  EXPECT_DOUBLE_EQ(map.commPoints()[0].y_m, 2.0);
  EXPECT_DOUBLE_EQ(map.commPoints()[1].x_m, 35.0);
  EXPECT_DOUBLE_EQ(map.commPoints()[1].y_m, 18.0);
}

TEST(AprioriMapExample, OneCellWallBorderAroundFreeSpace) {
  const AprioriMap map = AprioriMap::load(kExample);
  const auto& occ = map.occupancy();
  for (int iy = 0; iy < 40; ++iy) {
    for (int ix = 0; ix < 80; ++ix) {
      const bool border = ix == 0 || iy == 0 || ix == 79 || iy == 39;
      ASSERT_EQ(occ.at({ix, iy}), border ? 100 : 0) << ix << "," << iy;
    }
  }
}

TEST(AprioriMapExample, ZonesAtTheirCentres) {
  const AprioriMap map = AprioriMap::load(kExample);
  const double xs[3] = {5.0, 15.0, 25.0};
  const Mobility mob[3] = {Mobility::Easy, Mobility::Medium, Mobility::Hard};
  const double ys[3] = {3.5, 10.5, 17.0};
  const VictimDifficulty vic[3] = {VictimDifficulty::Easy, VictimDifficulty::Medium,
                                   VictimDifficulty::Hard};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(map.mobilityAt(xs[i], ys[j]), mob[i]) << xs[i] << "," << ys[j];
      EXPECT_EQ(map.victimsAt(xs[i], ys[j]), vic[j]) << xs[i] << "," << ys[j];
    }
  }
  // Zone edges: x = 10 is medium, y = 7 is medium, y = 14 is hard.
  EXPECT_EQ(map.mobilityAt(9.99, 5.0), Mobility::Easy);
  EXPECT_EQ(map.mobilityAt(10.0, 5.0), Mobility::Medium);
  EXPECT_EQ(map.victimsAt(5.0, 6.99), VictimDifficulty::Easy);
  EXPECT_EQ(map.victimsAt(5.0, 7.0), VictimDifficulty::Medium);
  EXPECT_EQ(map.victimsAt(5.0, 14.0), VictimDifficulty::Hard);
}

TEST(AprioriMapExample, UnknownBandAndOffTheMap) {
  const AprioriMap map = AprioriMap::load(kExample);
  for (double y : {3.5, 10.5, 17.0}) {
    EXPECT_EQ(map.mobilityAt(35.0, y), Mobility::Unknown);
    EXPECT_EQ(map.victimsAt(35.0, y), VictimDifficulty::Unknown);
  }
  EXPECT_EQ(map.mobilityAt(30.0, 5.0), Mobility::Unknown);
  EXPECT_EQ(map.mobilityAt(29.99, 5.0), Mobility::Hard);
  EXPECT_EQ(map.mobilityAt(-1.0, 5.0), Mobility::Unknown);
  EXPECT_EQ(map.victimsAt(5.0, 20.5), VictimDifficulty::Unknown);
  EXPECT_EQ(map.mobilityAt(40.0, 10.0), Mobility::Unknown);
  EXPECT_EQ(map.victimsAt(5.0, -0.01), VictimDifficulty::Unknown);
}
