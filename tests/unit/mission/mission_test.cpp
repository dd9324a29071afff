// Whole missions on a small generated world: determinism, Tc/d reaching the modules, both
// shipped rule sets, the output files, bad input.

#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/mission.hpp>
#include <ctxsar/sim/world.hpp>

#include "support/small_world.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace ctxsar;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = CTXSAR_SOURCE_DIR;
const fs::path kContext = kSource / "prolog/rules/context.pl";
const fs::path kContextFree = kSource / "prolog/rules/context_free.pl";

/// One Prolog runtime per process, and one small world for the whole binary.
class MissionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runtime_ = new context::PrologRuntime();
    auto o = test::smallWorldOptions();
    o.min_victims = 6;
    o.max_victims = 8;
    root_ = test::makeSmallWorldFolder("mission_test", o);
  }
  static void TearDownTestSuite() { test::removeTestFolder(root_); }

  static mission::MissionOptions options(const std::string& out, const fs::path& rules = kContext,
                                         std::uint64_t seed = 3, double duration_s = 90.0) {
    mission::MissionOptions o;
    o.world_dir = root_ / "world";
    o.rules_file = rules;
    o.duration_s = duration_s;
    o.seed = seed;
    o.out_dir = out.empty() ? fs::path() : root_ / out;
    return o;
  }

  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  static context::PrologRuntime* runtime_;
  static fs::path root_;
};
context::PrologRuntime* MissionTest::runtime_ = nullptr;
fs::path MissionTest::root_;

}  // namespace

