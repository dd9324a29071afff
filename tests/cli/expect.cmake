# Runs one ctxsar command and checks its exit code and (optionally) its output.
#   -DCMD="exe|arg|..." -DEXIT=N [-DSTDOUT_HAS=text] [-DSTDERR_HAS=text] [-DWORKDIR=dir]
string(REPLACE "|" ";" CMD "${CMD}")
if(NOT DEFINED WORKDIR)
  set(WORKDIR ${CMAKE_CURRENT_LIST_DIR})
endif()
execute_process(COMMAND ${CMD} WORKING_DIRECTORY ${WORKDIR}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL EXIT)
  message(FATAL_ERROR "exit ${rc}, expected ${EXIT}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(DEFINED STDOUT_HAS AND NOT out MATCHES "${STDOUT_HAS}")
  message(FATAL_ERROR "stdout lacks '${STDOUT_HAS}':\n${out}")
endif()
if(DEFINED STDERR_HAS AND NOT err MATCHES "${STDERR_HAS}")
  message(FATAL_ERROR "stderr lacks '${STDERR_HAS}':\n${err}")
endif()
