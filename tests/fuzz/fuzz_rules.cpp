// libFuzzer target: an arbitrary rule file through the real loader (Reasoner::load, which reads
// it term by term in libswipl, validates it and checks it with library(sandbox)); a file that
// loads is then evaluated on a snapshot of the test map. The engine is initialised once per
// process. Neither may crash, hang or escape with anything but a reported error: a failed load
// leaves the rules in force, a failed cycle is a CycleResult with ok == false.
#include <ctxsar/context/prolog_runtime.hpp>
#include <ctxsar/context/reasoner.hpp>
#include <ctxsar/world/apriori_map.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "fuzz_support.hpp"

namespace {

struct Engine {
  ctxsar::context::PrologRuntime runtime;
  ctxsar::context::Reasoner reasoner;
  ctxsar::context::ContextSnapshot snapshot;
  Engine() : reasoner(runtime, options()) {
    snapshot.time_s = 100.0;
    snapshot.map = std::make_shared<ctxsar::world::AprioriMap>(
        ctxsar::world::AprioriMap::load(ctxsar::fuzz::scratchDir() / "apriori_tiny.yaml"));
    snapshot.map_path = snapshot.map->source().string();
    snapshot.robot_pose = {1.5, -1.5, 0.0};
    snapshot.battery = {{90.0, 0.5}, {100.0, 0.15}};
    snapshot.stalls = {{95.0, std::nullopt}};
    snapshot.plan = {{1.5, -1.5}, {2.0, -0.5}};
    snapshot.detections = {{3, {2.0, -1.0}, 1.2}};
    snapshot.current_victim = 3;
    snapshot.critical = {{2.0, -0.5}};
    snapshot.frontiers = {{7, {2.2, -0.2}}, {8, {1.2, -1.8}}};
  }
  static ctxsar::context::ReasonerOptions options() {
    ctxsar::context::ReasonerOptions o;
    o.time_limit_s = 5.0;  // a backstop only: the inference limit is what stops a runaway rule
    return o;
  }
};

Engine& engine() {
  static Engine e;
  return e;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)engine();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto& e = engine();
  const auto file = ctxsar::fuzz::writeInput("input.pl", data, size);
  const auto before = e.reasoner.generation();
  const auto result = e.reasoner.load(file);
  if (!result.ok) {
    if (e.reasoner.generation() != before) {
      std::fprintf(stderr, "a rule file that did not load replaced the rules in force\n");
      std::abort();
    }
    if (result.diagnostics.empty()) {
      std::fprintf(stderr, "a rule file was refused without a diagnostic\n");
      std::abort();
    }
    return 0;
  }
  const auto cycle = e.reasoner.cycle(e.snapshot);
  if (!cycle.ok && cycle.error.empty()) {
    std::fprintf(stderr, "a failed cycle without an error message\n");
    std::abort();
  }
  return 0;
}
