# How `halfdr gate` reads undefined figures, on made-up eval JSON: a null without a reason
# fails, "no pixels" fails, "exact" passes as infinite (and beats any baseline), and a gate
# that says why its figure may be undefined passes.
#   EXE, WORK
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
# gate(NAME JSON GATE EXPECT_PASS TEXT): checks JSON against a gate file of the one GATE (a
# YAML flow mapping); fails unless it passes (exit 0) or fails (exit 3) as expected, saying
# TEXT.
function(gate name json gate expect_pass text)
  file(WRITE "${WORK}/${name}.json" "${json}")
  file(WRITE "${WORK}/${name}.yaml" "gates:\n  - ${gate}\n")
  execute_process(COMMAND "${EXE}" gate --eval "${WORK}/${name}.json" --gate "${WORK}/${name}.yaml"
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(expect_pass AND NOT code EQUAL 0)
    message(FATAL_ERROR "${name}: expected the gate to pass, got exit ${code}:\n${out}${err}")
  elseif(NOT expect_pass AND NOT code EQUAL 3)
    message(FATAL_ERROR "${name}: expected the gate to fail (exit 3), got exit ${code}:\n${out}${err}")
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

set(psnr_35 "{figure: psnr_db, mode: zero-crossing, min: 35}")
set(beats "{figure: psnr_db, mode: zero-crossing, beats: homography}")
json(null 0.99 "")
gate(null_without_reason "${j}" "${psnr_35}" FALSE "null without a reason")
json(null 0.99 "\"psnr_db.pipeline\": \"no arm pixels\"")
gate(no_pixels "${j}" "${psnr_35}" FALSE "undefined: no arm pixels")
gate(no_pixels_beats "${j}" "${beats}" FALSE "undefined: no arm pixels")
json(null 0.99 "\"psnr_db.pipeline\": \"exact: the cover equals the truth (infinite PSNR)\"")
gate(exact "${j}" "${psnr_35}" TRUE "psnr_db.pipeline = exact (gate >= 35, margin infinite): passed")
gate(exact_beats "${j}" "${beats}" TRUE "(gate beats homography by 0, homography 18): passed")
json(30 null "\"class_c_detection\": \"no class-c pixels: a side camera sees every arm pixel's background\"")
gate(no_class_c "${j}" "{figure: class_c_detection, mode: zero-crossing, min: 0.95}" FALSE "undefined: no class-c pixels")
gate(no_class_c_allowed "${j}" "{figure: class_c_detection, min: 0.95, undefined_ok: \"the rig sees every point here\"}" TRUE
     "allowed: the rig sees every point here): passed")
gate(below "${j}" "${psnr_35}" FALSE "psnr_db.pipeline = 30 (gate >= 35, margin -5): FAILED")
