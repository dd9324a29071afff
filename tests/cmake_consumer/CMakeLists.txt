# A robot project that uses an installed ctxsar through find_package (OMPL's tests/cmake_export
# pattern): configured and built by the CTest test cmake_consumer against a fresh install.
cmake_minimum_required(VERSION 3.22)
project(ctxsar_consumer LANGUAGES CXX)
find_package(ctxsar REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ctxsar::context)
target_compile_definitions(consumer PRIVATE CONSUMER_PROLOG_DIR="${ctxsar_PROLOG_DIR}")
