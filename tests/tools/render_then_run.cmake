# Renders a few frames of a scene, then runs the pipeline over the dataset as a user would:
# both modes, the dataset's own masks, a video. Checks that every output is there.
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
file(READ "${WORK}/zero/summary.json" summary)
string(JSON frames GET "${summary}" frames)
string(JSON yellow GET "${summary}" class_fractions yellow)
if(NOT frames EQUAL 3)
  message(FATAL_ERROR "summary says ${frames} frames; expected 3")
endif()
message("yellow fraction ${yellow}")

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
