// The live layer inside one process: hot reload in a stepped mission (reproducible), pause /
// step / resume / stop through MissionControl, the threaded context loop, the loopback address
// check. The prompt and the server are driven from outside in live_process_test.cpp.

#include <ctxsar/context/prolog_shell.hpp>
#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/core/error.hpp>
#include <ctxsar/mission/mission.hpp>
#include <ctxsar/mission/mission_control.hpp>
#include <ctxsar/mission/rule_watcher.hpp>

#include "support/small_world.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

using namespace ctxsar;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = CTXSAR_SOURCE_DIR;
const fs::path kContext = kSource / "prolog/rules/context.pl";

/// A rule file every snapshot satisfies: max_speed is lowSpeed from its first line.
constexpr const char* kSlowRules = "if now(T), T >= 0\nthen max_speed = lowSpeed.\n";
/// A syntax error on line 2.
constexpr const char* kBrokenRules = "if now(T), T >= 0\nthen max_speed = = lowSpeed.\n";

class MissionLiveTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runtime_ = new context::PrologRuntime();
    root_ = test::makeSmallWorldFolder("mission_live_test");
  }
  static void TearDownTestSuite() { test::removeTestFolder(root_); }

  static mission::MissionOptions options(const std::string& out, const fs::path& rules,
                                         double duration_s) {
    mission::MissionOptions o;
    o.world_dir = root_ / "world";
    o.rules_file = rules;
    o.duration_s = duration_s;
    o.seed = 3;
    o.out_dir = out.empty() ? fs::path() : root_ / out;
    return o;
  }

  static std::vector<nlohmann::json> lines(const fs::path& p) {
    std::vector<nlohmann::json> out;
    std::ifstream in(p);
    std::string line;
    while (std::getline(in, line))
      if (!line.empty()) out.push_back(nlohmann::json::parse(line));
    return out;
  }

  static void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::trunc) << text;
  }

  static context::PrologRuntime* runtime_;
  static fs::path root_;
};
context::PrologRuntime* MissionLiveTest::runtime_ = nullptr;
fs::path MissionLiveTest::root_;

TEST_F(MissionLiveTest, ABrokenEditKeepsTheOldRulesAndAGoodOneTakesEffect) {
  // Stepped mode: the edits are made from onCycle (run()'s thread, between cycles), so the
  // reloads happen at known cycles and the test is reproducible.
  const fs::path rules = root_ / "reload.pl";
  fs::copy_file(kContext, rules, fs::copy_options::overwrite_existing);
  mission::Mission m(*runtime_, options("reload", rules, 20.0));
  std::vector<mission::ReloadRecord> reloads;
  m.onReload([&](const mission::ReloadRecord& r) { reloads.push_back(r); });
  std::vector<mission::CycleRecord> cycles;
  m.onCycle([&](const mission::CycleRecord& r) {
    cycles.push_back(r);
    if (r.snapshot->time_s == 5.0) write(rules, kBrokenRules);
    if (r.snapshot->time_s == 10.0) write(rules, kSlowRules);
  });
  const auto summary = m.run();
  ASSERT_EQ(reloads.size(), 2u);
  EXPECT_FALSE(reloads[0].ok);
  EXPECT_EQ(reloads[0].t_s, 6.0);  // the first cycle after the save
  ASSERT_FALSE(reloads[0].errors.empty());
  EXPECT_EQ(reloads[0].errors[0].rfind(rules.string() + ":2: ", 0), 0u) << reloads[0].errors[0];
  EXPECT_TRUE(reloads[1].ok);
  EXPECT_EQ(reloads[1].t_s, 11.0);
  EXPECT_EQ(summary.reloads, 2u);
  EXPECT_EQ(summary.failed_reloads, 1u);
  EXPECT_EQ(summary.failed_cycles, 0u);
  // Until t = 11 the shipped rules decide (context.pl's rules; their line numbers), from t = 11
  // the new file's first rule.
  for (const auto& c : cycles) {
    const auto* d = c.decisions.find("max_speed");
    ASSERT_NE(d, nullptr);
    if (c.snapshot->time_s >= 11.0) {
      EXPECT_EQ(c.decisions.ruleOf(*d), rules.string() + ":1") << "t = " << c.snapshot->time_s;
      EXPECT_EQ(c.decisions.symbol("max_speed"), "lowSpeed");
    } else {
      EXPECT_NE(c.decisions.ruleOf(*d), rules.string() + ":1") << "t = " << c.snapshot->time_s;
    }
  }
  // decisions.jsonl: the two reload lines, in the shape the timeline reads, and the change.
  int ok = 0, failed = 0;
  bool changed_by_new_rule = false;
  for (const auto& j : lines(root_ / "reload/decisions.jsonl")) {
    if (j.at("type") == "reload") {
      EXPECT_EQ(j.at("file"), rules.string());
      if (j.at("ok").get<bool>()) {
        ++ok;
        EXPECT_EQ(j.at("t"), 11.0);
      } else {
        ++failed;
        EXPECT_EQ(j.at("t"), 6.0);
        EXPECT_EQ(j.at("errors").at(0), j.at("error"));
        EXPECT_NE(j.at("error").get<std::string>().find(":2: "), std::string::npos);
      }
    }
    if (j.at("type") == "change" && j.at("param") == "max_speed" && j.at("t") == 11.0 &&
        j.at("rule") == rules.string() + ":1")
      changed_by_new_rule =
          changed_by_new_rule || j.at("new") == "lowSpeed" || j.at("old") == "lowSpeed";
  }
  EXPECT_EQ(ok, 1);
  EXPECT_EQ(failed, 1);
  // lowSpeed may already have been in force (then no change line): the rule then shows in the
  // snapshots' decisions, checked above.
  (void)changed_by_new_rule;
}

