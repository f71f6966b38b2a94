# Shared by the command-line test scripts: run halfdr as a user would and check what it
# says. Include with include(${CMAKE_CURRENT_LIST_DIR}/cli_support.cmake); EXE is the
# halfdr binary and WORK the working directory.

# Runs halfdr with the arguments in WORK; sets code, out and err in the caller. A crash,
# an uncaught exception or a library assertion on stderr fails the test.
function(halfdr)
  execute_process(COMMAND "${EXE}" ${ARGN} WORKING_DIRECTORY "${WORK}"
                  RESULT_VARIABLE exit_code OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  message("halfdr ${ARGN}: exit ${exit_code}\nstdout:\n${stdout}\nstderr:\n${stderr}")
  foreach(forbidden "terminate called" "Assertion" "internal error" "Segmentation")
    string(FIND "${stderr}" "${forbidden}" bad)
    if(NOT bad EQUAL -1)
      message(FATAL_ERROR "stderr shows \"${forbidden}\"")
    endif()
  endforeach()
  set(code "${exit_code}" PARENT_SCOPE)
  set(out "${stdout}" PARENT_SCOPE)
  set(err "${stderr}" PARENT_SCOPE)
endfunction()

# Every text given must appear in `text`, which is the named stream.
function(expect_in stream text)
  foreach(expected ${ARGN})
    string(FIND "${text}" "${expected}" found)
    if(found EQUAL -1)
      message(FATAL_ERROR "expected on ${stream}: ${expected}")
    endif()
  endforeach()
endfunction()

# The last halfdr call exited 0 and printed every text given on stdout.
macro(expect_success)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "expected exit code 0, got ${code}")
  endif()
  expect_in(stdout "${out}" ${ARGN})
endmacro()

# The last halfdr call exited non-zero (without crashing) and printed every text given on
# stderr.
macro(expect_error)
  if(code EQUAL 0 OR NOT code MATCHES "^[0-9]+$")
    message(FATAL_ERROR "expected a non-zero exit (and no crash), got ${code}")
  endif()
  expect_in(stderr "${err}" ${ARGN})
endmacro()
