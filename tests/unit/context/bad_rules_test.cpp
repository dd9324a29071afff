// The corpus of bad rule files (tests/data/rules/bad/, docs/reliability.md): each is refused at
// load time with an error at every line marked "% expect: TEXT", nothing it holds runs, and the
// rules in force before the attempt stay in force, deciding exactly as before.

#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/context/snapshot_json.hpp>

#include "support/prolog_environment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

using namespace ctxsar;
using namespace ctxsar::context;
using ctxsar::testing::PrologEnvironment;

namespace {

const std::filesystem::path kBad = CTXSAR_TEST_DATA_DIR "/rules/bad";
const std::filesystem::path kContext = CTXSAR_SOURCE_DIR "/prolog/rules/context.pl";

const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new PrologEnvironment);

ContextSnapshot exampleSnapshot() {
  static const MapLoader loader = cachingMapLoader();
  return loadSnapshotFile(CTXSAR_SOURCE_DIR "/maps/example/snapshot_hard_zone.json", loader);
}

struct Marker {
  int line;
  std::string text;
};

std::vector<Marker> markers(const std::filesystem::path& file) {
  std::vector<Marker> out;
  std::ifstream in(file);
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const auto at = text.find("% expect: ");
    if (at != std::string::npos) out.push_back({line, text.substr(at + 10)});
  }
  return out;
}

std::vector<std::string> corpus() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(kBad))
    if (e.path().extension() == ".pl") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A Reasoner with context.pl in force and its decisions on the example snapshot.
struct GoodState {
  Reasoner reasoner{PrologEnvironment::runtime()};
  ContextSnapshot snapshot = exampleSnapshot();
  Decisions decisions;
  std::uint64_t generation = 0;
  GoodState() {
    EXPECT_TRUE(reasoner.load(kContext).ok);
    decisions = reasoner.evaluate(snapshot);
    generation = reasoner.generation();
  }
  void expectUnchanged() const {
    EXPECT_EQ(reasoner.generation(), generation);
    EXPECT_EQ(reasoner.rulesFile(), kContext);
    const Decisions now = reasoner.evaluate(snapshot);
    EXPECT_EQ(now.params, decisions.params);
    EXPECT_EQ(now.frontiers, decisions.frontiers);
  }
};

class BadRuleFile : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(BadRuleFile, IsRefusedWithEachErrorAtItsLineAndTheRulesInForceStay) {
  const auto file = kBad / GetParam();
  const auto expected = markers(file);
  ASSERT_FALSE(expected.empty()) << file << " has no '% expect:' marker";
  GoodState good;
  const LoadResult r = good.reasoner.load(file);
  EXPECT_FALSE(r.ok);
  for (const auto& m : expected) {
    const bool found =
        std::any_of(r.diagnostics.begin(), r.diagnostics.end(), [&](const Diagnostic& d) {
          return d.severity == Diagnostic::Severity::Error && d.line == m.line &&
                 d.format().rfind(file.string() + ":" + std::to_string(m.line) + ": ", 0) == 0 &&
                 d.message.find(m.text) != std::string::npos;
        });
    EXPECT_TRUE(found) << file.filename().string() << ":" << m.line << ": no error mentioning '"
                       << m.text << "'";
  }
  for (const auto& d : r.diagnostics) {
    if (d.severity != Diagnostic::Severity::Error) continue;
    EXPECT_TRUE(std::any_of(expected.begin(), expected.end(),
                            [&](const Marker& m) { return m.line == d.line; }))
        << "unexpected error: " << d.format();
  }
  good.expectUnchanged();
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadRuleFile, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<std::string>& file) {
                           return std::filesystem::path(file.param).stem().string();
                         });

TEST(BadRuleFiles, NothingTheRefusedFilesHoldHasRun) {
  GoodState good;
  std::filesystem::remove("/tmp/ctxsar_shell_ran");
  std::filesystem::remove("/tmp/ctxsar_written");
  for (const auto& name : corpus()) EXPECT_FALSE(good.reasoner.load(kBad / name).ok) << name;
  EXPECT_FALSE(std::filesystem::exists("/tmp/ctxsar_shell_ran"));
  EXPECT_FALSE(std::filesystem::exists("/tmp/ctxsar_written"));
  good.expectUnchanged();  // and we are still here: halt/0 did not run either
}

TEST(BadRuleFiles, AClauseForAnotherModuleIsNeverAssertedThereAndReloadsStaySound) {
  GoodState good;
  // Loaded again and again in one process, as a reload does: the second load used to crash
  // libswipl (a clause left in `other` whose body ran in the dropped rule module).
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(good.reasoner.load(kBad / "other_module.pl").ok);
  const auto& prolog = PrologEnvironment::runtime();
  EXPECT_TRUE(prolog.query(nullptr, "current_predicate(other:helper/1)").empty());
  EXPECT_TRUE(
      prolog.query(nullptr, "predicate_property(user:portray(_), number_of_clauses(N)), N > 0")
          .empty());
  good.expectUnchanged();
}

TEST(BadRuleFiles, AHugeFileIsRefusedBeforeReading) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "ctxsar_huge_rules.pl";
  {
    std::ofstream out(file);
    const std::string line = "if true then max_speed = lowSpeed.   % padding padding padding\n";
    for (std::size_t written = 0; written < 5'000'000; written += line.size()) out << line;
  }
  GoodState good;
  const LoadResult r = good.reasoner.load(file);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].format().rfind(file.string() + ": the file is ", 0), 0u)
      << r.diagnostics[0].format();
  EXPECT_NE(r.diagnostics[0].message.find("a rule file may hold at most"), std::string::npos);
  good.expectUnchanged();
  std::filesystem::remove(file);
}

TEST(BadRuleFiles, AFileThatIsNotTextIsRefused) {
  GoodState good;
  const LoadResult r = good.reasoner.load(CTXSAR_SOURCE_DIR "/maps/example/occupancy.pgm");
  EXPECT_FALSE(r.ok);
  EXPECT_GE(r.errors(), 1);
  good.expectUnchanged();
}
