#pragma once
// The optional conformance stage: tests against other projects' files (nav2's map-server test
// map, its bringup maps), read from CTXSAR_CONFORMANCE_DIR, a CMake cache variable (default
// ../shared/conformance beside the source tree). A clone of the project alone has no such
// folder: every test of the stage is then skipped at run time, with the reason, and ctest
// reports it as skipped, not passed (tests/conformance/CMakeLists.txt, docs/reliability.md).

#include <gtest/gtest.h>

#include <filesystem>

namespace ctxsar::testing {

/// The folder of another project's files, under CTXSAR_CONFORMANCE_DIR.
inline std::filesystem::path conformanceDir(const char* project) {
  return (std::filesystem::path(CTXSAR_CONFORMANCE_DIR) / project).lexically_normal();
}

/// A fixture whose tests are skipped when `Project::kFolder` is missing under
/// CTXSAR_CONFORMANCE_DIR.
template <class Project>
class ConformanceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::filesystem::path dir = conformanceDir(Project::kFolder);
    if (!std::filesystem::is_directory(dir)) {
      GTEST_SKIP() << "conformance files absent: no folder " << dir.string()
                   << " (set the CMake cache variable CTXSAR_CONFORMANCE_DIR to a copy)";
    }
  }
  static std::filesystem::path files() { return conformanceDir(Project::kFolder); }
};

/// nav2's files (ros-navigation/navigation2: nav2_map_server's test map, nav2_bringup's maps).
struct Nav2Files {
  static constexpr const char* kFolder = "nav2";
};

}  // namespace ctxsar::testing
