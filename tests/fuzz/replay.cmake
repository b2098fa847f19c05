# Runs a fuzz harness once on every file of a regressions folder (libFuzzer runs the files
# it is given, one after another, and stops at the first that fails).
# cmake -DFUZZER=path -DINPUTS=folder -P replay.cmake
file(GLOB inputs LIST_DIRECTORIES false "${INPUTS}/*")
list(LENGTH inputs count)
if(count EQUAL 0)
  message(STATUS "no regression inputs in ${INPUTS}")
  return()
endif()
execute_process(COMMAND "${FUZZER}" -timeout=60 ${inputs} RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${FUZZER} failed (${status}) on an input of ${INPUTS}")
endif()
message(STATUS "${count} regression inputs of ${INPUTS} pass")
