// The reasoner and the functions of the rule language, with the real embedded SWI-Prolog.

#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/context/snapshot_json.hpp>

#include "support/prolog_environment.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

using namespace ctxsar;
using namespace ctxsar::context;
using ctxsar::testing::PrologEnvironment;

namespace {

const std::filesystem::path kRules = CTXSAR_TEST_DATA_DIR "/rules";
const std::filesystem::path kShipped = CTXSAR_SOURCE_DIR "/prolog/rules";
const std::filesystem::path kExample = CTXSAR_SOURCE_DIR "/maps/example";

const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new PrologEnvironment);

ContextSnapshot exampleSnapshot() {
  static const MapLoader loader = cachingMapLoader();
  return loadSnapshotFile(kExample / "snapshot_hard_zone.json", loader);
}

std::vector<std::string> ask(const ContextSnapshot& s, const std::string& goal) {
  return PrologEnvironment::runtime().query(&s, goal);
}

std::string askError(const ContextSnapshot* s, const std::string& goal) {
  try {
    PrologEnvironment::runtime().query(s, goal);
  } catch (const RuntimeError& e) {
    return e.what();
  }
  return "no error";
}

using Strings = std::vector<std::string>;

}  // namespace

// ---- the functions -------------------------------------------------------------------------

TEST(Functions, MobilityAndVictimsReadTheAprioriMap) {
  auto s = exampleSnapshot();
  EXPECT_EQ(ask(s, "mobility(pos(5, 3), M)"), Strings{"M = easyMobility"});
  EXPECT_EQ(ask(s, "mobility(pos(15.0, 3), M)"), Strings{"M = mediumMobility"});
  EXPECT_EQ(ask(s, "mobility(robotPos, M)"), Strings{"M = hardMobility"});
  EXPECT_EQ(ask(s, "victims(robotPos, V)"), Strings{"V = hardIdVictims"});
  EXPECT_EQ(ask(s, "victims(pos(5, 10), V)"), Strings{"V = mediumIdVictims"});
  // Unknown cells and positions off the map answer unknown.
  EXPECT_EQ(ask(s, "mobility(pos(35, 3), M)"), Strings{"M = unknown"});
  EXPECT_EQ(ask(s, "victims(pos(35, 3), V)"), Strings{"V = unknown"});
  EXPECT_EQ(ask(s, "mobility(pos(-50, 3), M)"), Strings{"M = unknown"});
  EXPECT_EQ(ask(s, "mobility(pos(5, 1000), M)"), Strings{"M = unknown"});
  // The function notation works in queries too.
  EXPECT_EQ(ask(s, "mobility(robotPos) == hardMobility"), Strings{"true"});
  EXPECT_TRUE(ask(s, "mobility(robotPos) != hardMobility").empty());
}

TEST(Functions, WithoutAMapEveryCellIsUnknown) {
  auto s = exampleSnapshot();
  s.map.reset();
  EXPECT_EQ(ask(s, "mobility(robotPos, M)"), Strings{"M = unknown"});
}

TEST(Functions, TemporalFunctionsTakeArithmeticTimes) {
  auto s = exampleSnapshot();  // t = 312; battery 0.71 at 300, 0.70 at 310; stall [290.5, 296)
  EXPECT_EQ(ask(s, "now(T)"), Strings{"T = 312.0"});
  EXPECT_EQ(ask(s, "batteryLevel(305, L)"), Strings{"L = 0.71"});
  EXPECT_EQ(ask(s, "now(T), batteryLevel(T, L)"), (Strings{"T = 312.0, L = 0.7"}));
  EXPECT_EQ(ask(s, "now(T), batteryLevel(T - 10, L)"), (Strings{"T = 312.0, L = 0.71"}));
  EXPECT_TRUE(ask(s, "batteryLevel(100, L)").empty());  // no sample at or before 100
  EXPECT_EQ(ask(s, "now(T), batteryLevel(T) < 0.8"), (Strings{"T = 312.0"}));
  EXPECT_TRUE(ask(s, "robotStalled").empty());
  EXPECT_EQ(ask(s, "robotStalled(293)"), Strings{"true"});
  EXPECT_EQ(ask(s, "now(T), robotStalled(T - 20)"), Strings{"T = 312.0"});
  EXPECT_TRUE(ask(s, "now(T), robotStalled(T - 10)").empty());
  EXPECT_EQ(ask(s, "robotStalled(-(-293))"), Strings{"true"});
  EXPECT_EQ(ask(s, "robotStalled(586 / 2)"), Strings{"true"});
}

