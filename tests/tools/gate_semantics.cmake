# How the gates (halfdr gate, through accuracy_gate.cmake's gate strings) read undefined
# figures, on made-up eval JSON: a null without a reason fails, "no pixels" fails, "exact"
# passes as infinite (and beats any baseline), and a gate that says why its figure may be
# undefined passes.
#   EXE, WORK
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
# gate(NAME JSON GATES EXPECT_PASS TEXT): runs the gate script on JSON; fails unless it passes
# or fails as expected, saying TEXT.
function(gate name json gates expect_pass text)
  file(WRITE "${WORK}/${name}.json" "${json}")
  file(MAKE_DIRECTORY "${WORK}/${name}")
  execute_process(COMMAND "${CMAKE_COMMAND}" "-DEXE=${EXE}" "-DJSON=${WORK}/${name}.json" "-DGATES=${gates}" "-DWORK=${WORK}/${name}"
                          -P "${CMAKE_CURRENT_LIST_DIR}/accuracy_gate.cmake"
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(expect_pass AND NOT code EQUAL 0)
    message(FATAL_ERROR "${name}: expected the gates to pass:\n${err}")
  elseif(NOT expect_pass AND code EQUAL 0)
    message(FATAL_ERROR "${name}: expected the gates to fail:\n${err}")
  endif()
  string(FIND "${out}${err}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name}: expected \"${text}\" in:\n${out}${err}")
  endif()
  message("${name}: as expected")
endfunction()

set(mode "\"scene\": \"made_up\", \"modes\": {\"zero-crossing\": {\"psnr_db\": {\"pipeline\": PIPELINE, \"homography\": 18}, \"class_c_detection\": CLASS_C, \"absent\": {ABSENT}}}")
macro(json pipeline class_c absent)
  string(REPLACE "PIPELINE" "${pipeline}" j "{${mode}}")
  string(REPLACE "CLASS_C" "${class_c}" j "${j}")
  string(REPLACE "ABSENT" "${absent}" j "${j}")
endmacro()

json(null 0.99 "")
gate(null_without_reason "${j}" "zero-crossing:psnr_db:35" FALSE "null without a reason")
json(null 0.99 "\"psnr_db.pipeline\": \"no arm pixels\"")
gate(no_pixels "${j}" "zero-crossing:psnr_db:35" FALSE "undefined: no arm pixels")
gate(no_pixels_beats "${j}" "zero-crossing:beats:homography" FALSE "undefined: no arm pixels")
json(null 0.99 "\"psnr_db.pipeline\": \"exact: the cover equals the truth (infinite PSNR)\"")
gate(exact "${j}" "zero-crossing:psnr_db:35" TRUE "psnr_db.pipeline = exact (gate >= 35, margin infinite): passed")
gate(exact_beats "${j}" "zero-crossing:beats:homography" TRUE "(gate beats homography by 0, homography 18): passed")
json(30 null "\"class_c_detection\": \"no class-c pixels: a side camera sees every arm pixel's background\"")
gate(no_class_c "${j}" "zero-crossing:class_c_detection:0.95" FALSE "undefined: no class-c pixels")
gate(no_class_c_allowed "${j}" "zero-crossing:class_c_detection:0.95:the rig sees every point here" TRUE
     "allowed: the rig sees every point here): passed")
gate(below "${j}" "zero-crossing:psnr_db:35" FALSE "psnr_db.pipeline = 30 (gate >= 35, margin -5): FAILED")
