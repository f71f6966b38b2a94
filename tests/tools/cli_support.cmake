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

# read_run_summary(SUMMARY_JSON FRAMES PREFIX): reads what `halfdr run` wrote in its
# summary.json and checks that it adds up: FRAMES frames, and in each the arm pixels are
# more than none and are each one class (green, yellow, orange, red, blue). Sets
# PREFIX_mode, PREFIX_alpha, PREFIX_margin_px and PREFIX_arm_pixels (a list, one per frame)
# in the caller's scope.
function(read_run_summary file frames prefix)
  file(READ "${file}" json)
  string(JSON n GET "${json}" frames)
  string(JSON rows LENGTH "${json}" per_frame)
  if(NOT n EQUAL frames OR NOT rows EQUAL frames)
    message(FATAL_ERROR "${file}: ${n} frames and ${rows} rows of per_frame; expected ${frames}")
  endif()
  set(arm "")
  math(EXPR last "${rows} - 1")
  foreach(i RANGE ${last})
    string(JSON pixels GET "${json}" per_frame ${i} arm_pixels)
    set(sum 0)
    foreach(class green yellow orange red blue)
      string(JSON count GET "${json}" per_frame ${i} ${class})
      math(EXPR sum "${sum} + ${count}")
    endforeach()
    if(NOT pixels GREATER 0 OR NOT sum EQUAL pixels)
      message(FATAL_ERROR "${file}: frame row ${i} has ${pixels} arm pixels and ${sum} in the five classes; "
                          "expected some arm pixels, each in one class")
    endif()
    list(APPEND arm ${pixels})
  endforeach()
  string(JSON mode GET "${json}" mode)
  string(JSON alpha GET "${json}" alpha)
  string(JSON margin GET "${json}" params margin_px)
  set(${prefix}_mode "${mode}" PARENT_SCOPE)
  set(${prefix}_alpha "${alpha}" PARENT_SCOPE)
  set(${prefix}_margin_px "${margin}" PARENT_SCOPE)
  set(${prefix}_arm_pixels "${arm}" PARENT_SCOPE)
endfunction()
