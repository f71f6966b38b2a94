# Runs the halfdr command line once as a user would and checks the outcome.
#   EXE     the halfdr binary
#   ARGS    its arguments, separated by "|"
#   EXPECT  text that must appear: on stderr when FAIL is set, else on stdout
#   FAIL    the command must exit non-zero (and print no stack trace or library assertion)
#   WORK    a scratch working directory, emptied first
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
string(REPLACE "|" ";" arguments "${ARGS}")
execute_process(COMMAND "${EXE}" ${arguments}
                WORKING_DIRECTORY "${WORK}"
                RESULT_VARIABLE exit_code
                OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
message("exit code: ${exit_code}\nstdout:\n${out}\nstderr:\n${err}")
if(FAIL)
  if(exit_code EQUAL 0)
    message(FATAL_ERROR "expected a non-zero exit")
  endif()
  if(NOT exit_code MATCHES "^[0-9]+$")
    message(FATAL_ERROR "the command crashed: ${exit_code}")
  endif()
  set(where "${err}")
else()
  if(NOT exit_code EQUAL 0)
    message(FATAL_ERROR "expected exit code 0")
  endif()
  set(where "${out}")
endif()
string(FIND "${where}" "${EXPECT}" found)
if(found EQUAL -1)
  message(FATAL_ERROR "expected to find: ${EXPECT}")
endif()
foreach(forbidden "terminate called" "Assertion" "internal error" "Segmentation")
  string(FIND "${err}" "${forbidden}" bad)
  if(NOT bad EQUAL -1)
    message(FATAL_ERROR "stderr shows \"${forbidden}\"")
  endif()
endforeach()
