# No function of the project's sources over MAX_LINES lines, from its first line to its
# closing brace (a function that grows past it does more than one thing; split it by what
# it does). A function is what the code's layout says it is: a definition that starts in
# the first column (a name and its parameters) and ends at the next "}" alone in the first
# column; lambdas and class members inside it count as its lines.
#   SOURCE_DIR  the source tree
#   MAX_LINES   the limit (80)
#   KNOWN       optional: "file:function" entries still over the limit, each to be split; one
#               that is no longer over it, or is not found, fails the test too
if(NOT DEFINED SOURCE_DIR OR NOT DEFINED MAX_LINES)
  message(FATAL_ERROR "function_limits.cmake: -DSOURCE_DIR=... and -DMAX_LINES=... are required")
endif()
file(GLOB_RECURSE sources RELATIVE "${SOURCE_DIR}"
     "${SOURCE_DIR}/pipeline/*.cpp" "${SOURCE_DIR}/testbench/*.cpp" "${SOURCE_DIR}/server/*.cpp" "${SOURCE_DIR}/sim/*.cpp"
     "${SOURCE_DIR}/tools/*.cpp")
set(over "")
set(functions 0)
foreach(source IN LISTS sources)
  file(READ "${SOURCE_DIR}/${source}" text)
  # One list element per line: the characters CMake lists give meaning to are put aside.
  string(REPLACE ";" "<semicolon>" text "${text}")
  string(REPLACE "[" "<open>" text "${text}")
  string(REPLACE "]" "<close>" text "${text}")
  string(REPLACE "\\" "<backslash>" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(number 0)
  set(start 0)      # the line its signature starts on; 0: not in one
  set(in_body OFF)
  set(name "")
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(in_body)
      if(line STREQUAL "}")
        math(EXPR length "${number} - ${start} + 1")
        math(EXPR functions "${functions} + 1")
        if(length GREATER MAX_LINES)
          list(APPEND over "${source}:${name}")
          string(MAKE_C_IDENTIFIER "${source}:${name}" key)
          set(length_${key} ${length})
        endif()
        set(in_body OFF)
        set(start 0)
      endif()
      continue()
    endif()
    if(start EQUAL 0)
      # A signature: a name in the first column followed by its parameters, not a
      # declaration of a type or a namespace.
      if(line MATCHES "^[A-Za-z_][^=]*[A-Za-z0-9_>~]\\(" AND
         NOT line MATCHES "^(namespace|struct|class|enum|union|using|typedef|template|extern|static_assert|return)[ <]" AND
         NOT line MATCHES "\\)<semicolon>$")
        set(start ${number})
        string(REGEX MATCH "[A-Za-z0-9_:~]+\\(" name "${line}")
        string(REPLACE "(" "" name "${name}")
      else()
        continue()
      endif()
    endif()
    # The signature ends at the body's opening brace (or is a declaration after all).
    if(line MATCHES "\\{$" AND NOT line MATCHES "\\{\\}$")
      set(in_body ON)
    elseif(line MATCHES "<semicolon>$" OR line MATCHES "\\{\\}$" OR line MATCHES "}$")
      set(start 0)
    endif()
  endforeach()
endforeach()

set(problems "")
foreach(function IN LISTS over)
  list(FIND KNOWN "${function}" known)
  if(known EQUAL -1)
    string(MAKE_C_IDENTIFIER "${function}" key)
    string(APPEND problems "  ${function}: ${length_${key}} lines\n")
  endif()
endforeach()
foreach(function IN LISTS KNOWN)
  list(FIND over "${function}" still)
  if(still EQUAL -1)
    string(APPEND problems "  ${function}: listed as over ${MAX_LINES} lines, but it is not (or is gone): take it off the list\n")
  endif()
endforeach()
list(LENGTH over count)
if(problems)
  message(FATAL_ERROR "functions over ${MAX_LINES} lines:\n${problems}")
endif()
message("${functions} functions, ${count} over ${MAX_LINES} lines, each listed to be split")
