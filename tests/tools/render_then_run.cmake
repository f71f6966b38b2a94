# Renders a few frames of a scene, then runs the pipeline over the dataset as a user would:
# both modes, the dataset's own masks, a video. Checks that every output is there, that
# each summary adds up, and that the paper run took its mode, alpha and margin.
#   EXE, SCENE, WORK
#   OSMESA  OFF for a build without the arm rasterizer (HALFDR_WITH_OSMESA=OFF): both runs
#           take the dataset's masks, a run from the robot model must say what is missing,
#           and the eval comparison (which needs the model) is left out
file(REMOVE_RECURSE "${WORK}")
function(run_halfdr)
  execute_process(COMMAND "${EXE}" ${ARGN} RESULT_VARIABLE exit_code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT exit_code EQUAL 0)
    message(FATAL_ERROR "halfdr ${ARGN} failed (${exit_code}):\n${out}\n${err}")
  endif()
  message("${out}")
endfunction()
run_halfdr(render --scene "${SCENE}" --out "${WORK}/ds" --frames 134:137)
set(zero_masks "")
if(NOT OSMESA)
  set(zero_masks --use-masks)
  execute_process(COMMAND "${EXE}" run --input "${WORK}/ds" --out "${WORK}/model" RESULT_VARIABLE exit_code ERROR_VARIABLE err)
  if(exit_code EQUAL 0 OR NOT err MATCHES "the arm area needs OSMesa, and this halfdr was built without it")
    message(FATAL_ERROR "halfdr run from the robot model without OSMesa: expected an error saying OSMesa is missing; "
                        "exit ${exit_code}:\n${err}")
  endif()
endif()
run_halfdr(run --input "${WORK}/ds" --out "${WORK}/zero" --video "${WORK}/zero/half_dr.avi" ${zero_masks})
run_halfdr(run --input "${WORK}/ds" --out "${WORK}/paper" --mode paper --use-masks --alpha 0.3 --margin 1)
foreach(file zero/000134_half_dr.png zero/000136_cover.png zero/000135_class.png zero/summary.json zero/half_dr.avi
             paper/000136_half_dr.png paper/summary.json)
  if(NOT EXISTS "${WORK}/${file}")
    message(FATAL_ERROR "${file} was not written")
  endif()
endforeach()
# The paper run took the mode, alpha and margin it was given: its arm areas are the
# dataset's masks grown by a pixel, larger than the zero-crossing run's in every frame.
include(${CMAKE_CURRENT_LIST_DIR}/cli_support.cmake)
read_run_summary("${WORK}/zero/summary.json" 3 zero)
read_run_summary("${WORK}/paper/summary.json" 3 paper)
if(NOT zero_mode STREQUAL "zero-crossing" OR NOT paper_mode STREQUAL "paper" OR NOT paper_alpha EQUAL 0.3
   OR NOT paper_margin_px EQUAL 1 OR NOT zero_margin_px EQUAL 0)
  message(FATAL_ERROR "the runs say mode ${zero_mode} and ${paper_mode}, alpha ${paper_alpha}, margins "
                      "${zero_margin_px} and ${paper_margin_px}; expected zero-crossing and paper, 0.3, 0 and 1")
endif()
foreach(i RANGE 2)
  list(GET zero_arm_pixels ${i} without)
  list(GET paper_arm_pixels ${i} with)
  math(EXPR most "${without} * 115 / 100")
  if(NOT with GREATER without OR with GREATER most)
    message(FATAL_ERROR "frame ${i}: ${with} arm pixels with --margin 1 and ${without} without; expected more, "
                        "by less than 15 %")
  endif()
endforeach()
file(READ "${WORK}/zero/summary.json" summary)
string(JSON frames GET "${summary}" frames)
string(JSON yellow GET "${summary}" class_fractions yellow)
if(NOT frames EQUAL 3)
  message(FATAL_ERROR "summary says ${frames} frames; expected 3")
endif()
message("yellow fraction ${yellow}")
# The video plays at the data's rate: the orbit's 30 Hz here, and a tenth of it for a
# dataset of every 10th frame, in H.264 (.mp4).
string(JSON fps GET "${summary}" video frames_per_s)
if(NOT fps MATCHES "^30(\\.0*)?$")
  message(FATAL_ERROR "the video of 30 Hz frames was written at ${fps} frames per second")
endif()
run_halfdr(render --scene "${SCENE}" --out "${WORK}/ds10" --frames 130:160 --every 10)
run_halfdr(run --input "${WORK}/ds10" --out "${WORK}/every10" --use-masks --video "${WORK}/every10/half_dr.mp4")
file(READ "${WORK}/every10/summary.json" summary10)
string(JSON fps10 GET "${summary10}" video frames_per_s)
file(SIZE "${WORK}/every10/half_dr.mp4" mp4_bytes)
if(NOT fps10 MATCHES "^3(\\.0*)?$" OR mp4_bytes LESS 1000)
  message(FATAL_ERROR "the video of every 10th frame: ${fps10} frames per second (expected 3), ${mp4_bytes} bytes")
endif()

if(NOT OSMESA)
  return()
endif()

# The same frames evaluated from the dataset and simulated in-process give the same figures.
run_halfdr(eval --dataset "${WORK}/ds" --json "${WORK}/from_dataset.json")
run_halfdr(eval --scene "${SCENE}" --frames 134:137 --json "${WORK}/in_process.json")
file(READ "${WORK}/from_dataset.json" a)
file(READ "${WORK}/in_process.json" b)
foreach(key precision recall class_c_detection)
  string(JSON va GET "${a}" ${key})
  string(JSON vb GET "${b}" ${key})
  if(NOT va STREQUAL vb)
    message(FATAL_ERROR "${key}: ${va} from the dataset, ${vb} in-process")
  endif()
endforeach()
