# A tiny real campaign through the ctxsar binary (2 seed pairs x 20 s on the small test world):
# every output file, resume without re-running, a failing rule set (exit 1, failures listed),
# two shards merged into one report, and a merge of mismatched experiments (exit 2).
#   -DCTXSAR=<binary> -DWORKDIR=<source dir> -DOUT=<scratch folder>
file(REMOVE_RECURSE ${OUT})
set(common experiment --runs 2 --jobs 2 --world tests/data/worlds/small --duration 20)

function(ctxsar expect_rc)
  execute_process(COMMAND ${CTXSAR} ${ARGN} WORKING_DIRECTORY ${WORKDIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "ctxsar ${ARGN}: exit ${rc}, expected ${expect_rc}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

function(expect_files dir)
  foreach(f ${ARGN})
    if(NOT EXISTS ${dir}/${f})
      message(FATAL_ERROR "missing ${dir}/${f}")
    endif()
  endforeach()
endfunction()

function(expect_lines file n)
  file(STRINGS ${file} lines)
  list(LENGTH lines count)
  if(NOT count EQUAL n)
    message(FATAL_ERROR "${file}: ${count} lines, expected ${n}")
  endif()
endfunction()

# 1. The campaign: every file.
ctxsar(0 ${common} --out ${OUT}/full)
expect_files(${OUT}/full runs.csv summary.json report.md campaign.json fig_boxplot.png
  fig_normal_fits.png fig_explored_over_time.png
  runs/context/seed-1/summary.json runs/context/seed-2/summary.json
  runs/context_free/seed-1/summary.json runs/context_free/seed-2/summary.json
  runs/context/seed-1/stderr.log)
expect_lines(${OUT}/full/runs.csv 5)
file(READ ${OUT}/full/summary.json summary)
string(JSON n_c LENGTH "${summary}" systems context runs)
string(JSON n_nc LENGTH "${summary}" systems context_free runs)
string(JSON seed GET "${summary}" systems context runs 1 seed)
string(JSON n_failed LENGTH "${summary}" failed)
if(NOT n_c EQUAL 2 OR NOT n_nc EQUAL 2 OR NOT seed EQUAL 2 OR NOT n_failed EQUAL 0)
  message(FATAL_ERROR "summary.json: ${n_c} + ${n_nc} runs, seed ${seed}, ${n_failed} failed")
endif()
file(READ ${OUT}/full/report.md report)
foreach(text "Table 5 analog" "Table 6 analog" "14 min 20 s" "Checkpoints not reached" "fig_boxplot.png")
  if(NOT report MATCHES "${text}")
    message(FATAL_ERROR "report.md lacks '${text}'")
  endif()
endforeach()

# 2. Resume: nothing is re-run, the finished summaries are untouched.
file(TIMESTAMP ${OUT}/full/runs/context/seed-1/summary.json before "%s")
file(SHA256 ${OUT}/full/runs/context/seed-1/summary.json hash_before)
ctxsar(0 ${common} --out ${OUT}/full)
file(SHA256 ${OUT}/full/runs/context/seed-1/summary.json hash_after)
file(TIMESTAMP ${OUT}/full/runs/context/seed-1/summary.json after "%s")
if(NOT last_err MATCHES "4/4 runs done \\(4 already done before\\)" OR NOT hash_before STREQUAL hash_after
   OR NOT before STREQUAL after)
  message(FATAL_ERROR "resume re-ran finished runs:\n${last_err}")
endif()

# 3. A rule set that does not load: its runs fail, the experiment exits 1 and lists them.
ctxsar(1 ${common} --rules-free tests/data/rules/broken.pl --out ${OUT}/failing)
string(FIND "${last_err}" "failed: context_free seed 1 (exit 2)" at)
if(at EQUAL -1)
  message(FATAL_ERROR "stderr does not list the failed run:\n${last_err}")
endif()
file(READ ${OUT}/failing/summary.json failing)
string(JSON n_failed LENGTH "${failing}" failed)
string(JSON tail GET "${failing}" failed 0 stderr_tail)
if(NOT n_failed EQUAL 2 OR NOT tail MATCHES "broken.pl:2: syntax error")
  message(FATAL_ERROR "summary.json failed: ${n_failed}, tail '${tail}'")
endif()
file(READ ${OUT}/failing/report.md failing_report)
if(NOT failing_report MATCHES "broken.pl:2: syntax error")
  message(FATAL_ERROR "report.md does not list the failure")
endif()

# 4. Two shards and their merge.
ctxsar(0 ${common} --shard 1/2 --out ${OUT}/shard1)
ctxsar(0 ${common} --shard 2/2 --out ${OUT}/shard2)
expect_lines(${OUT}/shard1/runs.csv 3)
ctxsar(0 experiment merge ${OUT}/shard1 ${OUT}/shard2 --out ${OUT}/merged)
expect_lines(${OUT}/merged/runs.csv 5)
expect_files(${OUT}/merged report.md summary.json fig_boxplot.png)

# 5. Experiments with other rules do not merge.
ctxsar(2 experiment merge ${OUT}/shard1 ${OUT}/failing --out ${OUT}/bad_merge)
if(NOT last_err MATCHES "cannot merge: context-free rules differs")
  message(FATAL_ERROR "merge error does not say what differs:\n${last_err}")
endif()
# 6. One table over experiments (the sensitivity study).
execute_process(COMMAND ${CTXSAR} experiment table ${OUT}/full ${OUT}/merged --csv ${OUT}/table.csv
                WORKING_DIRECTORY ${WORKDIR} RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT table MATCHES "\n\\| full \\| `tests/data/worlds/small` \\| 1 \\| 2 \\+ 2 \\|"
   OR NOT table MATCHES "\n\\| merged \\|")
  message(FATAL_ERROR "experiment table: exit ${rc}\n${table}\n${err}")
endif()
expect_lines(${OUT}/table.csv 3)

# 7. A tiny sweep through the real binary, at another hazard scale, laser range and recovery
# period: the generated rule files load, each mission ran with all three, the outputs are there.
ctxsar(0 experiment sweep --param max_speed=lowSpeed,highSpeed --runs 1 --jobs 2
       --world tests/data/worlds/small --duration 20 --hazard-scale 1.5 --sim laser_range_m=12
       --robot navigator.recovery_period_s=2 --out ${OUT}/sweep)
expect_files(${OUT}/sweep sweep.csv sweep_runs.csv sweep.md best.pl rules/lowSpeed.pl
  rules/highSpeed.pl runs/lowSpeed/seed-1/summary.json runs/highSpeed/seed-1/summary.json)
expect_lines(${OUT}/sweep/sweep.csv 3)
file(READ ${OUT}/sweep/runs/highSpeed/seed-1/summary.json child)
string(JSON scale GET "${child}" hazard_scale)
string(JSON range GET "${child}" sim_options laser_range_m)
string(JSON period GET "${child}" robot_options navigator.recovery_period_s)
if(NOT scale EQUAL 1.5 OR NOT range EQUAL 12 OR NOT period EQUAL 2)
  message(FATAL_ERROR "the sweep's mission ran at hazard scale ${scale}, laser range ${range}, recovery period ${period}")
endif()
if(NOT last_err MATCHES "sweep: 2 settings, 2/2 runs done")
  message(FATAL_ERROR "sweep's last line:\n${last_err}")
endif()

# 8. Simulator constants (--sim) through the real binary: each mission ran with them and says so,
# the report names them, and a resume without them is refused.
ctxsar(0 experiment --runs 1 --jobs 2 --world tests/data/worlds/small --duration 10
       --sim laser_beams=91 --sim laser_range_m=8 --out ${OUT}/sim)
foreach(system context context_free)
  file(READ ${OUT}/sim/runs/${system}/seed-1/summary.json child)
  string(JSON beams GET "${child}" sim_options laser_beams)
  string(JSON range GET "${child}" sim_options laser_range_m)
  if(NOT beams EQUAL 91 OR NOT range EQUAL 8)
    message(FATAL_ERROR "${system}'s mission ran with sim_options ${beams}, ${range}")
  endif()
endforeach()
file(READ ${OUT}/sim/report.md report)
if(NOT report MATCHES "`laser_beams=91 laser_range_m=8`")
  message(FATAL_ERROR "report.md does not name the simulator constants:\n${report}")
endif()
ctxsar(2 experiment --runs 1 --jobs 2 --world tests/data/worlds/small --duration 10 --out ${OUT}/sim)
if(NOT last_err MATCHES "sim_options")
  message(FATAL_ERROR "a resume without --sim was not refused for its sim_options:\n${last_err}")
endif()

# 9. Provenance: each mission's summary.json and campaign.json record the build and the SHA-256
# of the files read (checked against CMake's own SHA-256), and the report prints them.
file(READ ${OUT}/full/runs/context/seed-1/summary.json child)
string(JSON commit GET "${child}" provenance commit)
string(JSON world_hash GET "${child}" provenance files "tests/data/worlds/small/world.yaml")
file(SHA256 ${WORKDIR}/tests/data/worlds/small/world.yaml want_hash)
if(NOT commit MATCHES "^([0-9a-f]+|unknown)$" OR NOT world_hash STREQUAL want_hash)
  message(FATAL_ERROR "mission provenance: commit '${commit}', world.yaml ${world_hash}, expected ${want_hash}")
endif()
file(READ ${OUT}/full/campaign.json campaign)
string(JSON campaign_hash GET "${campaign}" provenance files "tests/data/worlds/small/world.yaml")
string(JSON build_type GET "${campaign}" provenance build_type)
if(NOT campaign_hash STREQUAL want_hash OR build_type STREQUAL "")
  message(FATAL_ERROR "campaign.json provenance: ${campaign_hash}, build '${build_type}'")
endif()
file(READ ${OUT}/full/report.md report)
if(NOT report MATCHES "## Provenance" OR NOT report MATCHES "${want_hash}")
  message(FATAL_ERROR "report.md lacks the provenance section or world.yaml's hash:\n${report}")
endif()
file(READ ${OUT}/full/summary.json summary)
string(JSON n_commits LENGTH "${summary}" provenance commits)
if(NOT n_commits EQUAL 1)
  message(FATAL_ERROR "summary.json's provenance lists ${n_commits} commits, expected 1")
endif()

# 10. Robot options (--robot) reach every mission, the report names them, and a resume without
# them is refused.
ctxsar(0 experiment --runs 1 --jobs 2 --world tests/data/worlds/small --duration 10
       --robot navigator.stall_recovery=0 --out ${OUT}/robot)
foreach(system context context_free)
  file(READ ${OUT}/robot/runs/${system}/seed-1/summary.json child)
  string(JSON recovery GET "${child}" robot_options navigator.stall_recovery)
  if(NOT recovery EQUAL 0)
    message(FATAL_ERROR "${system}'s mission ran with robot_options navigator.stall_recovery ${recovery}")
  endif()
endforeach()
file(READ ${OUT}/robot/report.md report)
if(NOT report MATCHES "`navigator.stall_recovery=0`")
  message(FATAL_ERROR "report.md does not name the robot options:\n${report}")
endif()
ctxsar(2 experiment --runs 1 --jobs 2 --world tests/data/worlds/small --duration 10 --out ${OUT}/robot)
if(NOT last_err MATCHES "robot_options")
  message(FATAL_ERROR "a resume without --robot was not refused for its robot_options:\n${last_err}")
endif()

# 11. A third system (--baseline FILE) on the same seeds: its runs, runs.csv rows, summary.json's
# systems and paired.baseline, the report's section. With the context-free rules as the baseline,
# its missions are the context-free ones (same rules, same seeds): equal rows but for wall_s.
ctxsar(0 experiment --runs 2 --jobs 2 --world tests/data/worlds/small --duration 20
       --baseline prolog/rules/context_free.pl --out ${OUT}/baseline)
expect_files(${OUT}/baseline runs/baseline/seed-1/summary.json runs/baseline/seed-2/summary.json)
expect_lines(${OUT}/baseline/runs.csv 7)
file(STRINGS ${OUT}/baseline/runs.csv rows)
foreach(seed 1 2)
  set(nc "")
  set(b "")
  foreach(row ${rows})
    string(REGEX REPLACE ",[^,]*$" "" row_no_wall "${row}")  # wall_s is the last column
    if(row MATCHES "^context_free,${seed},")
      string(REGEX REPLACE "^context_free," "" nc "${row_no_wall}")
    elseif(row MATCHES "^baseline,${seed},")
      string(REGEX REPLACE "^baseline," "" b "${row_no_wall}")
    endif()
  endforeach()
  if(nc STREQUAL "" OR NOT nc STREQUAL b)
    message(FATAL_ERROR "seed ${seed}: the baseline's row '${b}' is not the context-free row '${nc}'")
  endif()
endforeach()
file(READ ${OUT}/baseline/summary.json summary)
string(JSON n_b LENGTH "${summary}" systems baseline runs)
string(JSON against GET "${summary}" paired baseline against)
string(JSON rules_b GET "${summary}" settings rules_baseline)
if(NOT n_b EQUAL 2 OR NOT against STREQUAL "baseline" OR NOT rules_b STREQUAL "prolog/rules/context_free.pl")
  message(FATAL_ERROR "summary.json: ${n_b} baseline runs, paired.baseline against '${against}', rules '${rules_b}'")
endif()
file(READ ${OUT}/baseline/report.md report)
if(NOT report MATCHES "## Against the strongest fixed baseline" OR NOT report MATCHES "\\| baseline rules \\|")
  message(FATAL_ERROR "report.md lacks the baseline section:\n${report}")
endif()
# A resume without the baseline is refused; so is a merge with an experiment without one.
ctxsar(2 experiment --runs 2 --jobs 2 --world tests/data/worlds/small --duration 20 --out ${OUT}/baseline)
if(NOT last_err MATCHES "rules_baseline")
  message(FATAL_ERROR "a resume without --baseline was not refused:\n${last_err}")
endif()
ctxsar(2 experiment merge ${OUT}/baseline ${OUT}/full --out ${OUT}/bad_merge_baseline)
if(NOT last_err MATCHES "cannot merge: baseline rules differs")
  message(FATAL_ERROR "a merge with and without a baseline was not refused:\n${last_err}")
endif()
ctxsar(2 experiment --runs 1 --world tests/data/worlds/small --baseline tests/data/rules/no_such.pl
       --out ${OUT}/no_baseline)
if(NOT last_err MATCHES "no_such.pl: no such rule file \\(--baseline\\)")
  message(FATAL_ERROR "a missing baseline file is not named:\n${last_err}")
endif()

# 12. The robustness study, two constants on the small world: every setting an experiment folder
# whose missions ran with the scaled constant, the outputs written, and a rerun resumes without
# running a mission again.
ctxsar(0 experiment robustness --only com_height_m,victim_detect_max_prob --runs 2 --confirm-runs 2
       --duration 10 --world tests/data/worlds/small --jobs 2 --out ${OUT}/robustness)
expect_files(${OUT}/robustness robustness.md robustness.csv fig_tornado.png
  screen/documented/runs.csv screen/com_height_m.x2/report.md screen/victim_detect_max_prob.div2/runs.csv)
expect_lines(${OUT}/robustness/robustness.csv 6)
file(READ ${OUT}/robustness/screen/com_height_m.div2/runs/context/seed-1/summary.json child)
string(JSON com GET "${child}" sim_options com_height_m)
if(NOT com EQUAL 0.125)
  message(FATAL_ERROR "com_height_m.div2's mission ran with com_height_m ${com}")
endif()
if(NOT last_err MATCHES "left out \\(not physical constants\\):\n  stall_unsolvable_after_s")
  message(FATAL_ERROR "robustness does not print the left-out keys:\n${last_err}")
endif()
file(SHA256 ${OUT}/robustness/screen/documented/runs/context/seed-1/summary.json before)
ctxsar(0 experiment robustness --only com_height_m,victim_detect_max_prob --runs 2 --confirm-runs 2
       --duration 10 --world tests/data/worlds/small --jobs 2 --out ${OUT}/robustness)
file(SHA256 ${OUT}/robustness/screen/documented/runs/context/seed-1/summary.json after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "a rerun of the robustness study ran a finished mission again")
endif()
ctxsar(2 experiment robustness --only stall_unsolvable_after_s --out ${OUT}/robustness_bad)
file(REMOVE_RECURSE ${OUT})
