# Renders the same frames of a scene twice and requires byte-identical datasets.
#   EXE    the halfdr binary
#   SCENE  the scene file
#   WORK   a scratch directory
file(REMOVE_RECURSE "${WORK}")
foreach(run a b)
  execute_process(COMMAND "${EXE}" render --scene "${SCENE}" --out "${WORK}/${run}" --frames 133:137
                  RESULT_VARIABLE exit_code ERROR_VARIABLE err OUTPUT_QUIET)
  if(NOT exit_code EQUAL 0)
    message(FATAL_ERROR "render ${run} failed (${exit_code}): ${err}")
  endif()
endforeach()
file(GLOB_RECURSE files RELATIVE "${WORK}/a" "${WORK}/a/*")
list(LENGTH files count)
if(count LESS 80)
  message(FATAL_ERROR "only ${count} files rendered")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/same_files.cmake)
same_files("${WORK}/a" "${WORK}/b" "${files}" "differs between two renders of the same scene")
message("${count} files identical")
