# The scenario suite (docs/scenarios.md): one ctest test per scenario file, each a run of
# `ctxsar scenario FILE --junit ...` (exit 0 when every expectation holds).
file(GLOB CTXSAR_SCENARIOS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
foreach(file ${CTXSAR_SCENARIOS})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME scenario_${name}
    COMMAND ctxsar scenario ${file} --junit ${CMAKE_CURRENT_BINARY_DIR}/${name}.junit.xml
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(scenario_${name} PROPERTIES TIMEOUT 600)
endforeach()
