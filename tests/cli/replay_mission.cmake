# Record and replay through the ctxsar binary: a real 30 s mission replayed with the rules it ran
# reports no difference (exit 0, an empty JSON list); replayed with the context-free rules it
# reports the differences (exit 1), among them t = 0's max_speed (context.pl's easy-zone rule
# against the default).
#   -DCTXSAR=<binary> -DWORKDIR=<source dir> -DOUT=<scratch folder>
file(REMOVE_RECURSE ${OUT})

function(ctxsar expect_rc)
  execute_process(COMMAND ${CTXSAR} ${ARGN} WORKING_DIRECTORY ${WORKDIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "ctxsar ${ARGN}: exit ${rc}, expected ${expect_rc}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

function(expect_out regex)
  if(NOT last_out MATCHES "${regex}")
    message(FATAL_ERROR "stdout lacks '${regex}':\n${last_out}")
  endif()
endfunction()

ctxsar(0 run --duration 30 --rules prolog/rules/context.pl --out ${OUT}/mission)
file(STRINGS ${OUT}/mission/snapshots.jsonl lines)
list(LENGTH lines cycles)
if(cycles LESS 30)
  message(FATAL_ERROR "${OUT}/mission/snapshots.jsonl: ${cycles} lines, expected one per second")
endif()

# The same rules: no difference, on the folder and on the file.
ctxsar(0 replay ${OUT}/mission --rules prolog/rules/context.pl)
expect_out("replayed ${cycles} cycles of .*: [0-9]+ decisions compared, 0 differ")
ctxsar(0 replay ${OUT}/mission/snapshots.jsonl --rules prolog/rules/context.pl --json)
string(JSON n LENGTH "${last_out}" differences)
string(JSON replayed GET "${last_out}" cycles)
if(NOT n EQUAL 0 OR NOT replayed EQUAL cycles)
  message(FATAL_ERROR "same rules: ${n} differences over ${replayed} cycles, expected 0 over ${cycles}:\n${last_out}")
endif()

# The context-free rules: the mission's context.pl decisions differ, from the first cycle.
ctxsar(1 replay ${OUT}/mission --rules prolog/rules/context_free.pl --json)
string(JSON n LENGTH "${last_out}" differences)
if(n EQUAL 0)
  message(FATAL_ERROR "context_free.pl: no difference reported:\n${last_out}")
endif()
set(found FALSE)
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  string(JSON t GET "${last_out}" differences ${i} time)
  string(JSON p GET "${last_out}" differences ${i} param)
  if(t EQUAL 0 AND p STREQUAL "max_speed")
    string(JSON rec GET "${last_out}" differences ${i} recorded)
    string(JSON rep GET "${last_out}" differences ${i} replayed)
    string(JSON rule GET "${last_out}" differences ${i} replayed_rule)
    if(NOT rep STREQUAL "mediumSpeed" OR NOT rule STREQUAL "default" OR rec STREQUAL "mediumSpeed")
      message(FATAL_ERROR "t=0 max_speed: recorded ${rec}, replayed ${rep} (${rule}); expected the default mediumSpeed")
    endif()
    set(found TRUE)
  endif()
endforeach()
if(NOT found)
  message(FATAL_ERROR "context_free.pl: no max_speed difference at t = 0:\n${last_out}")
endif()
