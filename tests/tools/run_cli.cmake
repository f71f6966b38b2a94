# Runs the halfdr command line once as a user would and checks the outcome.
#   EXE     the halfdr binary
#   ARGS    its arguments, separated by "|"
#   EXPECT  text that must appear: on stderr when FAIL is set, else on stdout
#   FAIL    the command must exit non-zero (and print no stack trace or library assertion)
#   WORK    a scratch working directory, emptied first
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
include(${CMAKE_CURRENT_LIST_DIR}/cli_support.cmake)
string(REPLACE "|" ";" arguments "${ARGS}")
halfdr(${arguments})
if(FAIL)
  expect_error("${EXPECT}")
else()
  expect_success("${EXPECT}")
endif()
