# docs/cli.md from the command line's own help: `halfdr --help` and every command's and
# subcommand's, in the order halfdr lists them. The shipped data's directory in a default
# is written as halfdr:// (the name halfdr resolves it from), so the file is the same from
# any checkout.
#   cmake -DEXE=build/bin/halfdr -DSOURCE_DIR=. -DOUT=docs/cli.md -P cmake/cli_reference.cmake
# With -DCHECK=ON it writes nothing and fails when OUT differs from what it would write
# (the CTest docs.cli_reference_is_current).
foreach(var EXE SOURCE_DIR OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "cli_reference.cmake: -D${var}=... is required")
  endif()
endforeach()

set(text "# Command-line reference\n\nGenerated from `halfdr --help` and each command's `--help` by\n`cmake/cli_reference.cmake`; do not edit by hand (the test `docs.cli_reference_is_current`\nfails when it is stale). What each command writes and how it behaves:\n[commands.md](commands.md). Regenerate with\n\n    cmake -DEXE=build/bin/halfdr -DSOURCE_DIR=. -DOUT=docs/cli.md -P cmake/cli_reference.cmake\n")

# The help of `halfdr WORDS...`, appended to text, then each of its subcommands'.
function(describe words)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=HALFDR_DATA_DIR "${EXE}" ${words} --help
                  OUTPUT_VARIABLE help ERROR_VARIABLE error RESULT_VARIABLE code)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "halfdr ${words} --help exited with ${code}: ${error}")
  endif()
  string(REPLACE "${SOURCE_DIR}/" "halfdr://" help "${help}")
  string(REPLACE ";" " " title "halfdr ${words}")
  string(STRIP "${title}" title)
  list(LENGTH words depth)
  if(depth EQUAL 0)
    set(heading "## `halfdr`")
  elseif(depth EQUAL 1)
    set(heading "## `${title}`")
  else()
    set(heading "### `${title}`")
  endif()
  string(APPEND text "\n${heading}\n\n```text\n${help}```\n")
  set(text "${text}" PARENT_SCOPE)
  # The subcommands: the lines of the "Subcommands:" block, a name and its summary.
  string(FIND "${help}" "\nSubcommands:\n" at)
  if(at EQUAL -1)
    return()
  endif()
  math(EXPR at "${at} + 14")
  string(SUBSTRING "${help}" ${at} -1 block)
  string(FIND "${block}" "\n\n" end)
  if(NOT end EQUAL -1)
    string(SUBSTRING "${block}" 0 ${end} block)
  endif()
  string(REGEX MATCHALL "(^|\n)  [a-z][a-z0-9_-]*" names "${block}")
  foreach(name IN LISTS names)
    string(STRIP "${name}" name)
    if(depth EQUAL 0)
      describe("${name}")
    else()
      describe("${words};${name}")
    endif()
    set(text "${text}" PARENT_SCOPE)
  endforeach()
endfunction()

describe("")

if(CHECK)
  file(READ "${OUT}" current)
  if(NOT current STREQUAL text)
    set(new "${CMAKE_CURRENT_BINARY_DIR}/cli.md.new")
    file(WRITE "${new}" "${text}")
    message(FATAL_ERROR "${OUT} is stale: the command line's help has changed. Regenerate it:\n"
                        "  cmake -DEXE=${EXE} -DSOURCE_DIR=<the source tree> -DOUT=docs/cli.md -P cmake/cli_reference.cmake\n"
                        "(what it would write is in ${new})")
  endif()
else()
  file(WRITE "${OUT}" "${text}")
  message("wrote ${OUT}")
endif()
