# The robot's S modules (navigator, mapper, elevation mapper, explorer, victim manager).
# They know nothing about Prolog or rules. Sources are picked up by glob so that modules can be
# added side by side; CONFIGURE_DEPENDS re-globs on every build.
file(GLOB CTXSAR_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# OMPL 1.5 ships variables only, and ${OMPL_LIBRARIES} names boost symlinks that libompl-dev does
# not install (NOTES-deps.md): import libompl.so alone.
find_library(CTXSAR_OMPL_LIBRARY NAMES ompl REQUIRED)
find_path(CTXSAR_OMPL_INCLUDE_DIR ompl/config.h PATH_SUFFIXES ompl-1.5 REQUIRED)
if(NOT TARGET ctxsar_ompl_import)
  add_library(ctxsar_ompl_import UNKNOWN IMPORTED)
  set_target_properties(ctxsar_ompl_import PROPERTIES
    IMPORTED_LOCATION ${CTXSAR_OMPL_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${CTXSAR_OMPL_INCLUDE_DIR})
endif()
find_package(octomap REQUIRED)

if(CTXSAR_ROBOT_SOURCES)
  ctxsar_library(robot
    SOURCES ${CTXSAR_ROBOT_SOURCES}
    PUBLIC_LINKS ctxsar::world ctxsar::core Eigen3::Eigen
    PRIVATE_LINKS ctxsar_ompl_import Boost::boost ${OCTOMAP_LIBRARIES})
  target_include_directories(ctxsar_robot SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
endif()
