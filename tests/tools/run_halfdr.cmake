# run_halfdr(ARGS...): runs ${EXE} with the arguments, prints what it printed, and fails
# the test when it exits non-zero, with its standard error.
function(run_halfdr)
  execute_process(COMMAND "${EXE}" ${ARGN} RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT exit_code EQUAL 0)
    message(FATAL_ERROR "halfdr ${ARGN} failed (${exit_code}): ${err}")
  endif()
endfunction()
