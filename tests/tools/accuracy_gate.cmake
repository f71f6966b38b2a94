# Runs halfdr eval on a scene (or on a stereo pair it imports first) and fails when a
# figure is below its gate. The gates are written as a gate file and checked by `halfdr
# gate` (README.md, "Accuracy gates"), as a user's CI checks its own: WORK/gates.yaml,
# WORK/gates.xml (JUnit).
#   EXE, SCENE, WORK, EVERY    the binary, the scene, a scratch directory, the frame step
#   IMPORT                     instead of SCENE: `halfdr import stereo` arguments, separated
#                              by "|"; the dataset is evaluated with --dataset --use-masks
#   ARGS                       more eval arguments, separated by "|" (optional)
#   JSON                       instead of running eval: the eval JSON to gate (e.g. the demo's)
#   FAIL                       ON: expect a gate to fail (the gate file's own tests)
#   GATES                      "mode:key:minimum|..." (or "mode:key:<=maximum") with key precision, recall,
#                              class_c_detection, psnr_db or a dotted path into the mode's
#                              figures (psnr_db_by_true_class.pipeline.a_left_only), or
#                              PATH-PATH for a difference of two; or "mode:beats:method":
#                              the mode's cover PSNR above a baseline's (homography,
#                              inpaint), or "changed:beats:method": the pipeline's cover
#                              PSNR above the method's inside the region that changed since
#                              the past image
#                              A null figure fails its gate unless its reason (under
#                              "absent", README "Undefined figures") says exact, which is
#                              an infinite PSNR, or the gate gives a fourth part, why it may
#                              be undefined there: "mode:key:minimum:WHY". No pixels is
#                              never exact.
include(${CMAKE_CURRENT_LIST_DIR}/run_halfdr.cmake)
string(REPLACE "|" ";" extra "${ARGS}")
if(NOT DEFINED JSON)
  file(REMOVE_RECURSE "${WORK}")
  file(MAKE_DIRECTORY "${WORK}")
  set(JSON "${WORK}/eval.json")
  if(DEFINED IMPORT)
    string(REPLACE "|" ";" import_args "${IMPORT}")
    run_halfdr(import stereo ${import_args} --out "${WORK}/ds")
    set(input --dataset "${WORK}/ds" --use-masks)
  else()
    set(input --scene "${SCENE}" --every ${EVERY})
  endif()
  run_halfdr(eval ${input} --json "${JSON}" ${extra})
endif()
# The gates as a gate file.
string(REPLACE "|" ";" gates "${GATES}")
set(yaml "gates:\n")
foreach(gate ${gates})
  string(REPLACE ":" ";" parts "${gate}")
  list(GET parts 0 mode)
  list(GET parts 1 key)
  list(GET parts 2 value)
  set(entry "")
  if(mode STREQUAL "changed")
    set(entry "figure: changed.psnr_db, beats: ${value}")
  elseif(key STREQUAL "beats")
    set(entry "figure: psnr_db, mode: ${mode}, beats: ${value}")
  elseif(key MATCHES "^([^-]+)-([^-]+)$")
    # PATH-PATH: the first a PSNR of the pipeline, the second the same of another method.
    set(first "${CMAKE_MATCH_1}")
    string(REGEX MATCH "\\.(past_only|homography|inpaint)\\." method "${CMAKE_MATCH_2}")
    string(REPLACE "." "" method "${method}")
    set(entry "figure: ${first}, mode: ${mode}, beats: ${method}, by: ${value}")
  elseif(value MATCHES "^<=(.*)$")
    set(entry "figure: ${key}, mode: ${mode}, max: ${CMAKE_MATCH_1}")
  else()
    set(entry "figure: ${key}, mode: ${mode}, min: ${value}")
  endif()
  list(LENGTH parts count)
  if(count GREATER 3)
    list(GET parts 3 why)
    string(APPEND entry ", undefined_ok: \"${why}\"")
  endif()
  string(APPEND yaml "  - {${entry}}\n")
endforeach()
file(WRITE "${WORK}/gates.yaml" "${yaml}")
execute_process(COMMAND "${EXE}" gate --eval "${JSON}" --gate "${WORK}/gates.yaml" --junit "${WORK}/gates.xml"
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(FAIL)
  if(NOT code EQUAL 3)
    message(FATAL_ERROR "expected a gate to fail (exit 3), got ${code}")
  endif()
elseif(NOT code EQUAL 0)
  message(FATAL_ERROR "accuracy gates failed (exit ${code}):\n${out}${err}")
endif()
