# Runs halfdr eval on a scene (or on a stereo pair it imports first) with a gate file of
# tests/gates, as a user's CI runs its own (docs/commands.md, "halfdr gate"): `eval --gate`,
# or `halfdr gate` on a finished run; the JUnit XML and the Markdown table go to WORK.
#   EXE, WORK                  the binary, a scratch directory
#   GATE_FILE                  the gate file
#   SCENE, EVERY               the scene and the frame step
#   IMPORT                     instead of SCENE: `halfdr import stereo` arguments, separated
#                              by "|"; the dataset is evaluated with --dataset --use-masks
#   ARGS                       more eval arguments, separated by "|" (optional)
#   JSON                       instead of running eval: the eval JSON to gate (e.g. the demo's)
include(${CMAKE_CURRENT_LIST_DIR}/run_halfdr.cmake)
string(REPLACE "|" ";" extra "${ARGS}")
set(reports --junit "${WORK}/gates.xml" --summary "${WORK}/gates.md")
if(DEFINED JSON)
  set(command gate --eval "${JSON}")
else()
  file(REMOVE_RECURSE "${WORK}")
  file(MAKE_DIRECTORY "${WORK}")
  if(DEFINED IMPORT)
    string(REPLACE "|" ";" import_args "${IMPORT}")
    run_halfdr(import stereo ${import_args} --out "${WORK}/ds")
    set(input --dataset "${WORK}/ds" --use-masks)
  else()
    set(input --scene "${SCENE}" --every ${EVERY})
  endif()
  set(command eval ${input} --json "${WORK}/eval.json" ${extra})
endif()
execute_process(COMMAND "${EXE}" ${command} --gate "${GATE_FILE}" ${reports}
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT code EQUAL 0)
  message(FATAL_ERROR "accuracy gates failed (exit ${code}, 3 when a gate fails):\n${out}${err}")
endif()