TEST(Functions, PoseAndPlan) {
  auto s = exampleSnapshot();
  EXPECT_EQ(ask(s, "robotPose(P, T)"), (Strings{"P = pos(25.0,17.0), T = 312.0"}));
  EXPECT_EQ(ask(s, "robotPose(P, 400)"), (Strings{"P = pos(25.0,17.0)"}));
  EXPECT_TRUE(ask(s, "robotPose(P, 100)").empty());  // no history that far back
  EXPECT_EQ(ask(s, "plan(C, N)"), (Strings{"C = pos(25.0,17.0), N = pos(26.0,17.5)"}));
  EXPECT_EQ(ask(s, "robotPose(C, _), plan(C, N), mobility(N) == hardMobility"),
            (Strings{"C = pos(25.0,17.0), N = pos(26.0,17.5)"}));
  EXPECT_TRUE(ask(s, "plan(pos(0, 0), _)").empty());  // Cur is the robot's position
  EXPECT_EQ(ask(s, "plan(robotPos, N)"), (Strings{"N = pos(26.0,17.5)"}));
  s.plan.clear();
  EXPECT_TRUE(ask(s, "plan(_, _)").empty());
}

TEST(Functions, DetectedVictimIsNondeterministic) {
  auto s = exampleSnapshot();
  s.detections.push_back({5, {3.0, 3.0}, 0.0});
  s.detections.push_back({6, {4.0, 4.0}, 0.2});
  EXPECT_EQ(ask(s, "detectedVictim(V)"), (Strings{"V = 3", "V = 5", "V = 6"}));
  EXPECT_EQ(ask(s, "detectedVictim(V), victims(detectedVictimPos(V)) == easyIdVictims"), (Strings{"V = 5", "V = 6"}));
  EXPECT_EQ(ask(s, "detectedVictim(5)"), Strings{"true"});
  EXPECT_TRUE(ask(s, "detectedVictim(42)").empty());
  EXPECT_EQ(ask(s, "findall(V, detectedVictim(V), Vs)"), (Strings{"Vs = [3,5,6]"}));
  EXPECT_EQ(ask(s, "once(detectedVictim(V))"), (Strings{"V = 3"}));
  EXPECT_EQ(ask(s, "detectedVictimPos(6, P), victimElevation(6, Z)"), (Strings{"P = pos(4.0,4.0), Z = 0.2"}));
  EXPECT_EQ(ask(s, "currentVictim(V)"), (Strings{"V = 3"}));
  s.detections.clear();
  EXPECT_TRUE(ask(s, "detectedVictim(_)").empty());
}