TEST_F(MissionTest, SameSeedSameSummaryAndSameSnapshotBytes) {
  // One mission per process, as experiments run them (OMPL's seed is process-wide: DESIGN §1).
  auto run = [&](const std::string& out, int seed) {
    const std::string cmd = std::string("\"") + CTXSAR_BINARY + "\" run --world \"" +
                            (root_ / "world").string() + "\" --rules \"" + kContext.string() +
                            "\" --duration 90 --seed " + std::to_string(seed) + " --out \"" +
                            (root_ / out).string() + "\" > /dev/null";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(run("a", 3), 0);
  ASSERT_EQ(run("b", 3), 0);
  ASSERT_EQ(run("c", 4), 0);
  const std::string la = slurp(root_ / "a/snapshots.jsonl");
  EXPECT_GT(std::count(la.begin(), la.end(), '\n'), 90);
  EXPECT_TRUE(la == slurp(root_ / "b/snapshots.jsonl"))
      << "snapshots.jsonl differs between two runs of seed 3";
  const std::string sa = slurp(root_ / "a/summary.json");
  // Everything but the wall-clock measurements (wall_s, profile's *_s) is equal.
  auto untimed = [](const std::string& text) {
    auto j = nlohmann::json::parse(text);
    j.erase("wall_s");
    j.erase("pictures_s");
    for (auto it = j["profile"].begin(); it != j["profile"].end();)
      it = it.key().ends_with("_s") ? j["profile"].erase(it) : std::next(it);
    return j;
  };
  EXPECT_EQ(untimed(sa), untimed(slurp(root_ / "b/summary.json")));
  EXPECT_GT(untimed(sa)["profile"].size(), 0u);  // the counts stay
  EXPECT_TRUE(la != slurp(root_ / "c/snapshots.jsonl")) << "another seed gave the same mission";
  // The robot did something.
  const auto j = nlohmann::json::parse(sa);
  EXPECT_GT(j.at("distance_m").get<double>(), 5.0);
  EXPECT_GT(j.at("explored_final_m2").get<double>(), 50.0);
}

TEST_F(MissionTest, TheDecisionsReachTheModulesOneStepLater) {
  mission::Mission m(*runtime_, options(""));
  std::vector<mission::CycleRecord> records;
  m.onCycle([&](const mission::CycleRecord& r) { records.push_back(r); });
  const auto s = m.run();
  ASSERT_EQ(records.size(), s.cycles);
  ASSERT_GE(records.size(), 90u);
  std::set<std::string> speeds;
  for (const auto& r : records) {
    ASSERT_TRUE(r.ok) << r.error;
    const mission::ModuleParams want = mission::moduleParams(r.decisions);
    EXPECT_EQ(r.applied.navigator.motion_planner, want.navigator.motion_planner);
    EXPECT_EQ(r.applied.navigator.max_speed_mps, want.navigator.max_speed_mps);
    EXPECT_EQ(r.applied.navigator.max_jog_radps, want.navigator.max_jog_radps);
    EXPECT_EQ(r.applied.explorer.mob_weight, want.explorer.mob_weight);
    EXPECT_EQ(r.applied.explorer.vict_weight, want.explorer.vict_weight);
    EXPECT_EQ(r.applied.explorer.expl_enabled, want.explorer.expl_enabled);
    EXPECT_EQ(r.applied.mapper.map_enabled, want.mapper.map_enabled);
    EXPECT_EQ(r.applied.victims, want.victims);
    EXPECT_EQ(r.decisions.time_s, r.snapshot->time_s);
    if (r.snapshot->stalledAt(r.snapshot->time_s)) {  // Table 4, row 3
      EXPECT_EQ(r.applied.navigator.motion_planner, robot::MotionPlanner::Fine);
    }
    speeds.insert(r.decisions.symbol("max_speed"));
  }
  EXPECT_EQ(m.contextSource().snapshot()->time_s, records.back().snapshot->time_s);
  // context.pl's zone rules change the speed over a mission on this world.
  EXPECT_GE(speeds.size(), 2u) << "max_speed never changed";
}

TEST_F(MissionTest, AStalledSnapshotPutsTheFinePlannerOnTheNavigator) {
  // Tc/d on real rule evaluation: the snapshot of a robot stalled for 2 s.
  context::Reasoner reasoner(*runtime_);
  ASSERT_TRUE(reasoner.load(kContext).ok);
  context::ContextSnapshot s;
  s.time_s = 100.0;
  s.map_path = (root_ / "world/apriori.yaml").string();
  s.map = std::make_shared<const world::AprioriMap>(world::AprioriMap::load(s.map_path));
  s.robot_pose = {10.0, 10.0, 0.0};
  s.stalls = {{98.0, std::nullopt}};
  const auto p = mission::moduleParams(reasoner.evaluate(s));
  EXPECT_EQ(p.navigator.motion_planner, robot::MotionPlanner::Fine);
  EXPECT_DOUBLE_EQ(p.navigator.max_speed_mps, 0.3);
  EXPECT_FALSE(p.explorer.expl_enabled);
  s.stalls = {{90.0, 95.0}};
  EXPECT_EQ(mission::moduleParams(reasoner.evaluate(s)).navigator.motion_planner,
            robot::MotionPlanner::Coarse);
  ASSERT_TRUE(reasoner.load(kContextFree).ok);
  s.stalls = {{98.0, std::nullopt}};
  const auto f = mission::moduleParams(reasoner.evaluate(s));
  EXPECT_EQ(f.navigator.motion_planner, robot::MotionPlanner::Coarse);  // no rule: the default
  EXPECT_DOUBLE_EQ(f.navigator.max_speed_mps, 0.6);
  EXPECT_DOUBLE_EQ(f.explorer.mob_weight, 1.0);
  EXPECT_DOUBLE_EQ(f.explorer.vict_weight, 0.5);
}

TEST_F(MissionTest, BothShippedRuleSetsRunAndWriteParsableOutputs) {
  for (const auto& [rules, out] : {std::pair{kContext, "ctx"}, std::pair{kContextFree, "free"}}) {
    const auto s = mission::Mission(*runtime_, options(out, rules, 5, 60.0)).run();
    EXPECT_EQ(s.failed_cycles, 0u);
    std::ifstream in(root_ / out / "snapshots.jsonl");
    std::string line;
    int n = 0;
    bool any_rule = false;
    double last_t = -1.0;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line);
      const double t = j.at("snapshot").at("time").get<double>();
      EXPECT_GT(t, last_t);
      last_t = t;
      EXPECT_TRUE(j.at("snapshot").contains("robot_pose"));
      EXPECT_TRUE(j.at("snapshot").at("map").get<std::string>().starts_with("/"));
      for (const auto& [name, d] : j.at("decisions").items()) {
        ASSERT_TRUE(d.contains("value")) << name;
        ASSERT_TRUE(d.contains("numeric")) << name;
        if (d.at("rule") != "default") any_rule = true;
      }
      EXPECT_TRUE(j.at("decisions").at("invalidate_frontier").contains("frontiers"));
      ++n;
    }
    EXPECT_EQ(n, static_cast<int>(s.cycles));
    EXPECT_EQ(last_t, s.end_time_s);
    EXPECT_EQ(any_rule, rules == kContext) << rules;  // context_free.pl decides nothing
    const auto sum = nlohmann::json::parse(slurp(root_ / out / "summary.json"));
    EXPECT_EQ(sum.at("seed"), 5);
    for (const char* key : {"explored_m2", "victims_photographed", "time_to_live_s", "stalled"})
      EXPECT_TRUE(sum.contains(key)) << key;
    EXPECT_GT(sum.at("explored_final_m2").get<double>(), 0.0);
  }
}

