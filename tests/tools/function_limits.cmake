# No function of the project's sources over MAX_LINES lines, from its first line to its
# closing brace (a function that grows past it does more than one thing; split it by what
# it does). A function is what the code's layout says it is: a definition (a name and its
# parameters) that starts a statement, at any indentation, and ends at the next "}" alone
# at that same indentation. So members defined in a class body count as well as those
# defined outside it; lambdas and local classes inside a function count as its lines.
#   SOURCE_DIR  the source tree
#   MAX_LINES   the limit (80)
if(NOT DEFINED SOURCE_DIR OR NOT DEFINED MAX_LINES)
  message(FATAL_ERROR "function_limits.cmake: -DSOURCE_DIR=... and -DMAX_LINES=... are required")
endif()
file(GLOB_RECURSE sources RELATIVE "${SOURCE_DIR}"
     "${SOURCE_DIR}/pipeline/*.cpp" "${SOURCE_DIR}/testbench/*.cpp" "${SOURCE_DIR}/server/*.cpp" "${SOURCE_DIR}/sim/*.cpp"
     "${SOURCE_DIR}/tools/*.cpp" "${SOURCE_DIR}/pipeline/*.h" "${SOURCE_DIR}/testbench/*.h"
     "${SOURCE_DIR}/server/*.h" "${SOURCE_DIR}/sim/*.h" "${SOURCE_DIR}/tools/*.h")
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
  set(indent "")
  set(starts_statement ON)  # the line before ended a statement, a block or a label
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(in_body)
      if(line STREQUAL "${indent}}")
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
      # A signature: a name followed by its parameters at the start of a statement, not a
      # declaration of a type or a namespace, nor the continuation of a line before it.
      set(starts ${starts_statement})
      if(NOT line MATCHES "^ *$" AND NOT line MATCHES "^ *(//|#)")
        if(line MATCHES "(<semicolon>|[{}:])$")
          set(starts_statement ON)
        else()
          set(starts_statement OFF)
        endif()
      endif()
      if(starts AND line MATCHES "^ *[A-Za-z_][^=]*[A-Za-z0-9_>~]\\(" AND
         NOT line MATCHES "^ *(namespace|struct|class|enum|union|using|typedef|template|extern|static_assert|return)[ <]" AND
         NOT line MATCHES "^ *(if|for|while|switch|catch|else|do|case) " AND
         NOT line MATCHES "\\)<semicolon>$")
        set(start ${number})
        set(indent "")
        if(line MATCHES "^( +)")
          set(indent "${CMAKE_MATCH_1}")
        endif()
        string(REGEX MATCH "[A-Za-z0-9_:~]+\\(" name "${line}")
        string(REPLACE "(" "" name "${name}")
      else()
        continue()
      endif()
    endif()
    # The signature ends at the body's opening brace (or is a declaration after all).
    if(line MATCHES "\\{$" AND NOT line MATCHES "\\{\\}$")
      set(in_body ON)
      set(starts_statement ON)
    elseif(line MATCHES "<semicolon>$" OR line MATCHES "\\{\\}$" OR line MATCHES "}$")
      set(start 0)
      set(starts_statement ON)
    endif()
  endforeach()
endforeach()

set(problems "")
foreach(function IN LISTS over)
  string(MAKE_C_IDENTIFIER "${function}" key)
  string(APPEND problems "  ${function}: ${length_${key}} lines\n")
endforeach()
if(problems)
  message(FATAL_ERROR "functions over ${MAX_LINES} lines (split each by what it does):\n${problems}")
endif()
message("${functions} functions, none over ${MAX_LINES} lines")
