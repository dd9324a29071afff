# The soak test (issue 6, docs/reliability.md): hours of simulated time on a live mission with a
# rule reload every few simulated seconds, alternating good and broken files, and concurrent
# loopback queries. Not in the default ctest run (it takes minutes):
#   cmake --build build --target soak          2 simulated hours at 40x (about 3 min)
# A short smoke run of the same driver is a ctest test (label concurrent) so that it cannot rot.
find_package(Threads REQUIRED)
add_executable(ctxsar_soak soak.cpp)
target_link_libraries(ctxsar_soak PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
ctxsar_target_defaults(ctxsar_soak)
target_include_directories(ctxsar_soak PRIVATE ${PROJECT_SOURCE_DIR}/tests)

set(CTXSAR_SOAK_WORLD ${PROJECT_SOURCE_DIR}/tests/data/worlds/small)
add_custom_target(soak
  COMMAND ctxsar_soak --ctxsar $<TARGET_FILE:ctxsar> --world ${CTXSAR_SOAK_WORLD}
          --duration 7200 --realtime 40 --reload-every 5 --out ${CMAKE_CURRENT_BINARY_DIR}/soak
  DEPENDS ctxsar ctxsar_soak
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  USES_TERMINAL
  COMMENT "soak: 2 simulated hours, a rule rewrite every 5 s, loopback queries")

add_test(NAME soak_smoke
  COMMAND ctxsar_soak --ctxsar $<TARGET_FILE:ctxsar> --world ${CTXSAR_SOAK_WORLD}
          --duration 120 --realtime 20 --reload-every 5 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(soak_smoke PROPERTIES LABELS concurrent TIMEOUT 300)
