# Scoring a simulated dataset through the external-dataset path (the dataset's arm masks
# and arm-free images only, the true classes recomputed by reprojection) against the
# simulator's own ray-cast classes: precision and recall must agree within TOLERANCE in
# both modes, and the recomputed scoring must pass GATE_FILE's gates (agreeing, the two
# could both score a broken pipeline).
#   EXE, SCENE, WORK, EVERY, TOLERANCE, GATE_FILE
include(${CMAKE_CURRENT_LIST_DIR}/decimal.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/run_halfdr.cmake)
file(REMOVE_RECURSE "${WORK}")
run_halfdr(render --scene "${SCENE}" --every ${EVERY} --out "${WORK}/ds")
run_halfdr(eval --dataset "${WORK}/ds" --use-masks --json "${WORK}/given.json")
run_halfdr(eval --dataset "${WORK}/ds" --use-masks --recompute-classes --json "${WORK}/recomputed.json"
           --gate "${GATE_FILE}")
file(READ "${WORK}/given.json" given)
file(READ "${WORK}/recomputed.json" recomputed)
set(failed "")
foreach(mode zero-crossing paper)
  foreach(key precision recall)
    string(JSON a GET "${given}" modes ${mode} ${key})
    string(JSON b GET "${recomputed}" modes ${mode} ${key})
    # |a - b| <= TOLERANCE, in millionths.
    decimal_to_integer("${a}" 6 a_micro)
    decimal_to_integer("${b}" 6 b_micro)
    math(EXPR difference "${a_micro} - ${b_micro}")
    if(difference LESS 0)
      math(EXPR difference "-${difference}")
    endif()
    decimal_to_integer("${TOLERANCE}" 6 tolerance_micro)
    if(difference GREATER tolerance_micro)
      string(APPEND failed "  ${mode} ${key}: simulator ${a}, recomputed ${b}, apart by more than ${TOLERANCE}\n")
    else()
      message("${mode} ${key}: simulator ${a}, recomputed ${b} (apart by ${difference} millionths)")
    endif()
  endforeach()
endforeach()
if(failed)
  message(FATAL_ERROR "the recomputed truth disagrees with the simulator's:\n${failed}")
endif()
