# Sanitizer and fuzzing builds (docs/reliability.md). Off by default: a plain build is unchanged.
#   -DCTXSAR_SANITIZE=address,undefined   ASan + UBSan on every ctxsar target (gcc or clang)
#   -DCTXSAR_SANITIZE=thread              TSan
#   -DCTXSAR_FUZZ=ON                      the libFuzzer targets of tests/fuzz (clang only); the
#                                         libraries get coverage instrumentation, and ASan+UBSan
#                                         unless CTXSAR_SANITIZE says otherwise
# The flags go on ctxsar's own targets through ctxsar_target_defaults(), never on
# CMAKE_CXX_FLAGS: third-party code (libswipl, libompl, gtest) is not rebuilt, see
# tools/sanitizers/*.supp for what that means.
set(CTXSAR_SANITIZE "" CACHE STRING "Sanitizers for ctxsar's targets: address,undefined or thread")
option(CTXSAR_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(CTXSAR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CTXSAR_FUZZ=ON needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  if(NOT CTXSAR_SANITIZE)
    set(CTXSAR_SANITIZE "address,undefined" CACHE STRING "" FORCE)
  endif()
endif()
if(CTXSAR_SANITIZE MATCHES "thread" AND CTXSAR_SANITIZE MATCHES "address")
  message(FATAL_ERROR "CTXSAR_SANITIZE: thread and address cannot be combined")
endif()

set(CTXSAR_SANITIZE_COMPILE_OPTIONS "")
set(CTXSAR_SANITIZE_LINK_OPTIONS "")
if(CTXSAR_SANITIZE)
  # Frame pointers for readable stacks; UB is an error, not a warning (the test fails).
  list(APPEND CTXSAR_SANITIZE_COMPILE_OPTIONS -fsanitize=${CTXSAR_SANITIZE} -fno-omit-frame-pointer)
  list(APPEND CTXSAR_SANITIZE_LINK_OPTIONS -fsanitize=${CTXSAR_SANITIZE})
  if(CTXSAR_SANITIZE MATCHES "undefined")
    list(APPEND CTXSAR_SANITIZE_COMPILE_OPTIONS -fno-sanitize-recover=undefined)
  endif()
  message(STATUS "ctxsar: sanitizers ${CTXSAR_SANITIZE}")
endif()
if(CTXSAR_FUZZ)
  list(APPEND CTXSAR_SANITIZE_COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()

# ctxsar_sanitize(target): called by ctxsar_target_defaults for every ctxsar target. The link
# options are PUBLIC so that whatever links a sanitized static library gets the runtime.
function(ctxsar_sanitize target)
  if(CTXSAR_SANITIZE_COMPILE_OPTIONS)
    target_compile_options(${target} PRIVATE ${CTXSAR_SANITIZE_COMPILE_OPTIONS})
  endif()
  if(CTXSAR_SANITIZE_LINK_OPTIONS)
    target_link_options(${target} PUBLIC ${CTXSAR_SANITIZE_LINK_OPTIONS})
  endif()
endfunction()
