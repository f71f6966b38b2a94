# decimal_to_integer(NUMBER DIGITS OUT): a non-negative decimal number (JSON's form) times
# 10^DIGITS, truncated, for CMake's math(), which has integers only.
function(decimal_to_integer number digits out)
  if(NOT number MATCHES "^([0-9]+)(\\.([0-9]*))?$")
    message(FATAL_ERROR "not a plain non-negative number: ${number}")
  endif()
  set(whole "${CMAKE_MATCH_1}")
  string(REPEAT "0" ${digits} zeros)
  string(SUBSTRING "${CMAKE_MATCH_3}${zeros}" 0 ${digits} fraction)
  math(EXPR one "1${zeros}")
  math(EXPR value "${whole} * ${one} + 1${fraction} - ${one}")
  set(${out} ${value} PARENT_SCOPE)
endfunction()
