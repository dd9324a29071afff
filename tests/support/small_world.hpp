#pragma once
/// @file
/// The small world the whole-mission tests fly: a 60 m arena from the world generator (seed 7,
/// every other option the default's), written into a fresh temporary folder per test process.

#include <ctxsar/sim/world_generator.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>

namespace ctxsar::test {

/// The generator options of the small world; a test may change them (e.g. more victims) first.
inline sim::WorldGeneratorOptions smallWorldOptions() {
  sim::WorldGeneratorOptions o;
  o.seed = 7;
  o.size_m = 60.0;
  return o;
}

/// Creates TMP/ctxsar_<tag>_<pid>/ with the generated world in its `world/` and returns the
/// folder; the test's outputs go beside it, and removeTestFolder() deletes it all.
inline std::filesystem::path makeSmallWorldFolder(const std::string& tag,
                                                  const sim::WorldGeneratorOptions& o = smallWorldOptions()) {
  const auto root = std::filesystem::temp_directory_path() / ("ctxsar_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(root);
  sim::WorldGenerator::write(sim::WorldGenerator(o).generate(), root / "world");
  return root;
}

inline void removeTestFolder(const std::filesystem::path& root) {
  std::error_code ec;  // best effort: a folder left in /tmp is no test failure
  std::filesystem::remove_all(root, ec);
}

}  // namespace ctxsar::test