TEST(Functions, ElevationCriticalAndFrontiers) {
  auto s = exampleSnapshot();
  EXPECT_TRUE(ask(s, "smallRamp ; bigRamp ; holeAhead").empty());
  s.elevation.big_ramp = true;
  EXPECT_EQ(ask(s, "bigRamp"), Strings{"true"});
  EXPECT_EQ(ask(s, "critical(pos(33.2, 5.1))"), Strings{"true"});  // within kCriticalRadiusM of [33, 5]
  EXPECT_TRUE(ask(s, "critical(pos(34.0, 5.0))").empty());
  EXPECT_EQ(ask(s, "frontierPos(9, P)"), (Strings{"P = pos(33.2,5.1)"}));
  EXPECT_EQ(ask(s, "critical(frontierPos(9))"), Strings{"true"});
  EXPECT_TRUE(ask(s, "frontierPos(99, _)").empty());
  EXPECT_TRUE(ask(s, "frontier(_)").empty());  // no frontier is being evaluated
  // What the prompt's frontier/1 enumerates: every frontier id, in order; a given id is checked.
  ASSERT_FALSE(s.frontiers.empty());
  s.frontiers.push_back({41, {1.0, 1.0}});
  s.frontiers.push_back({40, {2.0, 2.0}});
  std::string ids;
  for (const auto& f : s.frontiers) {
    if (!ids.empty()) ids += ',';
    ids += std::to_string(f.id);
  }
  EXPECT_EQ(ask(s, "findall(F, ctxsar_fn:'$frontier'(F), Fs)"), Strings{"Fs = [" + ids + "]"});
  EXPECT_EQ(ask(s, "ctxsar_fn:'$frontier'(40)"), Strings{"true"});
  EXPECT_TRUE(ask(s, "ctxsar_fn:'$frontier'(39)").empty());
  s.frontiers.clear();
  EXPECT_TRUE(ask(s, "ctxsar_fn:'$frontier'(_)").empty());
}

TEST(Functions, WrongArgumentTypesRaisePrologErrors) {
  auto s = exampleSnapshot();
  EXPECT_NE(askError(&s, "mobility(_, M)").find("Arguments are not sufficiently instantiated"), std::string::npos);
  EXPECT_NE(askError(&s, "mobility(foo, M)").find("Type error: `position' expected, found `foo'"), std::string::npos);
  EXPECT_NE(askError(&s, "mobility(pos(a, 1), M)").find("`number' expected, found `a'"), std::string::npos);
  EXPECT_NE(askError(&s, "mobility([1, 2], M)").find("`position' expected"), std::string::npos);
  EXPECT_NE(askError(&s, "batteryLevel(soon, L)").find("`time' expected, found `soon'"), std::string::npos);
  EXPECT_NE(askError(&s, "robotStalled(_)").find("not sufficiently instantiated"), std::string::npos);
  EXPECT_NE(askError(&s, "robotStalled(1/0)").find("nonzero_divisor"), std::string::npos);
  EXPECT_NE(askError(&s, "detectedVictimPos(x, P)").find("`integer' expected, found `x'"), std::string::npos);
  EXPECT_NE(askError(&s, "victimElevation(_, Z)").find("not sufficiently instantiated"), std::string::npos);
  EXPECT_NE(askError(&s, "frontierPos(1.5, P)").find("`integer' expected"), std::string::npos);
  EXPECT_NE(askError(&s, "critical(pos(_, 1))").find("not sufficiently instantiated"), std::string::npos);
  // Outside a cycle there is no snapshot: an existence error, not a crash.
  EXPECT_NE(askError(nullptr, "now(T)").find("context_snapshot"), std::string::npos);
}

// ---- loading --------------------------------------------------------------------------------

TEST(Loading, EveryShippedRuleFileLoadsClean) {
  Reasoner reasoner(PrologEnvironment::runtime());
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kShipped)) {
    if (entry.path().extension() != ".pl") continue;
    ++files;
    auto r = reasoner.lint(entry.path());
    EXPECT_TRUE(r.ok) << entry.path();
    for (const auto& d : r.diagnostics) ADD_FAILURE() << d.format();
  }
  EXPECT_GE(files, 2);
}

TEST(Loading, ARefusedDirectiveDoesNotRunAndIsReportedAtItsLine) {
  Reasoner reasoner(PrologEnvironment::runtime());
  auto r = reasoner.load(kRules / "halt_directive.pl");  // :- initialization(halt).
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].line, 1);
  EXPECT_NE(r.diagnostics[0].message.find("directive not allowed"), std::string::npos);
  EXPECT_TRUE(reasoner.rulesFile().empty());  // nothing was put in force; and we are still here
}

