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
ctxsar_cli_test(experiment_bad_hazard_scale 2 ARGS experiment --hazard-scale -1 STDERR_HAS "expected a positive number")
ctxsar_cli_test(run_bad_hazard_scale 2 ARGS run --world tests/data/worlds/small --hazard-scale 0
  --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_hazard STDERR_HAS "--hazard-scale must be a positive number")
ctxsar_cli_test(run_sim_unknown_key 2 ARGS run --world tests/data/worlds/small --sim laser_beam=181
  --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_sim STDERR_HAS "unknown simulator constant 'laser_beam' \\(did you mean laser_beams\\?\\)")
ctxsar_cli_test(run_sim_out_of_range 2 ARGS run --world tests/data/worlds/small --sim laser_beams=1
  --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_sim STDERR_HAS "--sim: laser_beams = 1.*expected in \\[2, 4096\\]")
ctxsar_cli_test(run_sim_not_a_number 2 ARGS run --world tests/data/worlds/small --sim laser_range_m=far
  --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_sim STDERR_HAS "expected a finite number for laser_range_m, got 'far'")
ctxsar_cli_test(run_robot_unknown_key 2 ARGS run --world tests/data/worlds/small --robot navigator.stall_recovey=0
  --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_robot STDERR_HAS "unknown robot option 'navigator.stall_recovey' \\(did you mean navigator.stall_recovery\\?\\)")
ctxsar_cli_test(run_robot_switch_not_0_or_1 2 ARGS run --world tests/data/worlds/small --robot navigator.stall_recovery=2
  --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_robot STDERR_HAS "navigator.stall_recovery is a switch: 0 \\(off\\) or 1 \\(on\\), got '2'")
ctxsar_cli_test(run_robot_out_of_range 2 ARGS run --world tests/data/worlds/small --robot navigator.backup_speed_mps=-1
  --out ${CMAKE_CURRENT_BINARY_DIR}/run_bad_robot STDERR_HAS "--robot: navigator.backup_speed_mps must be positive")
ctxsar_cli_test(experiment_robot_unknown_key 2 ARGS experiment --robot stall_recovery=0
  --out ${CMAKE_CURRENT_BINARY_DIR}/experiment_bad_robot STDERR_HAS "unknown robot option 'stall_recovery'")
ctxsar_cli_test(experiment_sim_unknown_key 2 ARGS experiment --sim tilted_beam=46
  --out ${CMAKE_CURRENT_BINARY_DIR}/experiment_bad_sim STDERR_HAS "did you mean tilted_beams")
ctxsar_cli_test(experiment_sweep_without_param 2 ARGS experiment sweep STDERR_HAS "--param is required")
ctxsar_cli_test(experiment_sweep_bad_param 2 ARGS experiment sweep --param max_speed
  --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad STDERR_HAS "--param expects NAME=V1,V2")
ctxsar_cli_test(experiment_sweep_value_outside_domain 2 ARGS experiment sweep --param max_speed=warpSpeed
  --dry-run --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_warp STDERR_HAS "warpSpeed.pl: a generated sweep setting does not load")
ctxsar_cli_test(experiment_sweep_dry_run 0 ARGS experiment sweep --param max_speed=lowSpeed,highSpeed
  --param motion_planner=coarsePlanner,finePlanner --dry-run --world tests/data/worlds/small
  --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_dry STDOUT_HAS "sweep: 4 settings x 4 seeds = 16 missions \\(dry run")
ctxsar_cli_test(experiment_table_not_an_experiment 2 ARGS experiment table tests/data STDERR_HAS "no experiment summary")
add_test(NAME cli_experiment_campaign
  COMMAND ${CMAKE_COMMAND} -DCTXSAR=$<TARGET_FILE:ctxsar> -DWORKDIR=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/experiment_campaign -P ${CMAKE_CURRENT_SOURCE_DIR}/experiment_campaign.cmake)
set_tests_properties(cli_experiment_campaign PROPERTIES TIMEOUT 300)
add_test(NAME cli_experiment_worlds
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/experiment_worlds.sh $<TARGET_FILE:ctxsar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/experiment_worlds)
set_tests_properties(cli_experiment_worlds PROPERTIES TIMEOUT 300 LABELS long)
# scripts/equivalence with both binaries given (no build): its outputs and exit codes.
add_test(NAME cli_equivalence_script
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/equivalence_script.sh $<TARGET_FILE:ctxsar> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/equivalence_script)
set_tests_properties(cli_equivalence_script PROPERTIES TIMEOUT 300 LABELS long)

