# The held-out benchmark (scenes/sweeps/heldout.yaml) as its users run it: `halfdr sweep
# --gate tests/gates/heldout.yaml`, its scenes generated into WORK, the gates on every
# frame's pixels pooled per kind and over all.
#   EXE, WORK   the binary, a scratch directory
#   GRID        the grid file
#   GATE_FILE   the gate file
#   SCENES      where the generated scenes go (kept from run to run, and shared)
#   QUICK       ON: every kind at its first seed, every 240th frame (one per scene), and no
#               gates (their figures are the sampled frames'), for the sanitizer build's time
include(${CMAKE_CURRENT_LIST_DIR}/run_halfdr.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(ENV{HALFDR_GENERATED_SCENES_DIR} "${SCENES}")
set(grid "${GRID}")
set(gates --gate "${GATE_FILE}" --summary "${WORK}/gates.md")
if(QUICK)
  file(READ "${GRID}" text)
  string(REPLACE "every: 60" "every: 240" text "${text}")
  string(REGEX REPLACE "seeds: \\[([0-9]+)[^]]*\\]" "seeds: [\\1]" text "${text}")
  set(grid "${WORK}/heldout_quick.yaml")
  file(WRITE "${grid}" "${text}")
  set(gates "")
endif()
run_halfdr(sweep --grid "${grid}" --out "${WORK}/heldout.jsonl" ${gates})
if(NOT QUICK)
  file(READ "${WORK}/gates.md" table)
  message("${table}")
endif()
