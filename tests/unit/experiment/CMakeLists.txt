# Unit tests of the experiment layer, and a test of the `ctxsar stats` command run as a process.
if(TARGET ctxsar_experiment)
  ctxsar_test(experiment_stats_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/stats_test.cpp
    LINKS ctxsar::experiment)
  ctxsar_test(experiment_paired_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/paired_test.cpp
    LINKS ctxsar::experiment)
  ctxsar_test(experiment_sample_file_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sample_file_test.cpp
    LINKS ctxsar::experiment)
  ctxsar_test(experiment_report_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/report_test.cpp
    LINKS ctxsar::experiment_campaign)
  ctxsar_test(experiment_provenance_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/provenance_test.cpp
    LINKS ctxsar::experiment_campaign)
  ctxsar_test(experiment_campaign_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.cpp
    LINKS ctxsar::experiment_campaign ctxsar::sim)
  ctxsar_test(experiment_condition_table_test
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/condition_table_test.cpp LINKS ctxsar::experiment_campaign)
  if(TARGET ctxsar_context)
    ctxsar_test(experiment_sweep_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.cpp
      LINKS ctxsar::experiment_campaign ctxsar::context)
  endif()
  if(TARGET ctxsar)
    ctxsar_test(experiment_stats_cli_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/stats_cli_test.cpp
      LINKS nlohmann_json::nlohmann_json)
    target_compile_definitions(experiment_stats_cli_test PRIVATE CTXSAR_BINARY="$<TARGET_FILE:ctxsar>")
    add_dependencies(experiment_stats_cli_test ctxsar)
  endif()
endif()
