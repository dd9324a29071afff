#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/world.hpp>
#include <ctxsar/sim/world_generator.hpp>
#include <ctxsar/world/apriori_map.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using ctxsar::sim::GeneratedWorld;
using ctxsar::sim::Terrain;
using ctxsar::sim::World;
using ctxsar::sim::WorldGenerator;
using ctxsar::sim::WorldGeneratorOptions;
using ctxsar::world::AprioriMap;
using ctxsar::world::Cell;
using ctxsar::world::Mobility;
using ctxsar::world::VictimDifficulty;

namespace {

const fs::path kDefaultWorld = fs::path(CTXSAR_SOURCE_DIR) / "maps" / "german_open_2008";
/// The seed maps/german_open_2008/ was generated with (its README and docs/worlds.md).
constexpr std::uint64_t kDefaultSeed = 2008;
const std::vector<std::string> kFiles = {"world.yaml",    "walls.pgm",    "height.pgm",
                                         "roughness.pgm", "holes.pgm",    "apriori.yaml",
                                         "occupancy.pgm", "mobility.pgm", "victims.pgm"};

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::path(::testing::TempDir()) /
              ("ctxsar_gen_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  EXPECT_TRUE(in) << file;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool isHole(const World& w, Cell c) {
  return w.terrain().holes && w.terrain().holes->at(c) < Terrain::kHoleBelow;
}

class DefaultWorld : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new World(World::load(kDefaultWorld / "world.yaml"));
    apriori_ = new AprioriMap(AprioriMap::load(world_->aprioriPath()));
  }
  static void TearDownTestSuite() {
    delete apriori_;
    delete world_;
  }
  static World* world_;
  static AprioriMap* apriori_;
};
World* DefaultWorld::world_ = nullptr;
AprioriMap* DefaultWorld::apriori_ = nullptr;

TEST_F(DefaultWorld, LoadsWithBothLoadersInOneFrame) {
  const World& w = *world_;
  EXPECT_EQ(w.aprioriPath(), fs::absolute(kDefaultWorld / "apriori.yaml").lexically_normal());
  EXPECT_DOUBLE_EQ(w.geometry().resolution_m, 0.2);
  EXPECT_EQ(w.geometry().width, 1000);
  EXPECT_EQ(w.geometry().height, 1000);
  ASSERT_TRUE(w.terrain().height && w.terrain().roughness && w.terrain().holes);
  // The a priori map covers the same square metres from the same origin.
  const auto& a = apriori_->geometry();
  EXPECT_DOUBLE_EQ(a.origin_x_m, w.geometry().origin_x_m);
  EXPECT_DOUBLE_EQ(a.origin_y_m, w.geometry().origin_y_m);
  EXPECT_DOUBLE_EQ(a.width * a.resolution_m, w.geometry().width * w.geometry().resolution_m);
  EXPECT_GT(a.resolution_m, w.geometry().resolution_m);  // coarse
  EXPECT_TRUE(w.isFloorAt(w.start().x_m, w.start().y_m));
  EXPECT_FALSE(w.isHoleAt(w.start().x_m, w.start().y_m));
}

TEST_F(DefaultWorld, ReachableAreaIsRoboCupRescueScale) {
  // Independent flood fill: 4-connected floor, non-hole cells from the start cell.
  const World& w = *world_;
  const auto& g = w.geometry();
  std::vector<char> seen(static_cast<std::size_t>(g.width) * g.height, 0);
  const auto start = g.cellAt(w.start().x_m, w.start().y_m);
  ASSERT_TRUE(start);
  std::vector<Cell> todo{*start};
  seen[g.index(*start)] = 1;
  std::size_t cells = 0;
  while (!todo.empty()) {
    const Cell c = todo.back();
    todo.pop_back();
    ++cells;
    for (const Cell m :
         {Cell{c.ix + 1, c.iy}, Cell{c.ix - 1, c.iy}, Cell{c.ix, c.iy + 1}, Cell{c.ix, c.iy - 1}}) {
      if (!g.contains(m) || seen[g.index(m)] || !w.isFloor(m) || isHole(w, m)) continue;
      seen[g.index(m)] = 1;
      todo.push_back(m);
    }
  }
  const double area = cells * g.resolution_m * g.resolution_m;
  EXPECT_GE(area, 25000.0);
  EXPECT_DOUBLE_EQ(area, WorldGenerator::reachableArea_m2(w));
  // Every victim and radio station is reachable.
  for (const auto& v : w.victims()) {
    const auto c = g.cellAt(v.x_m, v.y_m);
    ASSERT_TRUE(c);
    EXPECT_TRUE(seen[g.index(*c)]) << "victim " << v.id;
  }
  for (const auto& s : w.commStations()) {
    const auto c = g.cellAt(s.x_m, s.y_m);
    ASSERT_TRUE(c);
    EXPECT_TRUE(seen[g.index(*c)]) << "station at " << s.x_m << ", " << s.y_m;
  }
}

