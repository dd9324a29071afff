# The ctxsar command. Each subcommand lives in its own cmd_*.cpp.
file(GLOB CTXSAR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ctxsar ${CTXSAR_APP_SOURCES})
target_link_libraries(ctxsar PRIVATE ctxsar::context CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TARGET ctxsar_experiment)
  target_link_libraries(ctxsar PRIVATE ctxsar::experiment)
endif()
ctxsar_target_defaults(ctxsar)
install(TARGETS ctxsar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