TEST_F(MissionLiveTest, AnUntouchedRuleFileIsNeverReloaded) {
  mission::Mission m(*runtime_, options("", kContext, 5.0));
  EXPECT_EQ(m.run().reloads, 0u);
}

TEST_F(MissionLiveTest, PauseStepResumeAndStopAtCycleBoundaries) {
  mission::Mission m(*runtime_, options("control", kContext, 600.0));
  mission::MissionControl control;
  m.attach(control);
  mission::MissionSummary summary;
  std::thread t([&] { summary = m.run(); });
  control.pause({});
  ASSERT_TRUE(control.status().paused);
  const double t0 = control.snapshot()->time_s;
  EXPECT_EQ(t0, std::floor(t0)) << "parked between cycles";
  // Parked: the decisions in force were computed on the latest snapshot.
  EXPECT_EQ(control.inForce().snapshot->time_s, t0);
  EXPECT_EQ(control.inForce().decisions.time_s, t0);
  control.step(1, {});
  EXPECT_EQ(control.snapshot()->time_s, t0 + 1.0);
  control.step(3, {});
  EXPECT_EQ(control.snapshot()->time_s, t0 + 4.0);
  EXPECT_EQ(control.inForce().decisions.time_s, t0 + 4.0);
  control.resume();
  control.requestStop();
  t.join();
  EXPECT_TRUE(control.hasEnded());
  EXPECT_LT(summary.end_time_s, 600.0);
  EXPECT_TRUE(fs::exists(root_ / "control/summary.json"));
  EXPECT_TRUE(fs::exists(root_ / "control/map.png"));
}

TEST_F(MissionLiveTest, TheThreadedContextLoopRunsTheMissionAndItsLogs) {
  auto o = options("threaded", kContext, 20.0);
  o.realtime = 40.0;
  o.threaded_context = true;
  mission::Mission m(*runtime_, o);
  mission::MissionControl control;
  m.attach(control);
  std::size_t applied = 0;
  m.onCycle([&](const mission::CycleRecord& r) {
    ++applied;
    EXPECT_TRUE(r.ok) << r.error;
  });
  std::thread t([&] {
    const auto s = m.run();
    EXPECT_GE(s.cycles, 1u);
    EXPECT_LE(s.cycles + s.skipped_cycles, 21u) << "one snapshot per second, each run or skipped";
    EXPECT_LE(applied, s.cycles);
  });
  // A paused threaded mission waits for its last cycle: parked, decisions and snapshot agree.
  control.pause({});
  if (!control.hasEnded()) {
    EXPECT_EQ(control.inForce().snapshot->time_s, control.snapshot()->time_s);
    control.resume();
  }
  t.join();
  const auto js = lines(root_ / "threaded/snapshots.jsonl");
  EXPECT_FALSE(js.empty());
  EXPECT_TRUE(fs::exists(root_ / "threaded/summary.json"));
}

TEST_F(MissionLiveTest, LiveModeNeedsAPace) {
  auto o = options("", kContext, 5.0);
  o.threaded_context = true;
  EXPECT_THROW(o.validate(), InputError);
}

TEST(ListenAddress, OnlyLoopbackIsAccepted) {
  EXPECT_EQ(context::ListenAddress::parse("localhost:0").port, 0);
  EXPECT_EQ(context::ListenAddress::parse("127.0.0.1:4242").port, 4242);
  EXPECT_EQ(context::ListenAddress::parse("localhost:4242").host, "127.0.0.1");
  for (const char* bad : {"0.0.0.0:4242", "192.168.1.2:80", "example.org:80", ":80", "localhost",
                          "localhost:x", "localhost:70000", "localhost:-1"})
    EXPECT_THROW(context::ListenAddress::parse(bad), InputError) << bad;
  try {
    context::ListenAddress::parse("0.0.0.0:4242");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("loopback"), std::string::npos) << e.what();
  }
}

TEST(RuleWatcher, SeesASaveBySizeOrTime) {
  const fs::path p = fs::temp_directory_path() / ("ctxsar_watch_" + std::to_string(::getpid()));
  std::ofstream(p) << "a.\n";
  mission::RuleWatcher w(p);
  EXPECT_FALSE(w.changed());
  std::ofstream(p, std::ios::app) << "b.\n";
  EXPECT_TRUE(w.changed());
  EXPECT_FALSE(w.changed());
  fs::remove(p);
  EXPECT_TRUE(w.changed());  // gone: a change (the reload then reports it)
  fs::remove(p);
}

}  // namespace