# ctxsar replay: a recorded 30 s mission (tests/data/replay/) replayed with its own rules, with
# edited rules, truncated and malformed; and a fresh mission recorded and replayed.
set(replay_data tests/data/replay)
ctxsar_cli_test(replay_same_rules 0 ARGS replay ${replay_data}/mission_30s.jsonl --rules ${replay_data}/context_recorded.pl
  STDOUT_HAS "^replayed 31 cycles of tests/data/replay/mission_30s.jsonl with [^:]*: 695 decisions compared, 0 differ\n$")
ctxsar_cli_test(replay_same_rules_json 0 ARGS replay ${replay_data}/mission_30s.jsonl --rules ${replay_data}/context_recorded.pl --json
  STDOUT_HAS "^{\n  \"differences\": \\[\\],\n  \"cycles\": 31,\n  \"compared\": 695,")
ctxsar_cli_test(replay_edited_rule 1 ARGS replay ${replay_data}/mission_30s.jsonl --rules ${replay_data}/vict_weight_edit.pl
  STDOUT_HAS "^t=0.0 vict_weight: recorded highVictWeight \\(context.pl:118\\), replayed medVictWeight \\(vict_weight_edit.pl:118\\)\n.*695 decisions compared, 21 differ\n$")
ctxsar_cli_test(replay_edited_rule_json 1 ARGS replay ${replay_data}/mission_30s.jsonl --rules ${replay_data}/vict_weight_edit.pl --json
  STDOUT_HAS "\"time\": 0.0,\n      \"param\": \"vict_weight\",\n      \"frontier\": null,\n      \"recorded\": \"highVictWeight\",\n      \"replayed\": \"medVictWeight\",\n      \"recorded_rule\": \"[^\"]*prolog/rules/context.pl:118\",\n      \"replayed_rule\": \"tests/data/replay/vict_weight_edit.pl:118\"")
ctxsar_cli_test(replay_edited_frontier_rule 1 ARGS replay ${replay_data}/mission_30s.jsonl --rules ${replay_data}/frontier_edit.pl
  STDOUT_HAS "t=[0-9.]+ invalidate_frontier\\[[0-9]+\\]: recorded true \\(context.pl:75\\), replayed false \\(frontier_edit.pl:75\\)\n.*, 49 differ\n$")
ctxsar_cli_test(replay_failed_cycles 1 ARGS replay ${replay_data}/mission_30s.jsonl --rules ${replay_data}/throws_at_10.pl
  STDOUT_HAS "21 replayed cycles failed" STDERR_HAS "t=10.0: the replayed cycle failed, the previous decisions stay in force: [^\n]*throws_at_10.pl:3")
ctxsar_cli_test(replay_truncated_log 2 ARGS replay ${replay_data}/truncated.jsonl --rules ${replay_data}/vict_weight_edit.pl
  STDOUT_HAS "t=4.0 vict_weight: .*incomplete: replayed 5 cycles"
  STDERR_HAS "truncated.jsonl:6: malformed JSON.*replay stopped at line 6; the 5 good lines before it were replayed")
ctxsar_cli_test(replay_malformed_snapshot_json 2 ARGS replay ${replay_data}/bad_pose.jsonl --rules ${replay_data}/context_recorded.pl --json
  STDOUT_HAS "\"cycles\": 2,.*\"error\": \"tests/data/replay/bad_pose.jsonl:3: /snapshot/robot_pose: expected an array of 3 elements, got 2\""
  STDERR_HAS "bad_pose.jsonl:3: /snapshot/robot_pose: expected an array of 3 elements")
ctxsar_cli_test(replay_broken_rules 2 ARGS replay ${replay_data}/mission_30s.jsonl --rules tests/data/rules/broken.pl
  STDERR_HAS "tests/data/rules/broken.pl:2: syntax error.*does not validate; nothing replayed")
ctxsar_cli_test(replay_missing_rules 2 ARGS replay ${replay_data}/mission_30s.jsonl --rules tests/data/rules/no_such.pl
  STDERR_HAS "no_such.pl: no such rule file")
ctxsar_cli_test(replay_missing_log 2 ARGS replay ${replay_data}/no_such.jsonl --rules prolog/rules/context.pl
  STDERR_HAS "no_such.jsonl: no such file or folder")
ctxsar_cli_test(replay_folder_without_log 2 ARGS replay ${replay_data} --rules prolog/rules/context.pl
  STDERR_HAS "replay: no snapshots.jsonl in this folder")
ctxsar_cli_test(replay_without_rules 2 ARGS replay ${replay_data}/mission_30s.jsonl STDERR_HAS "--rules is required")
ctxsar_cli_test(replay_help 0 ARGS replay --help STDOUT_HAS "0 no difference, 1 differences found, 2 bad input")
add_test(NAME cli_replay_mission
  COMMAND ${CMAKE_COMMAND} -DCTXSAR=$<TARGET_FILE:ctxsar> -DWORKDIR=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/replay_mission -P ${CMAKE_CURRENT_SOURCE_DIR}/replay_mission.cmake)
