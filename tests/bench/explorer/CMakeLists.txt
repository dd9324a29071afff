# ctxsar_explorer_bench: costs of the mapping S modules (frontier detection on a whole arena,
# scan matching, scan integration). Medians are recorded in docs/mapping.md.
if(TARGET ctxsar_robot)
  add_executable(ctxsar_explorer_bench explorer_bench.cpp)
  target_link_libraries(ctxsar_explorer_bench PRIVATE ctxsar::robot benchmark::benchmark benchmark::benchmark_main)
  ctxsar_target_defaults(ctxsar_explorer_bench)
endif()
