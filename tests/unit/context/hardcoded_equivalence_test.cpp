// context.pl and its hand-written C++ twin (the benchmark's floor) decide the same on varied
// snapshots, so the benchmark compares like with like.

#include <ctxsar/context/reasoner.hpp>

#include "support/context_fixtures.hpp"
#include "support/prolog_environment.hpp"

#include <gtest/gtest.h>

using namespace ctxsar;
using namespace ctxsar::context;

namespace {
const auto* const kEnv = ::testing::AddGlobalTestEnvironment(new ctxsar::testing::PrologEnvironment);
}

TEST(HardcodedEquivalence, ContextRulesAndTheirCppTwinAgree) {
  Reasoner reasoner(ctxsar::testing::PrologEnvironment::runtime());
  ASSERT_TRUE(reasoner.load(CTXSAR_SOURCE_DIR "/prolog/rules/context.pl").ok);
  auto map = std::make_shared<const world::AprioriMap>(
      world::AprioriMap::load(CTXSAR_SOURCE_DIR "/maps/example/apriori.yaml"));
  auto snapshots = ctxsar::testing::variedSnapshots(map, 2000, 5, 2009);
  std::set<std::string> speeds;
  for (const auto& s : snapshots) {
    auto prolog = reasoner.evaluate(s);
    auto cpp = ctxsar::testing::hardcodedContext(s);
    for (const auto& d : prolog.params) {
      const auto& name = prolog.spec(d).name;
      ASSERT_EQ(prolog.value(d).symbol, cpp.params.at(name))
          << name << " at t=" << s.time_s << " decided by " << prolog.ruleOf(d);
    }
    for (const auto& f : prolog.frontiers)
      ASSERT_EQ(prolog.value(f.decisions.at(0)).symbol, cpp.invalidate_frontier.at(f.frontier_id));
    speeds.insert(prolog.symbol("max_speed"));
  }
  EXPECT_EQ(speeds.size(), 3u);  // the snapshots exercise every speed rule's outcome
}
