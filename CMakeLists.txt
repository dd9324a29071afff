cmake_minimum_required(VERSION 3.22)
project(ctxsar VERSION 0.1.0 DESCRIPTION "A context layer for robots: embedded SWI-Prolog rules set module parameters" LANGUAGES C CXX)

option(CTXSAR_BUILD_TESTS "Build the unit tests and register them with CTest" ON)
option(CTXSAR_BUILD_BENCH "Build ctxsar_bench (Google Benchmark)" ON)

include(GNUInstallDirs)
include(cmake/CtxsarTargets.cmake)

find_package(SWIPL REQUIRED)            # swipl::libswipl (NOTES-deps: upper case)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)       # header-only: Boost.Math
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# Where the shipped Prolog library, rule sets and maps live, for the build tree and once installed.
set(CTXSAR_SOURCE_PROLOG_DIR "${PROJECT_SOURCE_DIR}/prolog")
set(CTXSAR_INSTALL_PROLOG_DIR "${CMAKE_INSTALL_FULL_DATADIR}/ctxsar/prolog")

add_subdirectory(src/core)
foreach(layer world context experiment robot mission scenario)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${layer}/CMakeLists.txt)
    add_subdirectory(src/${layer})
  endif()
endforeach()
if(EXISTS ${PROJECT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
endif()
add_subdirectory(src/app)

if(CTXSAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(CTXSAR_FUZZ)                         # libFuzzer targets: cmake/CtxsarSanitizers.cmake
  add_subdirectory(tests/fuzz)
endif()

if(CTXSAR_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/bench)
endif()

# ---- install and package config (find_package(ctxsar) from a robot project) ----
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ctxsar DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY prolog/lib prolog/rules DESTINATION ${CMAKE_INSTALL_DATADIR}/ctxsar/prolog)
install(EXPORT ctxsarTargets NAMESPACE ctxsar:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctxsar)
configure_package_config_file(cmake/ctxsarConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ctxsarConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctxsar
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ctxsarConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ctxsarConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ctxsarConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ctxsar)
