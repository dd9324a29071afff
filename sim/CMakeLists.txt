# The simulator (DESIGN §4): ground-truth world, physics, sensors. Sources are picked up by glob
# so that parts can be added side by side; CONFIGURE_DEPENDS re-globs on every build.
# world.cpp reads YAML with the world layer's internal helpers (src/world/yaml_util.hpp).
file(GLOB CTXSAR_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
ctxsar_library(sim
  SOURCES ${CTXSAR_SIM_SOURCES}
  PUBLIC_LINKS ctxsar::world ctxsar::core
  PRIVATE_LINKS yaml-cpp)
target_include_directories(ctxsar_sim PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_subdirectory(tools)
