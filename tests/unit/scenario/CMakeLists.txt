# Tests of the scenario layer: the format's parser (errors with file:line), the grid world, the
# runner's exit codes through the command line, and issue 6's fault injection on whole missions.
if(TARGET ctxsar_scenario)
  ctxsar_test(scenario_scenario_test SOURCES scenario_test.cpp LINKS ctxsar::scenario)
  ctxsar_test(scenario_fault_injection_test SOURCES fault_injection_test.cpp
    LINKS ctxsar::scenario nlohmann_json::nlohmann_json)

  # The command's exit codes: 1 with file:line and expected vs got on a failed expectation, 2 on
  # a bad scenario (file:line: what was expected), and the JUnit file.
  set(expect ${PROJECT_SOURCE_DIR}/tests/cli/expect.cmake)
  set(data tests/data/scenarios)
  function(ctxsar_scenario_cli name exit_code pattern)
    string(REPLACE ";" "|" cmd "$<TARGET_FILE:ctxsar>;scenario;${ARGN}")
    add_test(NAME cli_scenario_${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" -DEXIT=${exit_code}
      "-D${pattern}" -DWORKDIR=${PROJECT_SOURCE_DIR} -P ${expect})
  endfunction()
  ctxsar_scenario_cli(wrong_expectation 1
    "STDOUT_HAS=FAIL ${data}/wrong_expectation.yaml:15: expected max_speed = lowSpeed at 2 s, got max_speed = highSpeed \\(rule [^)]*context.pl:108\\)"
    ${data}/wrong_expectation.yaml)
  ctxsar_scenario_cli(wrong_metric 1
    "STDOUT_HAS=wrong_expectation.yaml:16: expected battery < 0.5 at 3 s, got battery = 0.99"
    ${data}/wrong_expectation.yaml)
  ctxsar_scenario_cli(bad_grid_char 2
    "STDERR_HAS=bad_grid_char.yaml:4:.*unknown character 'x' at column 3" ${data}/bad_grid_char.yaml)
  ctxsar_scenario_cli(bad_ragged 2
    "STDERR_HAS=bad_ragged.yaml:5:.*every row must be as long" ${data}/bad_ragged.yaml)
  ctxsar_scenario_cli(bad_unknown_key 2
    "STDERR_HAS=bad_unknown_key.yaml:4:.*durations" ${data}/bad_unknown_key.yaml)
  ctxsar_scenario_cli(bad_event_type 2
    "STDERR_HAS=bad_event_type.yaml:6:.*unknown event type 'meteor_strike'" ${data}/bad_event_type.yaml)
  ctxsar_scenario_cli(bad_param_value 2
    "STDERR_HAS=bad_param_value.yaml:6:.*'warpSpeed' is not a value of max_speed" ${data}/bad_param_value.yaml)
  ctxsar_scenario_cli(bad_start_in_wall 2
    "STDERR_HAS=bad_start_in_wall.yaml:3:.*in a wall" ${data}/bad_start_in_wall.yaml)
  ctxsar_scenario_cli(bad_metric 2
    "STDERR_HAS=bad_metric.yaml:6:.*unknown metric 'happiness'" ${data}/bad_metric.yaml)
  ctxsar_scenario_cli(bad_late_expectation 2
    "STDERR_HAS=bad_late_expectation.yaml:6:.*after the mission's end" ${data}/bad_late_expectation.yaml)
  ctxsar_scenario_cli(bad_yaml_syntax 2
    "STDERR_HAS=bad_yaml_syntax.yaml:[0-9]+" ${data}/bad_yaml_syntax.yaml)
  ctxsar_scenario_cli(missing_file 2 "STDERR_HAS=no_such.yaml" ${data}/no_such.yaml)
  # A bad file among good ones: the good ones still run, the exit is 2, the JUnit has both.
  ctxsar_scenario_cli(junit 2 "STDOUT_HAS=FAIL ${data}/wrong_expectation.yaml"
    ${data}/wrong_expectation.yaml ${data}/bad_metric.yaml --junit ${CMAKE_CURRENT_BINARY_DIR}/cli_junit.xml)
endif()
