# One gtest binary per *_test.cpp of the simulator.
file(GLOB CTXSAR_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET ctxsar_sim)
  foreach(src ${CTXSAR_SIM_TESTS})
    get_filename_component(name ${src} NAME_WE)
    ctxsar_test(sim_${name} SOURCES ${src} LINKS ctxsar::sim)
  endforeach()
endif()
