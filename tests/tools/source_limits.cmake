# The project's size limits on its own sources: no file of pipeline/, testbench/, server/, sim/ or tools/ over
# MAX_LINES lines (a file that grows past it holds more than one job; split it by job).
#   SOURCE_DIR  the source tree
#   MAX_LINES   the limit (500)
file(GLOB_RECURSE sources RELATIVE "${SOURCE_DIR}"
     "${SOURCE_DIR}/pipeline/*.cpp" "${SOURCE_DIR}/pipeline/*.h"
     "${SOURCE_DIR}/testbench/*.cpp" "${SOURCE_DIR}/testbench/*.h"
     "${SOURCE_DIR}/server/*.cpp" "${SOURCE_DIR}/server/*.h"
     "${SOURCE_DIR}/sim/*.cpp" "${SOURCE_DIR}/sim/*.h"
     "${SOURCE_DIR}/tools/*.cpp" "${SOURCE_DIR}/tools/*.h")
set(too_long "")
list(LENGTH sources count)
foreach(source ${sources})
  # file(STRINGS) drops empty lines; count newlines instead.
  file(READ "${SOURCE_DIR}/${source}" text)
  string(REGEX MATCHALL "\n" newlines "${text}")
  list(LENGTH newlines n)
  if(n GREATER MAX_LINES)
    string(APPEND too_long "  ${source}: ${n} lines\n")
  endif()
endforeach()
if(too_long)
  message(FATAL_ERROR "source files over ${MAX_LINES} lines:\n${too_long}")
endif()
message("${count} source files, none over ${MAX_LINES} lines")
