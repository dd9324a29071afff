# The optional conformance stage: ctxsar against other projects' files (nav2's bringup maps and
# their masks), which are not part of this repository. CTXSAR_CONFORMANCE_DIR names the folder
# that holds them (nav2/ under it); the default is where the development machines and CI keep
# them. When it is absent the tests are skipped at run time with the reason (GTEST_SKIP, which
# ctest reports as skipped, never as passed), so a clone of the project alone passes its suite.
#   ctest -L conformance                       runs this stage alone
#   cmake -DCTXSAR_CONFORMANCE_DIR=/my/copy    points it at another copy
set(CTXSAR_CONFORMANCE_DIR "${PROJECT_SOURCE_DIR}/../shared/conformance" CACHE PATH
    "Folder of other projects' files for the optional conformance tests (nav2/ under it)")

if(TARGET ctxsar_sim)
  ctxsar_test(conformance_nav2_test
    SOURCES nav2_map_conformance_test.cpp nav2_world_conformance_test.cpp
    LINKS ctxsar::sim ctxsar::world
    LABELS conformance)
  target_compile_definitions(conformance_nav2_test PRIVATE CTXSAR_CONFORMANCE_DIR="${CTXSAR_CONFORMANCE_DIR}")
endif()
