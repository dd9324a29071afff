#pragma once
/// @file
/// Where a result came from: the build that produced it and the files it read, each with its
/// SHA-256 (as `sha256sum` prints it), so that a reader can tell two missions or two experiments
/// apart, or check that they ran the same code on the same inputs (docs/experiments.md).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace ctxsar::experiment {

/// The build of the program that runs: filled at build time (cmake/BuildInfo.cmake).
struct BuildInfo {
  std::string version;         ///< ctxsar's version, "0.1.0"
  std::string commit;          ///< the source tree's git commit, or "unknown"
  bool tree_modified = false;  ///< tracked files differed from that commit when it was built
  std::string build_type;      ///< CMAKE_BUILD_TYPE, "RelWithDebInfo"
  std::string compiler;        ///< "GNU 12.2.0"
  std::string cxx_flags;       ///< CMAKE_CXX_FLAGS and the build type's flags
};

/// SHA-256 of a file's bytes, 64 lower-case hex digits. Throws ctxsar::InputError naming the file
/// when it cannot be read.
std::string sha256File(const std::filesystem::path& file);

/// The files of a world folder that a mission reads: every regular file directly in it, sorted by
/// name (world.yaml, its layers, the a priori map and its layers); none when `world_dir` is not a
/// folder (whoever loads the world reports that). Files a world.yaml names outside its folder are
/// not among them.
std::vector<std::filesystem::path> worldFiles(const std::filesystem::path& world_dir);

/// {"version", "commit", "tree_modified", "build_type", "compiler", "cxx_flags",
///  "files": {path: sha256, ...}}: `build` and each of `files` (paths as given, normalised) with
///  its
/// SHA-256. Throws ctxsar::InputError when a file cannot be read.
nlohmann::json provenanceJson(const BuildInfo& build,
                              const std::vector<std::filesystem::path>& files);

}  // namespace ctxsar::experiment
