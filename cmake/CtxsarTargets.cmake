# Helpers shared by every ctxsar target: warnings, the language level and (when asked for) the
# sanitizers, per target.
include(${CMAKE_CURRENT_LIST_DIR}/CtxsarSanitizers.cmake)

function(ctxsar_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  endif()
  ctxsar_sanitize(${target})
endfunction()

# ctxsar_library(NAME layer SOURCES ... PUBLIC_LINKS ... PRIVATE_LINKS ...)
# Builds ctxsar_<layer> with the alias ctxsar::<layer>, exported for find_package(ctxsar).
function(ctxsar_library layer)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LINKS;PRIVATE_LINKS" ${ARGN})
  set(target ctxsar_${layer})
  add_library(${target} ${ARG_SOURCES})
  add_library(ctxsar::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LINKS} PRIVATE ${ARG_PRIVATE_LINKS})
  ctxsar_target_defaults(${target})
  install(TARGETS ${target} EXPORT ctxsarTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
