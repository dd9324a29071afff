# ctxsar_elevation_bench: costs of the elevation mapper on the simulator's tilted laser
# (integrate + detectAhead per S step, isCritical, criticalNear). Medians in docs/elevation.md.
if(TARGET ctxsar_robot)
  add_executable(ctxsar_elevation_bench elevation_bench.cpp)
  target_link_libraries(ctxsar_elevation_bench PRIVATE ctxsar::robot benchmark::benchmark benchmark::benchmark_main)
  ctxsar_target_defaults(ctxsar_elevation_bench)
endif()