TEST_F(MissionTest, TheTrueTrajectoryNeverEntersAWallAndExploredAreaNeverShrinks) {
  // Whole-mission invariants (issue 3), on the simulator's ground truth sampled every step:
  // the robot's centre is never in a wall cell of the world, nor is any point of the straight
  // motion between two steps (walked at a quarter cell); the explored area never decreases.
  const sim::World world = sim::World::load(root_ / "world/world.yaml");
  const double res = world.geometry().resolution_m;
  for (const fs::path& rules : {kContext, kContextFree}) {
    mission::Mission m(*runtime_, options("", rules, 4, 150.0));
    std::vector<mission::StepRecord> steps;
    m.onStep([&](const mission::StepRecord& r) { steps.push_back(r); });
    const auto s = m.run();
    ASSERT_GE(steps.size(), 10u) << rules;
    EXPECT_NEAR(steps.back().time_s, s.end_time_s, 1e-9);
    EXPECT_GT(s.distance_m, 5.0) << rules << ": the robot must move for the test to mean much";
    const auto& start = world.start();
    double px = start.x_m, py = start.y_m, explored = 0.0, last_t = 0.0;
    std::size_t wall_samples = 0;
    for (const auto& r : steps) {
      EXPECT_GT(r.time_s, last_t);
      last_t = r.time_s;
      const double length = std::hypot(r.true_x_m - px, r.true_y_m - py);
      const int n = std::max(1, static_cast<int>(std::ceil(length / (0.25 * res))));
      for (int k = 1; k <= n; ++k) {
        const double x = px + (r.true_x_m - px) * k / n, y = py + (r.true_y_m - py) * k / n;
        if (world.isWallAt(x, y)) ++wall_samples;
        EXPECT_FALSE(world.isWallAt(x, y))
            << rules << ": the robot's true position (" << x << ", " << y << ") at t = " << r.time_s
            << " s is in a wall cell";
        if (wall_samples > 5) FAIL() << "stopping after 5 wall crossings";
      }
      px = r.true_x_m;
      py = r.true_y_m;
      EXPECT_GE(r.explored_m2, explored) << rules << " at t = " << r.time_s;
      explored = r.explored_m2;
    }
    EXPECT_DOUBLE_EQ(explored, s.explored_final_m2);
    for (std::size_t i = 1; i < s.explored_timeline.size(); ++i)
      EXPECT_GE(s.explored_timeline[i].second, s.explored_timeline[i - 1].second);
  }
}

TEST_F(MissionTest, CheckpointsOfExploredArea) {
  const auto s = mission::Mission(*runtime_, options("", kContextFree, 2, 300.0)).run();
  ASSERT_TRUE(s.explored_m2.contains(300));
  EXPECT_FALSE(s.explored_m2.contains(600));
  EXPECT_LE(s.explored_m2.at(300), s.explored_final_m2 + 1e-9);
  EXPECT_GT(s.explored_m2.at(300), 100.0);
}

TEST_F(MissionTest, RealtimePacesTheLoopWithoutChangingWhatHappens) {
  // --realtime X: X simulated seconds per wall second. The pacing only sleeps, so the mission
  // is the one --realtime 0 gives; it cannot finish before duration / X of wall time.
  auto fast = options("");
  fast.duration_s = 3.0;
  auto paced = fast;
  paced.realtime = 6.0;
  const auto a = mission::Mission(*runtime_, fast).run();
  const auto b = mission::Mission(*runtime_, paced).run();
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.explored_final_m2, b.explored_final_m2);
  EXPECT_EQ(a.cycles, b.cycles);
  EXPECT_GE(b.wall_s, 3.0 / 6.0);
}

TEST_F(MissionTest, BadInputIsAnInputError) {
  const fs::path broken = root_ / "broken.pl";
  std::ofstream(broken) << "if robotStalled\nthen max_speed = warpSpeed.\n";
  try {
    mission::Mission(*runtime_, options("", broken));
    FAIL() << "a broken rule file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.pl:"), std::string::npos) << e.what();
  }
  auto o = options("");
  o.world_dir = root_ / "no-such-world";
  EXPECT_THROW(mission::Mission(*runtime_, o), InputError);
  o = options("");
  o.realtime = -1.0;
  EXPECT_THROW(mission::Mission(*runtime_, o), InputError);
  o = options("");
  o.duration_s = -5;
  EXPECT_THROW(mission::Mission(*runtime_, o), InputError);
}
