// libFuzzer target: a map or world YAML file (nav2 map, a priori map, world.yaml) through the real
// loaders. The only exception bad input may raise is ctxsar::InputError; anything else escaping
// (YAML::Exception, std::out_of_range, bad_alloc) or a sanitizer report is a finding.
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/world.hpp>
#include <ctxsar/world/apriori_map.hpp>
#include <ctxsar/world/nav2_map.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = ctxsar::fuzz::writeInput("input.yaml", data, size);
  try {
    (void)ctxsar::world::loadNav2Map(file);
  } catch (const ctxsar::InputError&) {
  }
  try {
    (void)ctxsar::world::AprioriMap::load(file);
  } catch (const ctxsar::InputError&) {
  }
  try {
    (void)ctxsar::sim::World::load(file);
  } catch (const ctxsar::InputError&) {
  }
  return 0;
}
