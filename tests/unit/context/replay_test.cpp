// Replay of a recorded mission (tests/data/replay/mission_30s.jsonl, written by `ctxsar run`)
// with the real embedded SWI-Prolog: the same rules agree, edited rules differ exactly where
// the edit applies, failed cycles keep the previous decisions, bad logs are named file:line.

#include <ctxsar/context/replay.hpp>

#include "support/expect_error.hpp"
#include "support/prolog_environment.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>
#include <utility>

using namespace ctxsar;
using namespace ctxsar::context;
using ctxsar::testing::contains;
using ctxsar::testing::inputError;
using ctxsar::testing::PrologEnvironment;

namespace {

const std::filesystem::path kData = CTXSAR_TEST_DATA_DIR "/replay";
const std::filesystem::path kLog = kData / "mission_30s.jsonl";

const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new PrologEnvironment);

std::vector<std::string> logLines() {
  std::ifstream in(kLog);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<nlohmann::json> logRecords() {
  std::vector<nlohmann::json> out;
  for (const auto& l : logLines()) out.push_back(nlohmann::json::parse(l));
  return out;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// A log written to the test's temp folder, its relative map paths made absolute.
std::filesystem::path writeLog(const std::string& name, const std::vector<std::string>& lines) {
  auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream out(path, std::ios::trunc);
  for (std::string l : lines) {
    for (std::size_t at; (at = l.find("\"../../../")) != std::string::npos;)
      l.replace(at, 10, std::string("\"") + CTXSAR_SOURCE_DIR + "/");
    out << l << "\n";
  }
  return path;
}

struct Fixture {
  Reasoner reasoner{PrologEnvironment::runtime()};
  Replayer replayer{reasoner, cachingMapLoader()};
  explicit Fixture(const std::string& rules_name) {
    auto loaded = reasoner.load(kData / rules_name);
    EXPECT_TRUE(loaded.ok) << rules_name;
  }
};

}  // namespace

TEST(Replay, SameRulesReportNoDifference) {
  Fixture f("context_recorded.pl");
  const ReplayReport& r = f.replayer.replayFile(kLog);
  const auto records = logRecords();
  ASSERT_EQ(records.size(), 31u);
  // Every parameter of every cycle, and invalidate_frontier once per recorded frontier.
  std::size_t expected = 0;
  for (const auto& rec : records) {
    expected += rec["decisions"].size() - 1;
    expected += rec["decisions"]["invalidate_frontier"]["frontiers"].size();
  }
  EXPECT_EQ(r.cycles, 31u);
  EXPECT_EQ(r.compared, expected);
  EXPECT_GT(r.compared, 31u * 14u);  // the log has frontiers
  EXPECT_EQ(r.failed_cycles, 0u);
  EXPECT_TRUE(r.differences.empty())
      << r.differences.front().param << " at t=" << r.differences.front().time_s;
}

TEST(Replay, AnEditedZoneRuleDiffersExactlyWhereTheRecordedRuleDecided) {
  Fixture f("vict_weight_edit.pl");
  const ReplayReport& r = f.replayer.replayFile(kLog);
  // Where the recording's vict_weight came from line 118 (Table 3, easy/easy), and only there.
  std::vector<std::pair<int, double>> expected;
  int line = 0;
  for (const auto& rec : logRecords()) {
    ++line;
    if (endsWith(rec["decisions"]["vict_weight"]["rule"], "context.pl:118"))
      expected.emplace_back(line, rec["snapshot"]["time"].get<double>());
  }
  ASSERT_EQ(expected.size(), 21u);
  ASSERT_EQ(r.differences.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const ReplayDifference& d = r.differences[i];
    EXPECT_EQ(d.line, expected[i].first);
    EXPECT_DOUBLE_EQ(d.time_s, expected[i].second);
    EXPECT_EQ(d.param, "vict_weight");
    EXPECT_FALSE(d.frontier_id.has_value());
    EXPECT_EQ(d.recorded, "highVictWeight");
    EXPECT_EQ(d.replayed, "medVictWeight");
    EXPECT_TRUE(endsWith(d.recorded_rule, "prolog/rules/context.pl:118")) << d.recorded_rule;
    EXPECT_EQ(d.replayed_rule, (kData / "vict_weight_edit.pl").string() + ":118");
  }
  EXPECT_EQ(r.differences.front().time_s, 0.0);
  EXPECT_EQ(r.differences.front().line, 1);
}

TEST(Replay, AnEditedFrontierRuleDiffersPerFrontier) {
  Fixture f("frontier_edit.pl");
  const ReplayReport& r = f.replayer.replayFile(kLog);
  std::set<std::pair<int, int>>
      expected;  // (line, frontier id) the recording invalidated by line 75
  int line = 0;
  for (const auto& rec : logRecords()) {
    ++line;
    for (const auto& fr : rec["decisions"]["invalidate_frontier"]["frontiers"])
      if (endsWith(fr["rule"], "context.pl:75")) expected.emplace(line, fr["id"].get<int>());
  }
  ASSERT_EQ(expected.size(), 49u);
  std::set<std::pair<int, int>> got;
  for (const auto& d : r.differences) {
    ASSERT_TRUE(d.frontier_id.has_value()) << d.param;
    got.emplace(d.line, *d.frontier_id);
    EXPECT_EQ(d.param, "invalidate_frontier");
    EXPECT_EQ(d.recorded, "true");
    EXPECT_EQ(d.replayed, "false");
    EXPECT_EQ(d.replayed_rule, (kData / "frontier_edit.pl").string() + ":75");
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(r.differences.size(), expected.size());
}

TEST(Replay, AFailedCycleKeepsThePreviousDecisionsAsInAMission) {
  Fixture f("throws_at_10.pl");
  std::vector<double> failed_at;
  std::string message;
  f.replayer.onCycleError([&](double t, const std::string& m) {
    failed_at.push_back(t);
    message = m;
  });
  const ReplayReport& r = f.replayer.replayFile(kLog);
  EXPECT_EQ(r.cycles, 31u);
  EXPECT_EQ(r.failed_cycles, 21u);
  ASSERT_EQ(failed_at.size(), 21u);
  EXPECT_EQ(failed_at.front(), 10.0);
  EXPECT_TRUE(contains(message, "throws_at_10.pl:3")) << message;

  const auto records = logRecords();
  // t = 20 (line 21): the cycle failed; t = 9's decisions are in force: max_speed lowSpeed.
  const auto& rec20 = records.at(20)["decisions"];
  ASSERT_EQ(records.at(20)["snapshot"]["time"], 20.0);
  bool found_speed = false;
  for (const auto& d : r.differences) {
    if (d.line != 21 || d.param != "max_speed") continue;
    found_speed = true;
    EXPECT_EQ(d.recorded, rec20["max_speed"]["value"]);
    EXPECT_EQ(d.replayed, "lowSpeed");
    EXPECT_EQ(d.replayed_rule, (kData / "throws_at_10.pl").string() + ":5");
  }
  EXPECT_EQ(found_speed, rec20["max_speed"]["value"] != "lowSpeed");
  // A frontier first seen after t = 9 has no decision in force: the explorer's default (false).
  std::set<int> ids_at_9;
  for (const auto& fr : records.at(9)["decisions"]["invalidate_frontier"]["frontiers"])
    ids_at_9.insert(fr["id"].get<int>());
  int checked = 0;
  for (const auto& fr : rec20["invalidate_frontier"]["frontiers"]) {
    const int id = fr["id"];
    if (ids_at_9.contains(id)) continue;
    const ReplayDifference* diff = nullptr;
    for (const auto& d : r.differences)
      if (d.line == 21 && d.frontier_id == id) diff = &d;
    if (fr["value"] == "false") {
      EXPECT_EQ(diff, nullptr) << "frontier " << id;
    } else {
      ASSERT_NE(diff, nullptr) << "frontier " << id;
      EXPECT_EQ(diff->replayed, "false");
      EXPECT_EQ(diff->replayed_rule, "");
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(Replay, ATruncatedLogNamesTheLineAndKeepsTheLinesBefore) {
  auto lines = logLines();
  std::vector<std::string> cut(lines.begin(), lines.begin() + 5);
  cut.push_back(lines[5].substr(0, lines[5].size() / 2));  // a mission killed while writing
  const auto log = writeLog("truncated.jsonl", cut);
  Fixture f("vict_weight_edit.pl");
  auto e = inputError([&] { f.replayer.replayFile(log); });
  EXPECT_EQ(e.file(), log.string());
  EXPECT_EQ(e.line(), 6);
  EXPECT_TRUE(contains(e.message(), "malformed JSON")) << e.what();
  EXPECT_EQ(f.replayer.report().cycles, 5u);
  EXPECT_EQ(f.replayer.report().differences.size(), 5u);  // t = 0..4 are in the easy/easy zone
}

TEST(Replay, MalformedLinesNameWhatWasExpected) {
  const auto lines = logLines();
  auto errorOf = [&](const std::string& bad) {
    const auto log = writeLog("bad.jsonl", {lines[0], lines[1], bad});
    Fixture f("context_recorded.pl");
    auto e = inputError([&] { f.replayer.replayFile(log); });
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_EQ(f.replayer.report().cycles, 2u);
    return e.message();
  };
  EXPECT_TRUE(contains(errorOf("[1, 2]"),
                       "expected {\"snapshot\": {...}, \"decisions\": {...}}, got [1,2]"));
  EXPECT_TRUE(contains(errorOf("{\"snapshot\": {}}"), "/decisions: missing required key"));
  EXPECT_TRUE(contains(errorOf("{\"snapshot\": {}, \"decisions\": {}, \"extra\": 1}"),
                       "/extra: unknown key"));

  auto record = nlohmann::json::parse(lines[2]);
  auto withSnapshot = [&](const std::string& key, const nlohmann::json& v) {
    auto r = record;
    r["snapshot"][key] = v;
    return r.dump();
  };
  EXPECT_TRUE(contains(errorOf(withSnapshot("robot_pose", {1.0, 2.0})),
                       "/snapshot/robot_pose: expected an array of 3 elements, got 2"));
  EXPECT_TRUE(contains(errorOf(withSnapshot("time", "soon")), "/snapshot/time: expected a number"));
  // Numbers beyond double's range (found by fuzz_snapshot) are malformed JSON, in either half.
  auto overflow = lines[2];
  overflow.replace(overflow.find("\"time\":") + 7, 0, "1e999, \"x\": ");
  EXPECT_TRUE(contains(errorOf(overflow), "malformed JSON")) << errorOf(overflow);
  auto decisionsOverflow = record.dump();
  decisionsOverflow.replace(decisionsOverflow.find("\"decisions\":{") + 13, 0, "\"n\": 1e999, ");
  EXPECT_TRUE(contains(errorOf(decisionsOverflow), "malformed JSON")) << errorOf(decisionsOverflow);

  auto withoutDecision = record;
  withoutDecision["decisions"].erase("max_speed");
  EXPECT_TRUE(contains(errorOf(withoutDecision.dump()), "/decisions/max_speed: missing"));
  auto unknownParam = record;
  unknownParam["decisions"]["max_sped"] = record["decisions"]["max_speed"];
  EXPECT_TRUE(contains(errorOf(unknownParam.dump()), "/decisions/max_sped: unknown parameter"));
  auto numericValue = record;
  numericValue["decisions"]["max_jog"]["value"] = 1.0;
  EXPECT_TRUE(contains(errorOf(numericValue.dump()),
                       "/decisions/max_jog/value: expected a string, got 1.0"));
  auto noFrontiers = record;
  noFrontiers["decisions"]["invalidate_frontier"].erase("frontiers");
  EXPECT_TRUE(
      contains(errorOf(noFrontiers.dump()), "/decisions/invalidate_frontier/frontiers: missing"));
  auto frontierWithoutId = record;
  ASSERT_FALSE(frontierWithoutId["decisions"]["invalidate_frontier"]["frontiers"].empty());
  frontierWithoutId["decisions"]["invalidate_frontier"]["frontiers"][0].erase("id");
  EXPECT_TRUE(contains(errorOf(frontierWithoutId.dump()),
                       "/decisions/invalidate_frontier/frontiers/0/id: missing"));
}

TEST(Replay, BlankLinesAreSkippedAndAnEmptyLogIsBadInput) {
  const auto lines = logLines();
  {
    Fixture f("context_recorded.pl");
    f.replayer.replayFile(writeLog("blank.jsonl", {lines[0], "", "  ", lines[1]}));
    EXPECT_EQ(f.replayer.report().cycles, 2u);
  }
  Fixture f("context_recorded.pl");
  auto e = inputError([&] { f.replayer.replayFile(writeLog("empty.jsonl", {})); });
  EXPECT_EQ(e.line(), 0);
  EXPECT_TRUE(contains(e.message(), "no cycle recorded")) << e.what();
  auto missing = inputError([&] { f.replayer.replayFile(kData / "no_such.jsonl"); });
  EXPECT_TRUE(contains(missing.what(), "no_such.jsonl: cannot open")) << missing.what();
}

TEST(Replay, TheLogIsAFileOrAMissionFolder) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "replay_mission_folder";
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / "snapshots.jsonl");
  auto e = inputError([&] { resolveReplayLog(dir); });
  EXPECT_TRUE(contains(e.message(), "no snapshots.jsonl in this folder")) << e.what();
  std::ofstream(dir / "snapshots.jsonl") << "\n";
  EXPECT_EQ(resolveReplayLog(dir), dir / "snapshots.jsonl");
  EXPECT_EQ(resolveReplayLog(kLog), kLog);
  auto missing = inputError([&] { resolveReplayLog(kData / "no_such.jsonl"); });
  EXPECT_TRUE(contains(missing.message(), "no such file or folder")) << missing.what();
}

TEST(Replay, ARulelessReasonerIsMisuse) {
  Reasoner reasoner(PrologEnvironment::runtime());
  Replayer replayer(reasoner, cachingMapLoader());
  EXPECT_THROW(replayer.replayLine(logLines()[0], "x", 1, kData), LogicError);
}
