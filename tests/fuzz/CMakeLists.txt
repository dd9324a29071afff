# libFuzzer targets (docs/reliability.md), built with -DCTXSAR_FUZZ=ON and clang:
#   cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCTXSAR_FUZZ=ON
#   cmake --build build-fuzz --target ctxsar_fuzzers
#   build-fuzz/tests/fuzz/fuzz_snapshot -max_total_time=60 <scratch corpus> tests/fuzz/corpus/snapshot
# scripts/dev test --fuzz SECONDS does this for every target. Seeds: tests/fuzz/corpus/<target>/; the
# scenario target's are tests/scenarios/ and tests/data/scenarios/ (no copies).
add_custom_target(ctxsar_fuzzers)
function(ctxsar_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LINKS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LINKS})
  target_compile_definitions(fuzz_${name} PRIVATE CTXSAR_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  ctxsar_target_defaults(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(ctxsar_fuzzers fuzz_${name})
endfunction()

ctxsar_fuzzer(map_yaml LINKS ctxsar::world ctxsar::sim)
ctxsar_fuzzer(map_image LINKS ctxsar::world)
ctxsar_fuzzer(snapshot LINKS ctxsar::context)
ctxsar_fuzzer(rules LINKS ctxsar::context)
ctxsar_fuzzer(scenario LINKS ctxsar::scenario)
