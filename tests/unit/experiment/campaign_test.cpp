// The experiment runner with a stand-in for `ctxsar run` (tests/data/experiment/fake_run.sh, run
// by /bin/sh): shard selection, resume without re-running, failed children, a stop request,
// merging shards. The real binary is exercised by tests/cli/experiment_campaign.cmake.

#include <ctxsar/core/error.hpp>
#include <ctxsar/experiment/campaign.hpp>
#include <ctxsar/experiment/robustness.hpp>
#include <ctxsar/sim/sim_options_text.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <map>
#include <set>

namespace ctxsar::experiment {
namespace {

namespace fs = std::filesystem;

const fs::path kFake = fs::path(CTXSAR_TEST_DATA_DIR) / "experiment" / "fake_run.sh";

class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("ctxsar_campaign_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "world");
    for (const char* name :
         {"context.pl", "free.pl", "fail.pl", "segv.pl", "slow.pl", "nosummary.pl"}) {
      std::ofstream(dir_ / name) << "% test\n";
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  CampaignOptions options(std::size_t runs, const char* free_rules = "free.pl") const {
    CampaignOptions o;
    o.runs = runs;
    o.jobs = 2;
    o.world = dir_ / "world";
    o.rules_context = dir_ / "context.pl";
    o.rules_free = dir_ / free_rules;
    o.duration_s = 300;
    o.out_dir = dir_ / "out";
    o.executable = "/bin/sh";
    o.executable_prefix_args = {kFake.string()};
    return o;
  }

  fs::path dir_;
};

TEST(Shard, KeepsEachSeedPairTogetherAndCoversEveryPairOnce) {
  for (std::size_t n : {1u, 2u, 3u, 7u}) {
    for (std::size_t i = 1; i <= 20; ++i) {
      std::size_t owners = 0;
      for (std::size_t s = 1; s <= n; ++s) owners += inShard(i, s, n) ? 1 : 0;
      EXPECT_EQ(owners, 1u) << "pair " << i << " of " << n << " shards";
    }
  }
  EXPECT_TRUE(inShard(1, 1, 3));
  EXPECT_TRUE(inShard(4, 1, 3));
  EXPECT_TRUE(inShard(2, 2, 3));
  EXPECT_FALSE(inShard(2, 1, 3));
}

TEST(Shard, ParsesIOverN) {
  EXPECT_EQ(parseShard("2/8"), (std::pair<std::size_t, std::size_t>{2, 8}));
  EXPECT_EQ(parseShard("1/1"), (std::pair<std::size_t, std::size_t>{1, 1}));
  for (const char* bad : {"0/2", "3/2", "2", "2/", "/2", "a/b", "-1/2", "1/2x", ""}) {
    EXPECT_THROW(parseShard(bad), InputError) << bad;
  }
}

TEST_F(CampaignTest, PlanOfAShardHoldsBothSystemsOfItsSeeds) {
  CampaignOptions o = options(5);
  o.first_seed = 10;
  o.shard_index = 2;
  o.shard_count = 2;
  const std::vector<PlannedRun> plan = planRuns(o);
  ASSERT_EQ(plan.size(), 4u);  // pairs 2 and 4: seeds 11 and 13
  EXPECT_EQ(plan[0].seed, 11u);
  EXPECT_EQ(plan[0].system, kContext);
  EXPECT_EQ(plan[1].seed, 11u);
  EXPECT_EQ(plan[1].system, kContextFree);
  EXPECT_EQ(plan[1].rules, dir_ / "free.pl");
  EXPECT_EQ(plan[3].seed, 13u);
  EXPECT_EQ(plan[3].dir, dir_ / "out" / "runs" / "context_free" / "seed-13");
}

// --worlds generated: pair i on the world of seed S0 + (i - 1) / K, shared by every system of the
// pair (the baseline's too); the world folders live in OUT/worlds/.
TEST_F(CampaignTest, GeneratedWorldsGiveEachGroupOfKPairsAWorldOfItsOwn) {
  CampaignOptions o = options(5);
  o.first_seed = 10;
  o.generated_worlds = true;
  o.pairs_per_world = 2;
  o.rules_baseline = dir_ / "free.pl";
  const std::vector<PlannedRun> plan = planRuns(o);
  ASSERT_EQ(plan.size(), 15u);  // 5 pairs x 3 systems
  const std::uint64_t expected_world[] = {10, 10, 11, 11, 12};
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const std::size_t pair = k / 3;
    EXPECT_EQ(plan[k].seed, 10 + pair);
    ASSERT_TRUE(plan[k].world_seed);
    EXPECT_EQ(*plan[k].world_seed, expected_world[pair]);
    EXPECT_EQ(plan[k].world, generatedWorldDir(o.out_dir, expected_world[pair]));
  }
  EXPECT_EQ(plan[2].system, kBaseline);
  EXPECT_EQ(generatedWorldDir(o.out_dir, 11), o.out_dir / "worlds" / "world-11");
  // Without --worlds generated, K must stay 1, and the world is the one given.
  CampaignOptions plain = options(2);
  EXPECT_FALSE(planRuns(plain).front().world_seed);
  EXPECT_EQ(planRuns(plain).front().world, plain.world);
  plain.pairs_per_world = 2;
  EXPECT_THROW(Campaign{plain}, InputError);
  o.pairs_per_world = 0;
  EXPECT_THROW(Campaign{o}, InputError);
}

// A generated world is written once (a resume reuses it) and completely: a folder left without
// world.yaml by a killed run is replaced.
TEST_F(CampaignTest, AGeneratedWorldIsWrittenOnceAndWhole) {
  const fs::path dir = generatedWorldDir(dir_ / "out", 7);
  fs::create_directories(dir);
  std::ofstream(dir / "walls.pgm") << "half-written";
  ensureGeneratedWorld(dir, 7);
  ASSERT_TRUE(fs::exists(dir / "world.yaml"));
  EXPECT_GT(fs::file_size(dir / "walls.pgm"), 1000u);
  const auto written = fs::last_write_time(dir / "world.yaml");
  ensureGeneratedWorld(dir, 7);
  EXPECT_EQ(fs::last_write_time(dir / "world.yaml"), written);
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(CampaignTest, BadOptionsAreInputErrors) {
  CampaignOptions o = options(2);
  o.runs = 0;
  EXPECT_THROW(Campaign{o}, InputError);
  o = options(2);
  o.world = dir_ / "no_world";
  EXPECT_THROW(Campaign{o}, InputError);
  o = options(2, "missing.pl");
  EXPECT_THROW(Campaign{o}, InputError);
  o = options(2);
  o.shard_index = 3;
  o.shard_count = 2;
  EXPECT_THROW(Campaign{o}, InputError);
}

TEST_F(CampaignTest, RunsEveryMissionOnceAndResumeSkipsFinishedRuns) {
  Campaign c(options(3));
  const std::atomic<bool> stop{false};
  std::size_t max_running = 0;
  const CampaignResult first = c.run(stop, [&](const Progress& p) {
    max_running = std::max(max_running, p.running);
    EXPECT_EQ(p.total, 6u);
  });
  EXPECT_EQ(first.spawned, 6u);
  EXPECT_EQ(first.skipped, 0u);
  EXPECT_FALSE(first.interrupted);
  EXPECT_LE(max_running, 2u);
  ASSERT_EQ(first.data.context.size(), 3u);
  ASSERT_EQ(first.data.context_free.size(), 3u);
  EXPECT_TRUE(first.data.failed.empty());
  EXPECT_EQ(first.data.settings.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(first.data.context[1].seed, 2u);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "runs" / "context" / "seed-2" / "stderr.log"));

  // Mark one finished summary: a resume must not touch it.
  const fs::path marked = dir_ / "out" / "runs" / "context_free" / "seed-2" / "summary.json";
  const auto stamp = fs::last_write_time(marked) - std::chrono::hours(1);
  fs::last_write_time(marked, stamp);
  // An unfinished folder (no summary.json) is run again.
  fs::remove(dir_ / "out" / "runs" / "context" / "seed-3" / "summary.json");

  Campaign again(options(3));
  const CampaignResult second = again.run(stop);
  EXPECT_EQ(second.spawned, 1u);
  EXPECT_EQ(second.skipped, 5u);
  EXPECT_EQ(fs::last_write_time(marked), stamp);
  EXPECT_EQ(second.data.context.size() + second.data.context_free.size(), 6u);
}

TEST_F(CampaignTest, ResumeWithOtherSettingsIsRefused) {
  const std::atomic<bool> stop{false};
  Campaign(options(1)).run(stop);
  CampaignOptions o = options(1);
  o.duration_s = 600;
  try {
    Campaign(o).run(stop);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duration_s"), std::string::npos) << e.what();
  }
}

TEST_F(CampaignTest, HazardScaleReachesEveryMissionAndGuardsTheFolder) {
  const std::atomic<bool> stop{false};
  CampaignOptions o = options(1);
  o.hazard_scale = 0.5;
  const CampaignResult r = Campaign(o).run(stop);
  EXPECT_EQ(r.data.settings.hazard_scale, 0.5);
  std::ifstream in(dir_ / "out" / "runs" / "context_free" / "seed-1" / "summary.json");
  const std::string child((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(child.find("\"hazard_scale\": 0.5"), std::string::npos) << child;
  EXPECT_EQ(summaryJson(r.data)["settings"]["hazard_scale"], 0.5);
  o.hazard_scale = 1.0;
  try {
    Campaign(o).run(stop);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hazard_scale"), std::string::npos) << e.what();
  }
  o.hazard_scale = 0.0;
  EXPECT_THROW(Campaign{o}, InputError);
}

TEST_F(CampaignTest, SimulatorConstantsReachEveryMissionAndGuardTheFolder) {
  const std::atomic<bool> stop{false};
  CampaignOptions o = options(1);
  o.sim_overrides = {{"laser_beams", 181}, {"laser_range_m", 10.5}};
  const CampaignResult r = Campaign(o).run(stop);
  EXPECT_EQ(r.data.settings.sim_overrides, o.sim_overrides);
  for (const char* system : {kContext, kContextFree}) {
    std::ifstream in(dir_ / "out" / "runs" / system / "seed-1" / "summary.json");
    const nlohmann::json child = nlohmann::json::parse(in);
    EXPECT_EQ(child["sim_options"], (nlohmann::json{{"laser_beams", 181}, {"laser_range_m", 10.5}}))
        << child.dump();
  }
  const nlohmann::json summary = summaryJson(r.data, {.monte_carlo_samples = 0});
  EXPECT_EQ(summary["settings"]["sim_options"]["laser_range_m"], 10.5);
  // The summary reads back with them (experiment merge), and the report names them.
  EXPECT_EQ(settingsFromSummary(summary, "summary.json").first.sim_overrides, o.sim_overrides);
  EXPECT_NE(reportMarkdown(r.data, summary, {}).find("`laser_beams=181 laser_range_m=10.5`"),
            std::string::npos);
  // A resume with other constants, or with none, would mix two experiments.
  for (const std::map<std::string, double>& other :
       {std::map<std::string, double>{{"laser_beams", 91}}, std::map<std::string, double>{}}) {
    CampaignOptions again = o;
    again.sim_overrides = other;
    try {
      Campaign(again).run(stop);
      FAIL() << "expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("sim_options"), std::string::npos) << e.what();
    }
  }
}

TEST_F(CampaignTest, AFolderWithoutAHazardScaleResumesAtScaleOne) {
  const std::atomic<bool> stop{false};
  fs::create_directories(dir_ / "out");
  // campaign.json without the keys added since (hazard scale, --sim, --robot): their defaults.
  std::ofstream(dir_ / "out" / "campaign.json") << nlohmann::json{
      {"model_version", kModelVersion},
      {"world", (dir_ / "world").lexically_normal().string()},
      {"rules_context", (dir_ / "context.pl").lexically_normal().string()},
      {"rules_free", (dir_ / "free.pl").lexically_normal().string()},
      {"duration_s", 300.0}}.dump();
  EXPECT_EQ(Campaign(options(1)).run(stop).data.context.size(), 1u);
  CampaignOptions o = options(1);
  o.hazard_scale = 1.5;
  EXPECT_THROW(Campaign(o).run(stop), InputError);
}

TEST_F(CampaignTest, AFolderOfAnOlderModelIsNotResumed) {
  const std::atomic<bool> stop{false};
  fs::create_directories(dir_ / "out");
  // campaign.json as ctxsar wrote it before the model version: its missions measured model 1.
  std::ofstream(dir_ / "out" / "campaign.json") << nlohmann::json{
      {"world", (dir_ / "world").lexically_normal().string()},
      {"rules_context", (dir_ / "context.pl").lexically_normal().string()},
      {"rules_free", (dir_ / "free.pl").lexically_normal().string()},
      {"duration_s", 300.0}}.dump();
  try {
    Campaign(options(1)).run(stop);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("of model version 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("use another --out"), std::string::npos) << e.what();
  }
}

TEST_F(CampaignTest, FailedChildrenAreRecordedWithStatusAndStderr) {
  const std::atomic<bool> stop{false};
  const CampaignResult r = Campaign(options(2, "fail.pl")).run(stop);
  EXPECT_EQ(r.data.context.size(), 2u);
  EXPECT_TRUE(r.data.context_free.empty());
  ASSERT_EQ(r.data.failed.size(), 2u);
  EXPECT_EQ(r.data.failed[0].system, kContextFree);
  EXPECT_EQ(r.data.failed[0].exit_code, 3);
  EXPECT_EQ(r.data.failed[0].signal, 0);
  EXPECT_NE(r.data.failed[0].stderr_tail.find("the rule file does not load"), std::string::npos)
      << r.data.failed[0].stderr_tail;
}

TEST_F(CampaignTest, ChildKilledBySignalIsAFailure) {
  const std::atomic<bool> stop{false};
  const CampaignResult r = Campaign(options(1, "segv.pl")).run(stop);
  ASSERT_EQ(r.data.failed.size(), 1u);
  EXPECT_EQ(r.data.failed[0].signal, SIGSEGV);
  EXPECT_EQ(r.data.failed[0].exit_code, -1);
}

TEST_F(CampaignTest, ExitZeroWithoutSummaryIsAFailure) {
  const std::atomic<bool> stop{false};
  const CampaignResult r = Campaign(options(1, "nosummary.pl")).run(stop);
  ASSERT_EQ(r.data.failed.size(), 1u);
  EXPECT_EQ(r.data.failed[0].exit_code, 0);
  EXPECT_NE(r.data.failed[0].stderr_tail.find("no readable summary.json"), std::string::npos);
}

TEST_F(CampaignTest, StopKillsRunningChildrenAndLeavesTheirRunsUnfinished) {
  std::atomic<bool> stop{false};
  CampaignOptions o = options(3, "slow.pl");
  o.jobs = 6;
  // Stop as soon as a slow child runs: the fast context runs may or may not have finished.
  const CampaignResult r = Campaign(o).run(stop, [&](const Progress& p) {
    if (p.running == 6) stop = true;
  });
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(r.data.interrupted);
  EXPECT_TRUE(r.data.failed.empty());
  EXPECT_TRUE(r.data.context_free.empty());
  for (std::uint64_t seed : {1, 2, 3}) {
    EXPECT_FALSE(
        runFinished(dir_ / "out" / "runs" / "context_free" / ("seed-" + std::to_string(seed))));
  }
}

TEST_F(CampaignTest, MergeOfShardsHoldsEveryRunAndRefusesOtherSettings) {
  const std::atomic<bool> stop{false};
  std::vector<fs::path> outs;
  for (std::size_t s = 1; s <= 2; ++s) {
    CampaignOptions o = options(5);
    o.shard_index = s;
    o.shard_count = 2;
    o.out_dir = dir_ / ("shard" + std::to_string(s));
    const CampaignResult r = Campaign(o).run(stop);
    writeOutputs(r.data, o.out_dir, {.monte_carlo_samples = 1000});
    outs.push_back(o.out_dir);
  }
  const ExperimentData m = mergeExperiments(outs);
  ASSERT_EQ(m.context.size(), 5u);
  ASSERT_EQ(m.context_free.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(m.context[k].seed, k + 1);
  EXPECT_EQ(m.settings.seeds.size(), 5u);
  EXPECT_TRUE(m.settings.shard.empty());

  CampaignOptions other = options(2);
  other.duration_s = 600;
  other.out_dir = dir_ / "other";
  writeOutputs(Campaign(other).run(stop).data, other.out_dir, {.monte_carlo_samples = 1000});
  outs.push_back(other.out_dir);
  try {
    mergeExperiments(outs);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duration differs"), std::string::npos) << e.what();
  }
  outs.pop_back();
  CampaignOptions harder = options(2);
  harder.hazard_scale = 1.5;
  harder.out_dir = dir_ / "harder";
  writeOutputs(Campaign(harder).run(stop).data, harder.out_dir, {.monte_carlo_samples = 1000});
  outs.push_back(harder.out_dir);
  try {
    mergeExperiments(outs);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hazard scale differs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mergeExperiments({dir_ / "world"}), InputError);  // no summary.json
}

TEST_F(CampaignTest, MergeKeepsFailuresNoOtherShardFinished) {
  const std::atomic<bool> stop{false};
  CampaignOptions o = options(2, "fail.pl");
  const CampaignResult r = Campaign(o).run(stop);
  writeOutputs(r.data, o.out_dir, {.monte_carlo_samples = 1000});
  const ExperimentData m = mergeExperiments({o.out_dir});
  EXPECT_EQ(m.failed.size(), 2u);
  EXPECT_EQ(m.context.size(), 2u);
}

// The robustness study's settings: the documented constants, then each constant x F and / F; a
// probability is scaled on its odds, so that it stays in (0, 1); left-out keys are refused by
// name with their reason.
TEST(Robustness, SettingsScaleEachConstantUpAndDownAndProbabilitiesOnTheirOdds) {
  EXPECT_DOUBLE_EQ(robustnessScaled(0.25, 2.0, RobustnessScale::kRatio), 0.5);
  EXPECT_DOUBLE_EQ(robustnessScaled(0.5, 2.0, RobustnessScale::kOdds), 2.0 / 3.0);  // odds 1 -> 2
  EXPECT_DOUBLE_EQ(robustnessScaled(0.9, 2.0, RobustnessScale::kOdds), 18.0 / 19.0);
  EXPECT_DOUBLE_EQ(robustnessScaled(0.9, 0.5, RobustnessScale::kOdds), 4.5 / 5.5);
  RobustnessOptions o;
  const std::vector<RobustnessSetting> all = robustnessSettings(o);
  ASSERT_EQ(all.size(), 1 + 2 * robustnessConstants().size());
  EXPECT_EQ(all.front().id, "documented");
  o.only = {"com_height_m", "victim_detect_max_prob"};
  const std::vector<RobustnessSetting> some = robustnessSettings(o);
  ASSERT_EQ(some.size(), 5u);
  EXPECT_EQ(some[1].id, "com_height_m.x2");
  EXPECT_DOUBLE_EQ(some[1].value, 0.5);
  EXPECT_DOUBLE_EQ(some[2].value, 0.125);
  EXPECT_EQ(some[3].id, "victim_detect_max_prob.x2");
  EXPECT_GT(some[3].value, 0.9);
  EXPECT_LT(some[3].value, 1.0);
  o.only = {"stall_unsolvable_after_s"};
  try {
    robustnessSettings(o);
    ADD_FAILURE() << "a left-out key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a definition"), std::string::npos) << e.what();
  }
  o.only = {};
  o.factor = 1.0;
  EXPECT_THROW(robustnessSettings(o), InputError);
  // Every constant is a --sim key whose scaled values pass the simulator's ranges.
  for (const RobustnessSetting& s : all) {
    if (s.key.empty()) continue;
    ctxsar::sim::SimOptions check;
    EXPECT_NO_THROW(ctxsar::sim::applySimOverrides({{s.key, s.value}}, check)) << s.id;
  }
}

}  // namespace
}  // namespace ctxsar::experiment
