# Benchmarks (Google Benchmark). ctxsar_bench measures the context layer; the robot modules'
# benchmarks live in their own folders.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/context_bench.cpp)
  add_executable(ctxsar_bench context_bench.cpp)
  target_link_libraries(ctxsar_bench PRIVATE ctxsar::context benchmark::benchmark)
  target_compile_definitions(ctxsar_bench PRIVATE CTXSAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ctxsar_target_defaults(ctxsar_bench)
endif()
foreach(sub planner explorer elevation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
