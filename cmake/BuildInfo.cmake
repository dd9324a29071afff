# Run at every build of the ctxsar program (src/app/CMakeLists.txt): writes OUT, the build's
# provenance (ctxsar's version, the source tree's commit and whether tracked files had
# uncommitted changes, the build type, compiler and flags), rewriting it only when it changed, so
# that an unchanged tree recompiles nothing. Without git, or when the source tree is not the top
# of a git checkout (a tarball), the commit is "unknown".
#   cmake -DSOURCE_DIR=... -DOUT=... -DVERSION=... -DBUILD_TYPE=... -DCOMPILER=... -DFLAGS=... -P BuildInfo.cmake
set(commit "unknown")
set(modified "false")
find_package(Git QUIET)
if(GIT_FOUND)
  # Only the source tree's own repository: a tarball unpacked inside another checkout has none.
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse --show-toplevel
    OUTPUT_VARIABLE top RESULT_VARIABLE rc0 OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  file(REAL_PATH "${SOURCE_DIR}" source_real)
  if(rc0 EQUAL 0)
    file(REAL_PATH "${top}" top_real)
  endif()
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} rev-parse HEAD
    OUTPUT_VARIABLE head RESULT_VARIABLE rc OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc0 EQUAL 0 AND rc EQUAL 0 AND top_real STREQUAL source_real)
    set(commit "${head}")
    # Tracked files changed against HEAD (untracked files, such as build folders, do not count).
    # --no-optional-locks: never take index.lock while the developer commits.
    execute_process(COMMAND ${GIT_EXECUTABLE} --no-optional-locks -C ${SOURCE_DIR} status --porcelain
      --untracked-files=no OUTPUT_VARIABLE changes RESULT_VARIABLE rc2 ERROR_QUIET)
    if(rc2 EQUAL 0 AND NOT changes STREQUAL "")
      set(modified "true")
    endif()
  endif()
endif()
string(STRIP "${FLAGS}" FLAGS)
string(REGEX REPLACE "  +" " " FLAGS "${FLAGS}")
string(REPLACE "\\" "\\\\" FLAGS "${FLAGS}")
string(REPLACE "\"" "\\\"" FLAGS "${FLAGS}")
set(text "// Generated at build time by cmake/BuildInfo.cmake: do not edit.
#include \"build_info.hpp\"

namespace ctxsar::app {

experiment::BuildInfo buildInfo() {
  return {\"${VERSION}\", \"${commit}\", ${modified}, \"${BUILD_TYPE}\", \"${COMPILER}\", \"${FLAGS}\"};
}

}  // namespace ctxsar::app
")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
