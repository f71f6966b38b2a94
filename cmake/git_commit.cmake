# Writes OUT, a header with the git commit the source tree SOURCE_DIR is at, for
# halfdr/common/version.h's Commit(): `#define HALFDR_COMMIT "3f2a9c1d0e5b"`, with "-dirty"
# when the checkout has uncommitted changes to tracked files, or "" when SOURCE_DIR is not
# a git checkout (a release tarball) or git is not there. Run at every build (a custom
# target); the file is rewritten only when the commit changed, so nothing else recompiles.
#   cmake -DSOURCE_DIR=... -DOUT=... -P git_commit.cmake
set(commit "")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                  RESULT_VARIABLE failed OUTPUT_VARIABLE head ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT failed)
    set(commit "${head}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE changes ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT changes STREQUAL "")
      string(APPEND commit "-dirty")
    endif()
  endif()
endif()
set(text "// Written by cmake/git_commit.cmake at build time.\n#define HALFDR_COMMIT \"${commit}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
