# One gtest binary per *_test.cpp of the robot layer.
file(GLOB CTXSAR_ROBOT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET ctxsar_robot)
  foreach(src ${CTXSAR_ROBOT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    ctxsar_test(robot_${name} SOURCES ${src} LINKS ctxsar::robot)
  endforeach()
endif()