TEST_F(DefaultWorld, HasVictimsStationsAndEvents) {
  const World& w = *world_;
  EXPECT_GE(w.victims().size(), 15u);
  EXPECT_LE(w.victims().size(), 25u);
  int occluded = 0, elevated = 0;
  for (const auto& v : w.victims()) {
    occluded += v.occlusion > 0.5;
    elevated += v.z_m > 0.5;
  }
  EXPECT_GE(occluded, 3);
  EXPECT_GE(elevated, 3);
  EXPECT_GE(w.commStations().size(), 2u);
  EXPECT_EQ(apriori_->commPoints().size(), w.commStations().size());
  ASSERT_GE(w.events().size(), 1u);
  for (const auto& e : w.events()) {
    EXPECT_GT(e.at_s, 0.0);
    // The obstacle falls across a passage: most of its segment lies on floor, and it ends on
    // walls (or just beside them) so that nothing gets past it.
    const double len = std::hypot(e.x1_m - e.x0_m, e.y1_m - e.y0_m);
    int floor = 0, samples = 0;
    for (double s = 0; s <= len; s += 0.05, ++samples)
      floor +=
          w.isFloorAt(e.x0_m + (e.x1_m - e.x0_m) * s / len, e.y0_m + (e.y1_m - e.y0_m) * s / len);
    EXPECT_GE(floor * 0.05, 1.0) << "event at " << e.at_s << " s crosses little floor";
    EXPECT_GT(floor, samples / 2);
    EXPECT_TRUE(w.isWallAt(e.x0_m, e.y0_m) || w.isWallAt(e.x1_m, e.y1_m))
        << "event at " << e.at_s << " s does not reach a wall";
  }
}

TEST_F(DefaultWorld, TerrainHasRubbleHolesRampsAndStairs) {
  const World& w = *world_;
  const auto& g = w.geometry();
  const auto& t = w.terrain();
  std::size_t rubble = 0, holes = 0, small_slope = 0, big_slope = 0, steps = 0;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const Cell c{ix, iy};
      if (!w.isFloor(c)) continue;
      rubble += t.roughness->at(c) >= 200;
      holes += isHole(w, c);
      if (ix + 1 < g.width && w.isFloor({ix + 1, iy})) {
        const int d = std::abs(t.height->at({ix + 1, iy}) - t.height->at(c));
        small_slope += d == 3;  // 3 cm per 0.2 m: slope 0.15
        big_slope += d == 8;    // 8 cm per 0.2 m: slope 0.4
        steps += d == 15;       // a 15 cm stair riser
      }
    }
  EXPECT_GT(rubble * 0.04, 500.0);  // m² of dense rubble
  EXPECT_GT(holes, 100u);
  EXPECT_GT(small_slope + big_slope + steps, 0u);
  // Ramps run along x or y; at least one of each kind exists in one direction or the other.
  std::size_t vsmall = 0, vbig = 0, vsteps = 0;
  for (int iy = 0; iy + 1 < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix)
      if (w.isFloor({ix, iy}) && w.isFloor({ix, iy + 1})) {
        const int d = std::abs(t.height->at({ix, iy + 1}) - t.height->at({ix, iy}));
        vsmall += d == 3;
        vbig += d == 8;
        vsteps += d == 15;
      }
  EXPECT_GT(small_slope + vsmall, 20u);
  EXPECT_GT(big_slope + vbig, 20u);
  EXPECT_GT(steps + vsteps, 20u);
}

