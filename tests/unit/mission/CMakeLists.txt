# Tests of the mission layer (Td/c, Tc/d, victim manager, whole missions on a small world).
if(TARGET ctxsar_mission)
  ctxsar_test(mission_snapshot_builder_test SOURCES snapshot_builder_test.cpp LINKS ctxsar::mission)
  ctxsar_test(mission_victim_manager_test SOURCES victim_manager_test.cpp LINKS ctxsar::mission)
  ctxsar_test(mission_mission_test SOURCES mission_test.cpp LINKS ctxsar::mission nlohmann_json::nlohmann_json)
endif()
