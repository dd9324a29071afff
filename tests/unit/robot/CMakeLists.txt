# One gtest binary per *_test.cpp of the robot layer.
file(GLOB CTXSAR_ROBOT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET ctxsar_robot)
  foreach(src ${CTXSAR_ROBOT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    ctxsar_test(robot_${name} SOURCES ${src} LINKS ctxsar::robot)
  endforeach()
endif()
# The planners' private nearest-neighbour structure (src/robot/grid_nearest_neighbors.hpp).
if(TARGET robot_grid_nearest_neighbors_test)
  # (ctxsar_ompl_import is local to src/robot; its cache variables are not)
  target_include_directories(robot_grid_nearest_neighbors_test PRIVATE
    ${PROJECT_SOURCE_DIR}/src/robot)
  target_include_directories(robot_grid_nearest_neighbors_test SYSTEM PRIVATE
    ${CTXSAR_OMPL_INCLUDE_DIR})
  target_link_libraries(robot_grid_nearest_neighbors_test PRIVATE ${CTXSAR_OMPL_LIBRARY})
endif()
# The elevation mapper's private OcTree (src/robot/lazy_octree.hpp), against OctoMap's own.
if(TARGET robot_lazy_octree_test)
  find_package(octomap REQUIRED)
  target_include_directories(robot_lazy_octree_test PRIVATE ${PROJECT_SOURCE_DIR}/src/robot)
  target_include_directories(robot_lazy_octree_test SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(robot_lazy_octree_test PRIVATE ${OCTOMAP_LIBRARIES})
endif()