TEST_F(DefaultWorld, AprioriZonesAreCorrelatedWithTheTruthButNotEqual) {
  const World& w = *world_;
  const double block = 2.0;
  const double side = w.geometry().width * w.geometry().resolution_m;
  int known = 0, mob_agree = 0, vic_agree = 0, hole_zones = 0, hole_hard = 0;
  for (double y = 0; y + block <= side + 1e-9; y += block)
    for (double x = 0; x + block <= side + 1e-9; x += block) {
      const Mobility truth = WorldGenerator::trueMobility(w, x, y, block);
      const VictimDifficulty vtruth = WorldGenerator::trueVictimDifficulty(w, x, y, block);
      if (truth == Mobility::Unknown) continue;
      ++known;
      const Mobility said = apriori_->mobilityAt(x + block / 2, y + block / 2);
      mob_agree += said == truth;
      vic_agree += apriori_->victimsAt(x + block / 2, y + block / 2) == vtruth;
      // Independently of the generator's rule: a zone with a hole in it is hard.
      bool hole = false;
      for (double py = y + 0.1; py < y + block; py += 0.2)
        for (double px = x + 0.1; px < x + block; px += 0.2) hole |= w.isHoleAt(px, py);
      if (hole) {
        ++hole_zones;
        hole_hard += said == Mobility::Hard;
      }
    }
  ASSERT_GT(known, 5000);
  const double mob = static_cast<double>(mob_agree) / known;
  const double vic = static_cast<double>(vic_agree) / known;
  EXPECT_GE(mob, 0.70);
  EXPECT_LE(mob, 0.95);
  EXPECT_GE(vic, 0.70);
  EXPECT_LE(vic, 0.95);
  ASSERT_GT(hole_zones, 20);
  const double hard = static_cast<double>(hole_hard) / hole_zones;
  EXPECT_GE(hard, 0.6);
  EXPECT_LE(hard, 0.98);
  // All three levels are used.
  int levels[4] = {0, 0, 0, 0};
  for (const Mobility m : apriori_->mobility().data) ++levels[static_cast<int>(m)];
  EXPECT_GT(levels[0], 0);
  EXPECT_GT(levels[1], 0);
  EXPECT_GT(levels[2], 0);
}

TEST(WorldGenerator, CommittedDefaultWorldIsReproducedFromItsSeed) {
  WorldGeneratorOptions o;
  o.seed = kDefaultSeed;
  TempDir dir("committed");
  WorldGenerator::write(WorldGenerator(o).generate(), dir.path());
  for (const auto& f : kFiles)
    EXPECT_TRUE(bytes(dir.path() / f) == bytes(kDefaultWorld / f))
        << f << " differs from the committed maps/german_open_2008/" << f
        << ": regenerate with the command in docs/worlds.md";
}

TEST(WorldGenerator, SameSeedSameBytesOtherSeedOtherWorld) {
  WorldGeneratorOptions o;
  o.seed = 77;
  o.size_m = 100.0;
  TempDir a("a"), b("b"), c("c");
  WorldGenerator::write(WorldGenerator(o).generate(), a.path());
  WorldGenerator::write(WorldGenerator(o).generate(), b.path());
  o.seed = 78;
  WorldGenerator::write(WorldGenerator(o).generate(), c.path());
  for (const auto& f : kFiles) EXPECT_TRUE(bytes(a.path() / f) == bytes(b.path() / f)) << f;
  EXPECT_FALSE(bytes(a.path() / "walls.pgm") == bytes(c.path() / "walls.pgm"));
  EXPECT_FALSE(bytes(a.path() / "world.yaml") == bytes(c.path() / "world.yaml"));
  // What was written is what was generated.
  const World w = World::load(a.path() / "world.yaml");
  o.seed = 77;
  const GeneratedWorld g = WorldGenerator(o).generate();
  EXPECT_EQ(w.walls().data, g.world.walls().data);
  EXPECT_EQ(w.terrain().height->data, g.world.terrain().height->data);
  ASSERT_EQ(w.victims().size(), g.world.victims().size());
  for (std::size_t k = 0; k < w.victims().size(); ++k) {
    EXPECT_DOUBLE_EQ(w.victims()[k].x_m, g.world.victims()[k].x_m);
    EXPECT_DOUBLE_EQ(w.victims()[k].occlusion, g.world.victims()[k].occlusion);
  }
  const AprioriMap m = AprioriMap::load(a.path() / "apriori.yaml");
  EXPECT_EQ(m.mobility().data, g.apriori.mobility().data);
  EXPECT_EQ(m.victims().data, g.apriori.victims().data);
  EXPECT_EQ(m.occupancy().data, g.apriori.occupancy().data);
}

