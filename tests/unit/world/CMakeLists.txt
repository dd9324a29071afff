# One gtest binary per *_test.cpp of the world layer.
file(GLOB CTXSAR_WORLD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${CTXSAR_WORLD_TESTS})
  get_filename_component(name ${src} NAME_WE)
  ctxsar_test(world_${name} SOURCES ${src} LINKS ctxsar::world)
endforeach()
