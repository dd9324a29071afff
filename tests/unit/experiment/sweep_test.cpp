// The sweep of fixed settings: parsing --param, the settings and their generated rule files
// (loaded by the real rule loader and evaluated), ranking, and a sweep run with the stand-in for
// `ctxsar run` (tests/data/experiment/fake_run.sh).

#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/context/snapshot_json.hpp>
#include <ctxsar/core/error.hpp>
#include <ctxsar/experiment/sweep.hpp>

#include "support/prolog_environment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <sstream>

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;
using ctxsar::testing::PrologEnvironment;

const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new PrologEnvironment);
const fs::path kFake = fs::path(CTXSAR_TEST_DATA_DIR) / "experiment" / "fake_run.sh";
const fs::path kExample = fs::path(CTXSAR_SOURCE_DIR) / "maps" / "example";

/// The line of a generated file's rule (the one `if`).
std::string ruleLine(const std::string& text) {
  const std::size_t at = text.find("\nif true then [");
  return std::to_string(1 + std::count(text.begin(), text.begin() + at + 1, '\n'));
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("ctxsar_sweep_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(SweepParameter, ParsesNameAndValues) {
  const SweepParameter p = parseSweepParameter("max_speed=lowSpeed,mediumSpeed,highSpeed");
  EXPECT_EQ(p.name, "max_speed");
  EXPECT_EQ(p.values, (std::vector<std::string>{"lowSpeed", "mediumSpeed", "highSpeed"}));
  EXPECT_EQ(parseSweepParameter("motion_planner=finePlanner").values.size(), 1u);
  for (const char* bad : {"max_speed", "max_speed=", "=lowSpeed", "max_speed=lowSpeed,",
                          "max_speed=lowSpeed,lowSpeed", "Max=lowSpeed", "max_speed=0.3",
                          "max_speed=low speed", "max_speed=lowSpeed;halt"}) {
    EXPECT_THROW(parseSweepParameter(bad), InputError) << bad;
  }
}

TEST(SweepSettings, EveryCombinationFirstParameterSlowest) {
  const auto s = sweepSettings({parseSweepParameter("max_speed=lowSpeed,highSpeed"),
                                parseSweepParameter("max_jog=lowJog,mediumJog,highJog"),
                                parseSweepParameter("motion_planner=coarsePlanner,finePlanner")});
  ASSERT_EQ(s.size(), 12u);
  EXPECT_EQ(s[0].id, "lowSpeed_lowJog_coarsePlanner");
  EXPECT_EQ(s[1].id, "lowSpeed_lowJog_finePlanner");
  EXPECT_EQ(s[2].id, "lowSpeed_mediumJog_coarsePlanner");
  EXPECT_EQ(s[11].id, "highSpeed_highJog_finePlanner");
  EXPECT_EQ(s[11].assignments[1], (std::pair<std::string, std::string>{"max_jog", "highJog"}));
  EXPECT_THROW(sweepSettings({}), InputError);
  EXPECT_THROW(sweepSettings({parseSweepParameter("max_speed=lowSpeed"),
                              parseSweepParameter("max_speed=highSpeed")}),
               InputError);
}

TEST(SweepRuleFile, LoadsAndFixesTheSweptParametersOnly) {
  const fs::path dir = scratch("rulefile");
  const SweepSetting setting = sweepSettings({parseSweepParameter("max_speed=highSpeed"),
                                              parseSweepParameter("max_jog=lowJog"),
                                              parseSweepParameter("motion_planner=finePlanner")})
                                   .front();
  const fs::path file = dir / (setting.id + ".pl");
  std::ofstream(file) << sweepRuleFile(setting);
  context::Reasoner reasoner(PrologEnvironment::runtime());
  const context::LoadResult loaded = reasoner.load(file);
  ASSERT_TRUE(loaded.ok) << (loaded.diagnostics.empty() ? "" : loaded.diagnostics[0].format());
  EXPECT_TRUE(loaded.diagnostics.empty());
  // The example snapshot is in hard mobility, where context.pl slows down: a fixed setting
  // does not.
  static const context::MapLoader loader = context::cachingMapLoader();
  const auto d =
      reasoner.evaluate(context::loadSnapshotFile(kExample / "snapshot_hard_zone.json", loader));
  EXPECT_EQ(d.symbol("max_speed"), "highSpeed");
  EXPECT_EQ(d.symbol("max_jog"), "lowJog");
  EXPECT_EQ(d.symbol("motion_planner"), "finePlanner");
  EXPECT_EQ(d.ruleOf(*d.find("max_speed")), file.string() + ":" + ruleLine(sweepRuleFile(setting)));
  EXPECT_EQ(d.symbol("mob_weight"), "highMobWeight");  // not swept: the default
  EXPECT_EQ(d.ruleOf(*d.find("vict_weight")), "default");
}

TEST(SweepRuleFile, AValueOutsideTheDomainDoesNotLoad) {
  const fs::path dir = scratch("badvalue");
  const SweepSetting setting = sweepSettings({parseSweepParameter("max_speed=warpSpeed")}).front();
  const fs::path file = dir / "warp.pl";
  std::ofstream(file) << sweepRuleFile(setting);
  context::Reasoner reasoner(PrologEnvironment::runtime());
  const context::LoadResult loaded = reasoner.load(file);
  EXPECT_FALSE(loaded.ok);
  ASSERT_FALSE(loaded.diagnostics.empty());
  EXPECT_NE(loaded.diagnostics[0].format().find("warp.pl:" + ruleLine(sweepRuleFile(setting))),
            std::string::npos)
      << loaded.diagnostics[0].format();
}

RunRecord run(std::uint64_t seed, double area, bool stalled) {
  RunRecord r;
  r.seed = seed;
  r.explored_m2 = {{300, area / 2}, {600, area * 0.8}, {900, area}};
  r.explored_final_m2 = area;
  r.time_to_live_s = stalled ? 400 : 900;
  r.stalled = stalled;
  r.fate = stalled ? "stall_timeout" : "alive";
  r.victims_photographed = 1;
  return r;
}

TEST(RankSweep, ByMeanAreaThenFewerStalls) {
  std::vector<SweepRow> rows(3);
  rows[0].setting.id = "a";
  rows[0].runs = {run(2, 1000, false), run(1, 2000, true)};  // mean 1500, 1 stall
  rows[1].setting.id = "b";
  rows[1].runs = {run(1, 1500, false), run(2, 1500, false)};  // mean 1500, no stall
  rows[2].setting.id = "c";
  rows[2].runs = {run(1, 3000, true), run(2, 3000, true)};
  const SweepResult r = rankSweep(rows);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.rows[0].setting.id, "c");
  EXPECT_EQ(r.rows[1].setting.id, "b");
  EXPECT_EQ(r.rows[2].setting.id, "a");
  EXPECT_EQ(r.sample, "900");
  EXPECT_DOUBLE_EQ(r.rows[2].mean_m2, 1500);
  EXPECT_DOUBLE_EQ(r.rows[2].mad_m2, 500);
  EXPECT_EQ(r.rows[2].stalled, 1u);
  EXPECT_EQ(r.rows[2].runs.front().seed, 1u);  // sorted by seed
  EXPECT_DOUBLE_EQ(r.rows[0].time_to_live_mean_s, 400);
  EXPECT_EQ(r.seeds, (std::vector<std::uint64_t>{1, 2}));
}

