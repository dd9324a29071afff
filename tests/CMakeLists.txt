find_package(GTest REQUIRED)
include(GoogleTest)

# ctxsar_test(name SOURCES ... LINKS ... [LABELS ...]): a gtest binary with the test data folders
# compiled in (BT.CPP's BT_TEST_FOLDER), discovered into CTest test by test.
function(ctxsar_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINKS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINKS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/
  target_compile_definitions(${name} PRIVATE
    CTXSAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CTXSAR_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  ctxsar_target_defaults(${name})
  if(ARG_LABELS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS "${ARG_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

foreach(layer core world context experiment robot sim mission scenario live)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${layer}/CMakeLists.txt)
    add_subdirectory(unit/${layer})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()

# The optional conformance stage: other projects' files (tests/conformance/CMakeLists.txt).
add_subdirectory(conformance)

# plunit tests of the shipped rule files, run through `ctxsar rules test`.
if(EXISTS ${PROJECT_SOURCE_DIR}/prolog/tests/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/prolog/tests ${CMAKE_CURRENT_BINARY_DIR}/prolog_tests)
endif()

# The exported package config works for a robot project (find_package(ctxsar)).
add_test(NAME cmake_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cmake_consumer -P ${PROJECT_SOURCE_DIR}/tests/cmake_consumer/run.cmake)
set_tests_properties(cmake_consumer PROPERTIES TIMEOUT 600)

# The command line's exit codes and outputs.
add_subdirectory(cli)
# The scenario suite (tests/scenarios/*.yaml, docs/scenarios.md).
add_subdirectory(scenarios)

# The soak test (a separate target) and its smoke run.
add_subdirectory(soak)
