# Tests of the mission layer (Td/c, Tc/d, victim manager, whole missions on a small world).
if(TARGET ctxsar_mission)
  ctxsar_test(mission_snapshot_builder_test SOURCES snapshot_builder_test.cpp LINKS ctxsar::mission)
  ctxsar_test(mission_victim_manager_test SOURCES victim_manager_test.cpp LINKS ctxsar::mission)
  ctxsar_test(mission_mission_test SOURCES mission_test.cpp LINKS ctxsar::mission nlohmann_json::nlohmann_json)
  # The determinism test runs `ctxsar run` twice (one mission per process, DESIGN §1).
  target_compile_definitions(mission_mission_test PRIVATE CTXSAR_BINARY="$<TARGET_FILE:ctxsar>")
  add_dependencies(mission_mission_test ctxsar)
  # The pictures are read back with cairo and checked pixel by pixel.
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  ctxsar_test(mission_map_picture_test SOURCES map_picture_test.cpp LINKS ctxsar::mission PkgConfig::CAIRO)
  ctxsar_test(mission_parameter_timeline_test SOURCES parameter_timeline_test.cpp LINKS ctxsar::mission PkgConfig::CAIRO)
endif()