set_tests_properties(cli_replay_mission PROPERTIES TIMEOUT 300)

# The bad-input corpus through the command line (docs/reliability.md): every refused rule file of
# tests/data/rules/bad/ is a lint failure (exit 1) naming file:line; evaluation that runs away or
# raises, bad snapshots and bad worlds are bad input (exit 2) naming the file and what was expected.
file(GLOB bad_rule_files RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/rules/bad/*.pl)
foreach(f ${bad_rule_files})
  get_filename_component(stem ${f} NAME_WE)
  file(STRINGS ${PROJECT_SOURCE_DIR}/${f} lines)
  set(first 0)
  set(n 0)
  foreach(l IN LISTS lines)      # the first line with a "% expect:" marker
    math(EXPR n "${n} + 1")
    if(first EQUAL 0 AND l MATCHES "% expect: ")
      set(first ${n})
    endif()
  endforeach()
  ctxsar_cli_test(lint_bad_${stem} 1 ARGS rules lint ${f} STDERR_HAS "${f}:${first}: ")
  ctxsar_cli_test(eval_bad_${stem} 2 ARGS rules eval --rules ${f} --snapshot maps/example/snapshot_minimal.json
    STDERR_HAS "${f}:${first}: .*does not validate")
endforeach()
ctxsar_cli_test(eval_rule_loops 2 ARGS rules eval --rules tests/data/rules/loop.pl --snapshot maps/example/snapshot_minimal.json
  STDERR_HAS "loop.pl:4: .*inferences")
ctxsar_cli_test(eval_rule_recurses 2 ARGS rules eval --rules tests/data/rules/recursion.pl --snapshot maps/example/snapshot_minimal.json
  STDERR_HAS "recursion.pl:3: ")
set(snaps tests/data/snapshots)
ctxsar_cli_test(eval_snapshot_malformed 2 ARGS rules eval --rules prolog/rules/context.pl --snapshot ${snaps}/malformed.json
  STDERR_HAS "malformed.json:4: malformed JSON")
ctxsar_cli_test(eval_snapshot_truncated 2 ARGS rules eval --rules prolog/rules/context.pl --snapshot ${snaps}/truncated.json
  STDERR_HAS "truncated.json:4: malformed JSON")
ctxsar_cli_test(eval_snapshot_type_confused 2 ARGS rules eval --rules prolog/rules/context.pl --snapshot ${snaps}/type_confused.json
  STDERR_HAS "type_confused.json:4: /detections/0/id: expected an integer")
ctxsar_cli_test(eval_snapshot_pose_object 2 ARGS rules eval --rules prolog/rules/context.pl --snapshot ${snaps}/pose_object.json
  STDERR_HAS "pose_object.json:3: /robot_pose: expected an array, got {")
ctxsar_cli_test(eval_snapshot_huge_number 2 ARGS rules eval --rules prolog/rules/context.pl --snapshot ${snaps}/huge_number.json
  STDERR_HAS "huge_number.json:1: ")
ctxsar_cli_test(eval_snapshot_bad_map 2 ARGS rules eval --rules prolog/rules/context.pl --snapshot ${snaps}/bad_map.json
  STDERR_HAS "nan_origin.yaml:3: .*finite")
ctxsar_cli_test(run_world_truncated_walls 2 ARGS run --world tests/data/worlds/cli_truncated_walls --duration 1
  STDERR_HAS "truncated.pgm: .*truncated")
ctxsar_cli_test(run_world_nan_origin 2 ARGS run --world tests/data/worlds/cli_nan_origin --duration 1
  STDERR_HAS "cli_nan_origin/world.yaml:5: .*finite")
ctxsar_cli_test(run_world_not_an_image 2 ARGS run --world tests/data/worlds/cli_not_an_image --duration 1
  STDERR_HAS "not_an_image.txt: .*not a readable image")
ctxsar_cli_test(run_bad_rules 2 ARGS run --world tests/data/worlds/small --rules tests/data/rules/bad/halt.pl --duration 1
  STDERR_HAS "halt.pl:2: unsafe call of halt")

# ctxsar run --listen: the Prolog server binds loopback only (docs/live.md).
ctxsar_cli_test(listen_refuses_non_loopback 2 ARGS run --listen 0.0.0.0:0 STDERR_HAS "loopback")

# README's command-line reference against every subcommand's --help (subcommands, long options).
ctxsar_test(cli_readme_reference_test SOURCES readme_reference_test.cpp)
target_compile_definitions(cli_readme_reference_test PRIVATE CTXSAR_BINARY="$<TARGET_FILE:ctxsar>")
add_dependencies(cli_readme_reference_test ctxsar)
