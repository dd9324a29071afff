# The world layer: grid geometry, nav2 map files, the a priori map (DESIGN §3.1).
# yaml_util / image_io / nav2_yaml are internal headers (not installed); the simulator's world
# loader includes them through ${PROJECT_SOURCE_DIR}/src.
ctxsar_library(world
  SOURCES
    grid.cpp
    nav2_map.cpp
    apriori_map.cpp
    yaml_util.cpp
    image_io.cpp
  PUBLIC_LINKS ctxsar::core
  PRIVATE_LINKS yaml-cpp PkgConfig::STB)