SweepOptions fakeOptions(const fs::path& dir) {
  SweepOptions o;
  o.parameters = {parseSweepParameter("max_speed=lowSpeed,highSpeed"),
                  parseSweepParameter("motion_planner=coarsePlanner,finePlanner")};
  o.runs = 2;
  o.jobs = 2;
  fs::create_directories(dir / "world");
  o.world = dir / "world";
  o.duration_s = 300;
  o.hazard_scale = 1.5;
  o.out_dir = dir / "out";
  o.executable = "/bin/sh";
  o.executable_prefix_args = {kFake.string()};
  return o;
}

TEST(Sweep, RunsEverySettingOnTheSameSeedsRanksAndResumes) {
  const fs::path dir = scratch("run");
  const SweepOptions o = [&] {
    SweepOptions with_sim = fakeOptions(dir);
    with_sim.sim_overrides = {{"laser_range_m", 10.0}};
    return with_sim;
  }();
  const Sweep sweep(o);
  std::atomic<bool> stop{false};
  const SweepResult r = sweep.run(stop);
  EXPECT_EQ(r.spawned, 8u);
  EXPECT_TRUE(r.failed.empty());
  ASSERT_EQ(r.rows.size(), 4u);
  for (const SweepRow& row : r.rows) {
    ASSERT_EQ(row.runs.size(), 2u) << row.setting.id;
    EXPECT_EQ(row.runs[0].seed, 1u);
    EXPECT_EQ(row.runs[1].seed, 2u);
  }
  // The stand-in explores 400 m2 more with a rule file that says highSpeed.
  EXPECT_EQ(r.rows[0].setting.id.rfind("highSpeed_", 0), 0u);
  EXPECT_EQ(r.rows[1].setting.id.rfind("highSpeed_", 0), 0u);
  EXPECT_EQ(r.sample, "300");
  for (const char* f : {"sweep.csv", "sweep_runs.csv", "sweep.md", "sweep.json", "best.pl"}) {
    EXPECT_TRUE(fs::exists(o.out_dir / f)) << f;
  }
  EXPECT_EQ(slurp(o.out_dir / "best.pl"), slurp(r.rows[0].rules));
  const std::string csv = slurp(o.out_dir / "sweep.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "rank,setting,max_speed,motion_planner,runs,mean_m2,mad_m2,sd_m2,stalled,fatal,"
            "victims_mean,time_to_live_mean_s,failed");
  EXPECT_NE(csv.find("\n1," + r.rows[0].setting.id + ",highSpeed,"), std::string::npos) << csv;
  const std::string md = slurp(o.out_dir / "sweep.md");
  EXPECT_NE(md.find("--baseline " + (o.out_dir / "best.pl").string()), std::string::npos);
  EXPECT_NE(md.find("--hazard-scale 1.5 --sim laser_range_m=10 --seed 1001"), std::string::npos)
      << md;
  EXPECT_NE(md.find("`laser_range_m=10`"), std::string::npos) << md;
  // Every mission got the hazard scale and the simulator constant.
  const std::string child =
      slurp(o.out_dir / "runs" / "lowSpeed_finePlanner" / "seed-2" / "summary.json");
  EXPECT_NE(child.find("\"hazard_scale\": 1.5"), std::string::npos) << child;
  EXPECT_NE(child.find("\"sim_options\": {\"laser_range_m\": 10}"), std::string::npos) << child;

  // Resume: nothing runs again.
  const SweepResult again = Sweep(o).run(stop);
  EXPECT_EQ(again.spawned, 0u);
  EXPECT_EQ(again.skipped, 8u);
  EXPECT_EQ(again.rows[0].setting.id, r.rows[0].setting.id);

  // Another setting in the same folder is refused.
  SweepOptions other = o;
  other.parameters[0] = parseSweepParameter("max_speed=lowSpeed,mediumSpeed");
  EXPECT_THROW(Sweep(other).run(stop), InputError);
  other = o;
  other.hazard_scale = 1.0;
  EXPECT_THROW(Sweep(other).writeRuleFiles(), InputError);
  other = o;
  other.sim_overrides.clear();
  EXPECT_THROW(Sweep(other).writeRuleFiles(), InputError);
}

TEST(Sweep, RefusesBadOptions) {
  const fs::path dir = scratch("bad");
  SweepOptions o = fakeOptions(dir);
  o.runs = 0;
  EXPECT_THROW(Sweep{o}, InputError);
  o = fakeOptions(dir);
  o.hazard_scale = 0.0;
  EXPECT_THROW(Sweep{o}, InputError);
  o = fakeOptions(dir);
  o.world = dir / "no_such_world";
  EXPECT_THROW(Sweep{o}, InputError);
  o = fakeOptions(dir);
  o.parameters.clear();
  EXPECT_THROW(Sweep{o}, InputError);
}

}  // namespace
}  // namespace ctxsar::experiment
