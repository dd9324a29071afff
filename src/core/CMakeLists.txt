add_library(ctxsar_core INTERFACE)
add_library(ctxsar::core ALIAS ctxsar_core)
set_target_properties(ctxsar_core PROPERTIES EXPORT_NAME core)
target_include_directories(ctxsar_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ctxsar_core INTERFACE cxx_std_20)
install(TARGETS ctxsar_core EXPORT ctxsarTargets)
