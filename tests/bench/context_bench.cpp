// ctxsar_bench: the context layer's costs, side by side on the same varied snapshots.
//   BM_ContextCycle_Prolog      one full cycle of prolog/rules/context.pl: every parameter,
//                               bounded (inference limit + watchdog), explained (deciding rule),
//                               read back into C++ Decisions
//   BM_ContextCycle_PrologWhy   the same with the condition bindings (--why)
//   BM_ContextCycle_Hardcoded   the same decisions written by hand in C++ (the floor)
//   BM_FrontierQueries_Prolog   invalidate_frontier for 50 frontiers, in one query
//   BM_ForeignCall              one call of mobility(robotPos, M) from Prolog
// Results and ratios: docs/performance.md.

#include <ctxsar/context/reasoner.hpp>

#include "../support/context_fixtures.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>

using namespace ctxsar;
using namespace ctxsar::context;

namespace {

struct Fixture {
  PrologRuntime runtime{[] {
    PrologRuntimeOptions o;
    o.prolog_dir = CTXSAR_SOURCE_DIR "/prolog";
    return o;
  }()};
  Reasoner reasoner{runtime};
  Reasoner free_reasoner{runtime};
  std::shared_ptr<const world::AprioriMap> map = std::make_shared<const world::AprioriMap>(
      world::AprioriMap::load(CTXSAR_SOURCE_DIR "/maps/example/apriori.yaml"));
  std::vector<ContextSnapshot> cycle_snapshots = ctxsar::testing::variedSnapshots(map, 256, 0, 1);
  std::vector<ContextSnapshot> frontier_snapshots = ctxsar::testing::variedSnapshots(map, 64, 50, 2);
  Fixture() {
    if (!reasoner.load(CTXSAR_SOURCE_DIR "/prolog/rules/context.pl").ok) std::abort();
    if (!free_reasoner.load(CTXSAR_SOURCE_DIR "/prolog/rules/context_free.pl").ok) std::abort();
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_ContextCycle_Prolog(benchmark::State& state) {
  auto& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) {
    auto d = f.reasoner.evaluate(f.cycle_snapshots[i++ % f.cycle_snapshots.size()], {false, false, true});
    benchmark::DoNotOptimize(d.params.data());
  }
}
BENCHMARK(BM_ContextCycle_Prolog);

void BM_ContextCycle_PrologWhy(benchmark::State& state) {
  auto& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) {
    auto d = f.reasoner.evaluate(f.cycle_snapshots[i++ % f.cycle_snapshots.size()], {true, false, true});
    benchmark::DoNotOptimize(d.params.data());
  }
}
BENCHMARK(BM_ContextCycle_PrologWhy);

void BM_ContextCycle_Hardcoded(benchmark::State& state) {
  auto& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) {
    auto d = ctxsar::testing::hardcodedContext(f.cycle_snapshots[i++ % f.cycle_snapshots.size()]);
    benchmark::DoNotOptimize(d.params.size());
  }
}
BENCHMARK(BM_ContextCycle_Hardcoded);

void BM_FrontierQueries_Prolog(benchmark::State& state) {
  auto& f = fixture();
  std::size_t i = 0;
  for (auto _ : state) {
    auto d = f.reasoner.evaluate(f.frontier_snapshots[i++ % f.frontier_snapshots.size()], {false, true, false});
    benchmark::DoNotOptimize(d.frontiers.data());
  }
  state.SetItemsProcessed(state.iterations() * 50);  // items/s = frontiers per second
}
BENCHMARK(BM_FrontierQueries_Prolog);

void BM_ForeignCall(benchmark::State& state) {
  // 10000 calls of mobility(robotPos, _) in one query, minus the same loop calling true/0;
  // the counter ns_per_call is the cost of one foreign call from Prolog.
  auto& f = fixture();
  const int calls = 10000;
  const std::string goal = "forall(between(1, " + std::to_string(calls) + ", _), mobility(robotPos, _))";
  const std::string empty = "forall(between(1, " + std::to_string(calls) + ", _), true)";
  const auto& s = f.cycle_snapshots[0];
  double total_ns = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    f.runtime.query(&s, goal, 1, 100000000);
    auto t1 = std::chrono::steady_clock::now();
    f.runtime.query(&s, empty, 1, 100000000);
    auto t2 = std::chrono::steady_clock::now();
    double ns = std::chrono::duration<double, std::nano>((t1 - t0) - (t2 - t1)).count();
    total_ns += ns;
    state.SetIterationTime(ns * 1e-9);
  }
  state.counters["ns_per_call"] = total_ns / static_cast<double>(state.iterations()) / calls;
}
BENCHMARK(BM_ForeignCall)->UseManualTime();

void BM_ContextCycle_PrologNoRules(benchmark::State& state) {
  // context_free.pl: no rules, every parameter from the schema. The bridge's own cost.
  auto& f = fixture();
  for (auto _ : state) {
    auto d = f.free_reasoner.evaluate(f.cycle_snapshots[0], {false, false, true});
    benchmark::DoNotOptimize(d.params.data());
  }
}
BENCHMARK(BM_ContextCycle_PrologNoRules);

}  // namespace

BENCHMARK_MAIN();