TEST(WorldGenerator, FlipFractionControlsAgreement) {
  WorldGeneratorOptions o;
  o.size_m = 100.0;
  o.apriori_flip_fraction = 0.0;
  const GeneratedWorld exact = WorldGenerator(o).generate();
  int known = 0, agree = 0;
  for (double y = 0; y < 100.0; y += 2.0)
    for (double x = 0; x < 100.0; x += 2.0) {
      const Mobility truth = WorldGenerator::trueMobility(exact.world, x, y, 2.0);
      if (truth == Mobility::Unknown) continue;
      ++known;
      agree += exact.apriori.mobilityAt(x + 1.0, y + 1.0) == truth;
    }
  EXPECT_GT(known, 0);
  EXPECT_EQ(agree, known);
}

TEST(WorldGenerator, FlipFractionChangesOnlyTheAprioriZonesAndIsDeterministic) {
  // The sensitivity study's a priori accuracy: the same seed at another flip fraction is the same
  // world (the flips are the generator's last draws) with another a priori map.
  auto generate = [](double flip, std::uint64_t seed) {
    WorldGeneratorOptions o;
    o.size_m = 100.0;
    o.seed = seed;
    o.apriori_flip_fraction = flip;
    return WorldGenerator(o).generate();
  };
  auto agreement = [](const GeneratedWorld& g) {
    int known = 0, agree = 0;
    for (double y = 0; y < 100.0; y += 2.0)
      for (double x = 0; x < 100.0; x += 2.0) {
        const Mobility m = WorldGenerator::trueMobility(g.world, x, y, 2.0);
        const VictimDifficulty v = WorldGenerator::trueVictimDifficulty(g.world, x, y, 2.0);
        if (m == Mobility::Unknown) continue;
        known += 2;
        agree += (g.apriori.mobilityAt(x + 1.0, y + 1.0) == m) +
                 (g.apriori.victimsAt(x + 1.0, y + 1.0) == v);
      }
    return static_cast<double>(agree) / known;
  };
  const GeneratedWorld exact = generate(0.0, 5), usual = generate(0.15, 5),
                       noisy = generate(0.45, 5), again = generate(0.45, 5),
                       other_seed = generate(0.45, 6);
  for (const GeneratedWorld* g : {&usual, &noisy}) {
    EXPECT_EQ(g->world.walls().data, exact.world.walls().data);
    EXPECT_EQ(g->world.terrain().roughness->data, exact.world.terrain().roughness->data);
    EXPECT_EQ(g->world.terrain().holes->data, exact.world.terrain().holes->data);
    ASSERT_EQ(g->world.victims().size(), exact.world.victims().size());
    EXPECT_EQ(g->apriori.occupancy().data, exact.apriori.occupancy().data);
  }
  EXPECT_DOUBLE_EQ(agreement(exact), 1.0);
  EXPECT_NEAR(agreement(usual), 0.85, 0.04);
  EXPECT_NEAR(agreement(noisy), 0.55, 0.05);
  EXPECT_NE(noisy.apriori.mobility().data, usual.apriori.mobility().data);
  EXPECT_EQ(noisy.apriori.mobility().data, again.apriori.mobility().data);
  EXPECT_EQ(noisy.apriori.victims().data, again.apriori.victims().data);
  EXPECT_NE(noisy.apriori.mobility().data, other_seed.apriori.mobility().data);
}

TEST(WorldGenerator, RejectsBadOptions) {
  auto bad = [](auto edit) {
    WorldGeneratorOptions o;
    edit(o);
    EXPECT_THROW(WorldGenerator{o}, ctxsar::LogicError);
  };
  bad([](WorldGeneratorOptions& o) { o.resolution_m = 0.0; });
  bad([](WorldGeneratorOptions& o) { o.size_m = 10.0; });
  bad([](WorldGeneratorOptions& o) { o.min_victims = 30; });
  bad([](WorldGeneratorOptions& o) { o.apriori_flip_fraction = 1.5; });
  bad([](WorldGeneratorOptions& o) { o.apriori_block_m = 1.5; });
  bad([](WorldGeneratorOptions& o) { o.size_m = 1e6; });
}

TEST(WorldGenerator, WriteFailsClearlyWhenTheFolderCannotBeMade) {
  TempDir dir("file");
  { std::ofstream(dir.path()) << "not a folder"; }
  WorldGeneratorOptions o;
  o.size_m = 60.0;
  const GeneratedWorld g = WorldGenerator(o).generate();
  try {
    WorldGenerator::write(g, dir.path() / "sub");
    FAIL() << "expected a RuntimeError";
  } catch (const ctxsar::RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.path().string()), std::string::npos) << e.what();
  }
}

}  // namespace