TEST(Loading, BrokenFileReportsEachErrorWithItsLine) {
  Reasoner reasoner(PrologEnvironment::runtime());
  auto r = reasoner.lint(kRules / "broken.pl");
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.errors(), 2);
  EXPECT_EQ(r.diagnostics[0].format(), (kRules / "broken.pl").string() +
                                           ":2: syntax error: operator expected (a missing comma, or an unknown operator?)");
  EXPECT_EQ(r.diagnostics[1].line, 4);
  EXPECT_NE(r.diagnostics[1].message.find("hugeVictWeight is not a value of vict_weight"), std::string::npos);
}

TEST(Loading, AFailedReloadKeepsTheRulesInForce) {
  Reasoner reasoner(PrologEnvironment::runtime());
  ASSERT_TRUE(reasoner.load(kRules / "a.pl").ok);
  auto gen = reasoner.generation();
  auto s = exampleSnapshot();
  EXPECT_EQ(reasoner.evaluate(s).symbol("max_speed"), "highSpeed");
  EXPECT_FALSE(reasoner.load(kRules / "broken.pl").ok);
  EXPECT_FALSE(reasoner.load(kRules / "halt_directive.pl").ok);
  EXPECT_FALSE(reasoner.load(kRules / "no_such_file.pl").ok);
  EXPECT_EQ(reasoner.generation(), gen);
  EXPECT_EQ(reasoner.rulesFile(), kRules / "a.pl");
  auto d = reasoner.evaluate(s);
  EXPECT_EQ(d.symbol("max_speed"), "highSpeed");
  EXPECT_EQ(d.symbol("mob_weight"), "lowMobWeight");
  ASSERT_TRUE(reasoner.load(kRules / "b.pl").ok);
  EXPECT_EQ(reasoner.evaluate(s).symbol("max_speed"), "lowSpeed");
}

// ---- evaluation -----------------------------------------------------------------------------

TEST(Evaluation, DecisionsCarryTcdNumbersAndTheDecidingRule) {
  Reasoner reasoner(PrologEnvironment::runtime());
  ASSERT_TRUE(reasoner.load(kRules / "a.pl").ok);
  auto d = reasoner.evaluate(exampleSnapshot());
  EXPECT_EQ(d.numeric("max_speed"), 1.0);
  EXPECT_EQ(d.ruleOf(*d.find("max_speed")), (kRules / "a.pl").string() + ":2");
  EXPECT_EQ(d.symbol("max_jog"), "mediumJog");  // no rule: the schema's default
  EXPECT_EQ(d.ruleOf(*d.find("max_jog")), "default");
  EXPECT_EQ(d.numeric("motion_planner"), std::nullopt);  // categorical
  EXPECT_EQ(d.params.size(), reasoner.schema()->cycleParams().size());
}

TEST(Evaluation, ShippedContextRulesOnTheExampleSnapshot) {
  Reasoner reasoner(PrologEnvironment::runtime());
  ASSERT_TRUE(reasoner.load(kShipped / "context.pl").ok);
  auto d = reasoner.evaluate(exampleSnapshot(), {true, true});
  EXPECT_EQ(d.symbol("max_speed"), "lowSpeed");  // the next waypoint is in hard mobility
  EXPECT_EQ(d.symbol("motion_planner"), "finePlanner");
  EXPECT_EQ(d.symbol("vict_weight"), "nullVictWeight");
  EXPECT_EQ(d.symbol("multi_photo"), "on");
  EXPECT_NE(d.find("max_speed")->bindings.find("'Next'=pos(26.0,17.5)"), std::string::npos);
  ASSERT_EQ(d.frontiers.size(), 3u);
  auto inv = [&](int id) { return d.value(*d.frontierDecision(id, "invalidate_frontier")).symbol; };
  EXPECT_EQ(inv(7), "false");  // easy mobility
  EXPECT_EQ(inv(8), "true");   // hard mobility
  EXPECT_EQ(inv(9), "true");   // critical
}

