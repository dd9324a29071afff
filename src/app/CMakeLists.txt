# The ctxsar command. Each subcommand lives in its own cmd_*.cpp.
file(GLOB CTXSAR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# build_info.cpp: the build's provenance (commit, modified tree, build type, compiler, flags),
# rewritten at every build when it changed (cmake/BuildInfo.cmake); summary.json records it.
set(CTXSAR_BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(build_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}}")
if(CTXSAR_SANITIZE)
  string(APPEND build_flags " -fsanitize=${CTXSAR_SANITIZE}")
endif()
add_custom_target(ctxsar_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CTXSAR_BUILD_INFO_CPP}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" "-DFLAGS=${build_flags}"
          -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${CTXSAR_BUILD_INFO_CPP}
  COMMENT "ctxsar build info"
  VERBATIM)
add_executable(ctxsar ${CTXSAR_APP_SOURCES} ${CTXSAR_BUILD_INFO_CPP})
add_dependencies(ctxsar ctxsar_build_info)
target_include_directories(ctxsar PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # build_info.hpp
target_link_libraries(ctxsar PRIVATE ctxsar::context CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET ctxsar_experiment)
  target_link_libraries(ctxsar PRIVATE ctxsar::experiment ctxsar::experiment_campaign)
endif()
if(TARGET ctxsar_mission)
  target_link_libraries(ctxsar PRIVATE ctxsar::mission ctxsar::scenario)
  target_compile_definitions(ctxsar PRIVATE CTXSAR_APP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
ctxsar_target_defaults(ctxsar)
install(TARGETS ctxsar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
