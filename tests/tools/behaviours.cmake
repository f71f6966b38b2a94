# Behaviours the README promises that no other test runs: the help, render --overwrite, the arm's
# contact warnings, HALFDR_DATA_DIR, rig check --strict, and the sweep's refusals of a level
# listed twice and of results made with other frames.
#   EXE, SCENE (the paper scene), SOURCE (the source tree), WORK
#   OSMESA  OFF in a build without the arm rasterizer: the sweep's run is left out
include(${CMAKE_CURRENT_LIST_DIR}/cli_support.cmake)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

# --help and bare halfdr list every command, each with its line.
foreach(args "--help" "")
  halfdr(${args})
  expect_success()
  foreach(command robot rig orbit demo render run serve record eval sweep report import calibrate texture scene view bench)
    if(NOT out MATCHES "\n  ${command} +[A-Z]")
      message(FATAL_ERROR "halfdr ${args} does not list the command ${command} with its description")
    endif()
  endforeach()
endforeach()

# render into a dataset: refused, then replaced with --overwrite.
halfdr(render --scene "${SCENE}" --frames 130:133 --out ds)
expect_success("wrote 3 frames")
halfdr(render --scene "${SCENE}" --frames 140:141 --out ds)
expect_error("ds: already holds a dataset; choose another directory or overwrite it")
halfdr(render --scene "${SCENE}" --frames 140:141 --out ds --overwrite)
expect_success("wrote 1 frames")
file(GLOB left RELATIVE "${WORK}/ds/frames" "${WORK}/ds/frames/*")
if(NOT left STREQUAL "000140")
  message(FATAL_ERROR "after --overwrite ds/frames holds ${left}; expected only 000140")
endif()

# A post standing on the pile where the gripper comes down (its foot on the top block, at
# z = 0.2 m): the arm hits it, and render says when.
file(READ "${SCENE}" scene)
string(REPLACE "  bodies:\n" "  bodies:\n    - {name: post, box_m: [0.12, 0.12, 0.7], pose: {xyz_m: [0.35, 0.02, 0.55]}, material: debris}\n"
       scene "${scene}")
file(WRITE "${WORK}/post.yaml" "${scene}")
halfdr(render --scene post.yaml --frames 120:150 --every 5 --out post)
expect_success()
expect_in(stderr "${err}" "halfdr: warning: arm link " " hits post from t = ")

# HALFDR_DATA_DIR: the shipped files come from there.
file(COPY "${SOURCE}/scenes/rigs" DESTINATION "${WORK}/data/scenes")
set(ENV{HALFDR_DATA_DIR} "${WORK}/data")
halfdr(rig check)
expect_success("parallel-view: yes")
file(REMOVE_RECURSE "${WORK}/data/scenes/rigs")
halfdr(rig check)
expect_error("${WORK}/data/scenes/rigs/paper_rig.yaml")
unset(ENV{HALFDR_DATA_DIR})

# rig check --strict: a rig that is not parallel-view fails; the paper's passes.
halfdr(rig check "${SOURCE}/scenes/rigs/misaligned_rig.yaml" --strict)
expect_error("misaligned_rig.yaml: the rig is not parallel-view (see above)")
halfdr(rig check "${SOURCE}/scenes/rigs/paper_rig.yaml" --strict)
expect_success("parallel-view: yes")

# The sweep: a noise level listed twice; results made with other frames.
file(WRITE "${WORK}/twice.yaml" "sweep:\n  scenes: [${SCENE}]\n  sensors: [xtion]\n  noise_levels: [1, 2, 1]\n")
halfdr(sweep --grid twice.yaml --list)
expect_error("twice.yaml:4: sweep: noise_levels[2]" "listed twice; give each value once")
if(NOT OSMESA)
  return()
endif()
file(WRITE "${WORK}/grid.yaml" "sweep:\n  scenes: [${SCENE}]\n  sensors: [perfect]\n  frames: \"130:131\"\n")
halfdr(sweep --grid grid.yaml --out r.jsonl)
expect_success("sweep done")
file(WRITE "${WORK}/grid.yaml" "sweep:\n  scenes: [${SCENE}]\n  sensors: [perfect]\n  frames: \"130:132\"\n")
halfdr(sweep --grid grid.yaml --out r.jsonl)
expect_error("r.jsonl:1: run \"" "\" was made with frames ")