TEST(Evaluation, AnExceptionInARuleIsATypedErrorNamingTheRule) {
  Reasoner reasoner(PrologEnvironment::runtime());
  ASSERT_TRUE(reasoner.load(kRules / "throws.pl").ok);
  try {
    reasoner.evaluate(exampleSnapshot());
    FAIL() << "expected a CycleError";
  } catch (const CycleError& e) {
    EXPECT_EQ(e.kind(), CycleError::Kind::RuleException);
    EXPECT_EQ(e.where(), (kRules / "throws.pl").string() + ":3");
    EXPECT_NE(std::string(e.what()).find("Arithmetic: `foo/0' is not a function"), std::string::npos)
        << e.what();
  }
}

TEST(Evaluation, ARunawayRuleIsStoppedByTheInferenceLimit) {
  Reasoner reasoner(PrologEnvironment::runtime(), {10000, 5.0});
  ASSERT_TRUE(reasoner.load(kRules / "loop.pl").ok);
  try {
    reasoner.evaluate(exampleSnapshot());
    FAIL() << "expected a CycleError";
  } catch (const CycleError& e) {
    EXPECT_EQ(e.kind(), CycleError::Kind::InferenceLimit);
    EXPECT_EQ(e.where(), (kRules / "loop.pl").string() + ":4");
    EXPECT_NE(std::string(e.what()).find("10000 inferences"), std::string::npos);
  }
}

TEST(Evaluation, UnboundedRecursionIsStoppedNotACrash) {
  Reasoner reasoner(PrologEnvironment::runtime(), {100000000, 20.0});
  ASSERT_TRUE(reasoner.load(kRules / "recursion.pl").ok);
  // Either the stack limit (a resource error) or the inference limit stops it first.
  EXPECT_THROW(reasoner.evaluate(exampleSnapshot()), CycleError);
  // The engine is usable afterwards.
  ASSERT_TRUE(reasoner.load(kRules / "a.pl").ok);
  EXPECT_EQ(reasoner.evaluate(exampleSnapshot()).symbol("max_speed"), "highSpeed");
}

TEST(Evaluation, TheWallClockBackstopStopsASlowRule) {
  Reasoner reasoner(PrologEnvironment::runtime(), {100000000, 0.2});
  ASSERT_TRUE(reasoner.load(kRules / "slow.pl").ok);
  try {
    reasoner.evaluate(exampleSnapshot());
    FAIL() << "expected a CycleError";
  } catch (const CycleError& e) {
    EXPECT_EQ(e.kind(), CycleError::Kind::TimeLimit) << e.what();
    EXPECT_EQ(e.where(), (kRules / "slow.pl").string() + ":3");
  }
}

TEST(Loading, ARuleThatKeepsStateIsRefused) {
  Reasoner reasoner(PrologEnvironment::runtime());
  auto r = reasoner.lint(kRules / "stateful.pl");
  EXPECT_FALSE(r.ok);
  bool found = false;
  for (const auto& d : r.diagnostics)
    found = found || (d.line == 3 && d.message.find("changes state between cycles") != std::string::npos);
  EXPECT_TRUE(found);
}

TEST(Loading, TrustedRulesLiftTheRestrictionsButNotTheDirectiveAllowList) {
  ReasonerOptions trusted;
  trusted.trusted_rules = true;
  Reasoner reasoner(PrologEnvironment::runtime(), trusted);
  EXPECT_TRUE(reasoner.lint(kRules / "stateful.pl").ok);
  EXPECT_TRUE(reasoner.lint(kRules / "sleepy.pl").ok);
  EXPECT_FALSE(reasoner.lint(kRules / "halt_directive.pl").ok);  // directives are never run
  Reasoner restricted(PrologEnvironment::runtime());
  EXPECT_FALSE(restricted.lint(kRules / "stateful.pl").ok);
}

TEST(Loading, ARuleThatSleepsIsRefused) {
  Reasoner reasoner(PrologEnvironment::runtime());
  auto r = reasoner.lint(kRules / "sleepy.pl");
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.errors(), 1);
  EXPECT_NE(r.diagnostics[0].message.find("sleep/1 blocks the context loop"), std::string::npos);
}

