# ctxsar_planner_bench: the navigator's OMPL setups on a 100 m x 100 m rubble grid
# (docs/navigation.md records the medians). find_package(benchmark) is done at top level.
add_executable(ctxsar_planner_bench planner_bench.cpp)
target_link_libraries(ctxsar_planner_bench PRIVATE ctxsar::robot benchmark::benchmark benchmark::benchmark_main)
ctxsar_target_defaults(ctxsar_planner_bench)
