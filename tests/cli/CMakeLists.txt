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