TEST(Evaluation, AFailedCycleKeepsThePreviousDecisionsInForce) {
  Reasoner reasoner(PrologEnvironment::runtime());
  ASSERT_TRUE(reasoner.load(kRules / "throws_late.pl").ok);
  std::vector<std::string> logged;
  reasoner.onCycleError([&](const std::string& m) { logged.push_back(m); });
  auto s = exampleSnapshot();
  s.time_s = 50;
  auto first = reasoner.cycle(s);
  ASSERT_TRUE(first.ok);
  EXPECT_EQ(first.decisions.symbol("max_speed"), "lowSpeed");
  s.time_s = 150;  // now the first rule raises
  auto second = reasoner.cycle(s);
  EXPECT_FALSE(second.ok);
  EXPECT_EQ(second.decisions.params, first.decisions.params);
  EXPECT_DOUBLE_EQ(second.decisions.time_s, 50);  // the whole previous cycle, not a mix
  EXPECT_NE(second.error.find("throws_late.pl:2"), std::string::npos) << second.error;
  ASSERT_EQ(logged.size(), 1u);
  EXPECT_EQ(reasoner.current().params, first.decisions.params);
}

TEST(Evaluation, NoRulesLoadedIsATypedError) {
  Reasoner reasoner(PrologEnvironment::runtime());
  try {
    reasoner.evaluate(exampleSnapshot());
    FAIL();
  } catch (const CycleError& e) {
    EXPECT_EQ(e.kind(), CycleError::Kind::NoRules);
  }
}

TEST(Evaluation, ManyExplainedCyclesAndQueriesDoNotExhaustPrologsStringBuffers) {
  // Text read back from Prolog outside a foreign predicate must not stay on SWI-Prolog's
  // buffer stack: 9.0.4 aborts the process with "Too many stacked strings" after ~10^5 of them.
  Reasoner reasoner(PrologEnvironment::runtime());
  ASSERT_TRUE(reasoner.load(kShipped / "context.pl").ok);
  auto s = exampleSnapshot();
  for (int i = 0; i < 200000; ++i) {
    auto d = reasoner.evaluate(s, {true, true, true});
    ASSERT_FALSE(d.find("max_speed")->bindings.empty());
  }
  for (int i = 0; i < 50000; ++i) ASSERT_EQ(ask(s, "now(T)"), Strings{"T = 312.0"});
}

// ---- concurrency ----------------------------------------------------------------------------

TEST(Concurrency, TwoThreadsQueryWhileAThirdReloads) {
  Reasoner reasoner(PrologEnvironment::runtime());
  ASSERT_TRUE(reasoner.load(kRules / "a.pl").ok);
  const auto snapshot = exampleSnapshot();
  std::atomic<bool> stop{false};
  std::atomic<int> evaluations{0}, mixed{0}, errors{0};
  auto query = [&] {
    while (!stop) {
      try {
        auto d = reasoner.evaluate(snapshot);
        const auto& speed = d.symbol("max_speed");
        const auto& weight = d.symbol("mob_weight");
        // Each cycle sees one whole rule set: A (high, low) or B (low, high), never a mix.
        bool a = speed == "highSpeed" && weight == "lowMobWeight";
        bool b = speed == "lowSpeed" && weight == "highMobWeight";
        if (!a && !b) ++mixed;
        ++evaluations;
      } catch (...) {
        ++errors;
      }
    }
  };
  std::thread t1(query), t2(query);
  int reloads = 0, refused = 0;
  for (int i = 0; i < 60; ++i) {
    const char* file = i % 3 == 0 ? "a.pl" : i % 3 == 1 ? "broken.pl" : "b.pl";
    if (reasoner.load(kRules / file).ok) ++reloads;
    else ++refused;
  }
  stop = true;
  t1.join();
  t2.join();
  EXPECT_EQ(reloads, 40);
  EXPECT_EQ(refused, 20);
  EXPECT_GT(evaluations.load(), 0);
  EXPECT_EQ(mixed.load(), 0);
  EXPECT_EQ(errors.load(), 0);
}
