// libFuzzer target: a scenario file (docs/scenarios.md) through the real parser, and, when it
// parses and has an inline grid, through the writer of its world folder. The only exception bad
// input may raise is ctxsar::InputError; anything else escaping (YAML::Exception, LogicError from
// a grid the parser let through, std::out_of_range) or a sanitizer report is a finding. The
// mission itself is not run: that is the scenario suite's job, and far too slow per input.
#include <ctxsar/core/error.hpp>
#include <ctxsar/scenario/grid_world.hpp>
#include <ctxsar/scenario/scenario.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ctxsar::fuzz::writeInput("scenario.yaml", data, size);
  try {
    const auto s = ctxsar::scenario::Scenario::load(file);
    if (s.grid && s.start)
      ctxsar::scenario::writeGridWorld(*s.grid, *s.start, ctxsar::fuzz::scratchDir() / "grid");
  } catch (const ctxsar::InputError&) {
  }
  return 0;
}
