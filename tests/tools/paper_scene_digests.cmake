# The paper scene's render, run and eval outputs, byte for byte, against digests recorded
# in paper_scene_digests.txt: a change of structure must not change what halfdr computes.
#   EXE, SCENE, WORK    the binary, scenes/paper_debris.yaml, a scratch directory
#   DIGESTS             the recorded digests (tests/tools/paper_scene_digests.txt)
#   RECORD              ON to write DIGESTS anew, after a change meant to alter outputs:
#                       cmake -DRECORD=ON ... -P tests/tools/paper_scene_digests.cmake
include(${CMAKE_CURRENT_LIST_DIR}/eval_figures.cmake)
file(REMOVE_RECURSE "${WORK}")
# Nothing is pinned: the outputs are the same bytes whatever instruction sets Embree, OpenCV,
# libm and halfdr's vector code pick (docs/method.md#the-same-bytes-on-every-machine;
# cli.dispatch_invariance), so these digests hold on every x86-64 machine, and a digest
# that differs on another machine is a defect to find, not a digest to record again.
function(run_halfdr)
  execute_process(COMMAND "${EXE}" ${ARGN} RESULT_VARIABLE exit_code OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT exit_code EQUAL 0)
    message(FATAL_ERROR "halfdr ${ARGN} failed (${exit_code}): ${err}")
  endif()
endfunction()
run_halfdr(render --scene "${SCENE}" --out "${WORK}/ds" --frames 133:136)
run_halfdr(run --input "${WORK}/ds" --out "${WORK}/zero")
run_halfdr(run --input "${WORK}/ds" --out "${WORK}/paper" --mode paper)
run_halfdr(eval --scene "${SCENE}" --frames 130:141 --every 5 --json "${WORK}/eval.json")

# eval's figures without its timings and the commit.
eval_figures("${WORK}/eval.json" "${WORK}/eval_figures.json")

file(GLOB_RECURSE files RELATIVE "${WORK}" "${WORK}/ds/*" "${WORK}/zero/*.png" "${WORK}/paper/*.png")
list(SORT files)
list(APPEND files eval_figures.json)
set(manifest "")
foreach(name ${files})
  file(SHA256 "${WORK}/${name}" digest)
  string(APPEND manifest "${digest}  ${name}\n")
endforeach()

if(RECORD)
  file(WRITE "${DIGESTS}" "${manifest}")
  list(LENGTH files count)
  message("recorded ${count} digests in ${DIGESTS}")
  return()
endif()
file(READ "${DIGESTS}" recorded)
if(NOT manifest STREQUAL recorded)
  file(WRITE "${WORK}/digests.txt" "${manifest}")
  execute_process(COMMAND diff "${DIGESTS}" "${WORK}/digests.txt" OUTPUT_VARIABLE difference)
  message(FATAL_ERROR "the paper scene's outputs differ from the recorded ones (< recorded, > now):\n${difference}")
endif()
list(LENGTH files count)
message("${count} outputs identical to the recorded digests")
