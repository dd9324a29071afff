# Scripted simulation tests (docs/scenarios.md): the scenario format, inline grid worlds, the
# runner that checks expectations on a mission, JUnit output. Reads YAML with the world layer's
# internal helpers (src/world/yaml_util.hpp), as the simulator's world loader does.
ctxsar_library(scenario
  SOURCES
    scenario.cpp
    grid_world.cpp
    scenario_runner.cpp
  PUBLIC_LINKS ctxsar::mission ctxsar::sim ctxsar::context ctxsar::core
  PRIVATE_LINKS ctxsar::world yaml-cpp)
target_include_directories(ctxsar_scenario PRIVATE ${PROJECT_SOURCE_DIR}/src)
