# The command line's contracts (DESIGN §5): exit codes 0 / 1 / 2, file:line on stderr, JSON keys.
function(ctxsar_cli_test name exit_code)
  cmake_parse_arguments(ARG "" "STDOUT_HAS;STDERR_HAS" "ARGS" ${ARGN})
  set(defs -DEXIT=${exit_code} -DWORKDIR=${PROJECT_SOURCE_DIR})
  if(ARG_STDOUT_HAS)
    list(APPEND defs "-DSTDOUT_HAS=${ARG_STDOUT_HAS}")
  endif()
  if(ARG_STDERR_HAS)
    list(APPEND defs "-DSTDERR_HAS=${ARG_STDERR_HAS}")
  endif()
  string(REPLACE ";" "|" cmd "$<TARGET_FILE:ctxsar>;${ARG_ARGS}")  # expect.cmake splits on |
  add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
endfunction()

ctxsar_cli_test(lint_shipped_rules 0 ARGS rules lint prolog/rules/context.pl prolog/rules/context_free.pl)
ctxsar_cli_test(lint_broken_rules 1 ARGS rules lint tests/data/rules/broken.pl
  STDERR_HAS "tests/data/rules/broken.pl:2: syntax error")
ctxsar_cli_test(lint_refused_directive 1 ARGS rules lint tests/data/rules/halt_directive.pl
  STDERR_HAS "halt_directive.pl:1: directive not allowed")
ctxsar_cli_test(lint_missing_file 2 ARGS rules lint tests/data/rules/no_such_file.pl)
ctxsar_cli_test(lint_trusted 0 ARGS rules lint --trusted tests/data/rules/stateful.pl)
ctxsar_cli_test(eval_json 0 ARGS rules eval --rules prolog/rules/context.pl --snapshot maps/example/snapshot_hard_zone.json --json
  STDOUT_HAS "\"max_speed\": {\n    \"value\": \"lowSpeed\",\n    \"numeric\": 0.3,")
ctxsar_cli_test(eval_default_rule 0 ARGS rules eval --rules prolog/rules/context_free.pl --snapshot maps/example/snapshot_minimal.json --json
  STDOUT_HAS "\"rule\": \"default\"")
ctxsar_cli_test(eval_why 0 ARGS rules eval --rules prolog/rules/context.pl --snapshot maps/example/snapshot_hard_zone.json --why
  STDOUT_HAS "'Next'=pos\\(26.0,17.5\\)")
ctxsar_cli_test(eval_broken_rules 2 ARGS rules eval --rules tests/data/rules/broken.pl --snapshot maps/example/snapshot_minimal.json
  STDERR_HAS "does not validate")
ctxsar_cli_test(eval_rule_raises 2 ARGS rules eval --rules tests/data/rules/throws.pl --snapshot maps/example/snapshot_minimal.json
  STDERR_HAS "throws.pl:3:")
ctxsar_cli_test(eval_missing_snapshot 2 ARGS rules eval --rules prolog/rules/context.pl --snapshot no_such.json)
ctxsar_cli_test(eval_missing_option 2 ARGS rules eval --rules prolog/rules/context.pl)
ctxsar_cli_test(unknown_command 2 ARGS bogus)
ctxsar_cli_test(help 0 ARGS --help STDOUT_HAS "rules")
ctxsar_cli_test(rules_test_shipped 0 ARGS rules test prolog/tests/context_free.plt STDOUT_HAS "1 passed, 0 failed")

# ctxsar experiment: usage errors (exit 2, before anything runs), and a tiny real campaign.
ctxsar_cli_test(experiment_help 0 ARGS experiment --help STDOUT_HAS "--shard")
ctxsar_cli_test(experiment_zero_runs 2 ARGS experiment --runs 0 STDERR_HAS "expected a positive integer")
ctxsar_cli_test(experiment_bad_duration 2 ARGS experiment --duration -5 STDERR_HAS "expected a positive number")
ctxsar_cli_test(experiment_bad_shard 2 ARGS experiment --shard 3/2 STDERR_HAS "--shard expects I/N")
ctxsar_cli_test(experiment_missing_world 2 ARGS experiment --world tests/data/worlds/no_such
  STDERR_HAS "no_such: no such world folder")
ctxsar_cli_test(experiment_missing_rules 2 ARGS experiment --rules-free tests/data/rules/no_such.pl
  STDERR_HAS "no_such.pl: no such rule file")
ctxsar_cli_test(experiment_merge_without_dirs 2 ARGS experiment merge --out ${CMAKE_CURRENT_BINARY_DIR}/merge_none)
ctxsar_cli_test(experiment_merge_not_an_experiment 2 ARGS experiment merge tests/data --out ${CMAKE_CURRENT_BINARY_DIR}/merge_bad
  STDERR_HAS "no experiment summary")
add_test(NAME cli_experiment_campaign
  COMMAND ${CMAKE_COMMAND} -DCTXSAR=$<TARGET_FILE:ctxsar> -DWORKDIR=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/experiment_campaign -P ${CMAKE_CURRENT_SOURCE_DIR}/experiment_campaign.cmake)
set_tests_properties(cli_experiment_campaign PROPERTIES TIMEOUT 300)
