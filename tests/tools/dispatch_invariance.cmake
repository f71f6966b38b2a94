# The same bytes whichever instruction sets the libraries pick (docs/method.md#the-same-bytes-on-every-machine):
# renders, runs and evaluates a few frames and calibrates a rig from ten views twice, once with every run-time dispatch free
# (the widest the processor has) and once with every one forced to x86-64's baseline, and
# fails naming each output whose bytes differ.
#   EXE, WORK   the binary, a scratch directory
#   SCENE       the scene (the paper scene), CHANGING a changing scene (arm: push)
#   CONES       optional: the Middlebury Cones pair's directory, imported with
#               `halfdr import stereo` (its own vector code: the census matcher) and evaluated
#   QUICK       ON: the render, the runs and the paper scene's eval only (the sanitizer build,
#               which looks for memory errors; the plain build compares everything)
#
# The forced run asks for the baseline of each dispatcher halfdr's outputs go through:
#   HALFDR_SIMD=baseline              halfdr's own vector code (Highway, GCC vectors)
#   HALFDR_EMBREE_CONFIG=isa=sse4.2   Embree's narrowest kernels (BVH4, SSE rcp)
#   OPENCV_CPU_DISABLE=...            OpenCV's dispatched kernels down to SSE2
#   GLIBC_TUNABLES=glibc.cpu.hwcaps   libm's variants without FMA, AVX2 or AVX-512
include(${CMAKE_CURRENT_LIST_DIR}/run_halfdr.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/eval_figures.cmake)
file(REMOVE_RECURSE "${WORK}")

set(forced_environment
    "HALFDR_SIMD=baseline"
    "HALFDR_EMBREE_CONFIG=isa=sse4.2"
    "OPENCV_CPU_DISABLE=AVX512-SKX,AVX512-COMMON,AVX512-CLX,AVX512-CNL,AVX512-ICL,AVX512F,AVX512BW,AVX512DQ,AVX512VL,AVX512CD,AVX2,FP16,AVX,FMA3,SSE4.2,POPCNT,SSE4.1,SSSE3,SSE3"
    "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX512F,-AVX512VL,-AVX512BW,-AVX512DQ,-AVX2,-FMA,-FMA4,-AVX,-SSE4_2,-SSE4_1")

# figures_only(DIR NAME...): DIR/NAME.json as DIR/NAME_figures.json, without what differs
# from run to run and between the two runs (their directory).
function(figures_only dir)
  foreach(name ${ARGN})
    eval_figures("${dir}/${name}.json" "${dir}/${name}_figures.json" "${dir}")
  endforeach()
endfunction()

# outputs(DIR): the work of one run, in DIR.
function(outputs dir)
  run_halfdr(render --scene "${SCENE}" --out "${dir}/ds" --frames 133:136)
  run_halfdr(run --input "${dir}/ds" --out "${dir}/zero")
  run_halfdr(run --input "${dir}/ds" --out "${dir}/paper" --mode paper)
  run_halfdr(eval --scene "${SCENE}" --frames 130:141 --every 5 --json "${dir}/eval.json")
  figures_only("${dir}" eval)
  if(QUICK)
    return()
  endif()
  # The Xtion-like sensor's noise (its own vector code), the pipeline on noisy depths.
  run_halfdr(eval --scene "${SCENE}" --sensor xtion --frames 133:135 --json "${dir}/eval_xtion.json")
  # The memory and the physics of a changing scene.
  run_halfdr(run --scene "${CHANGING}" --frames 0:8 --out "${dir}/changing")
  # The calibration (its least squares run on libm's values: halfdr calibrate restarts with
  # glibc's baseline variants, halfdr/common/portable_libm.h).
  run_halfdr(calibrate render --views 10 --seed 2 --out "${dir}/views")
  run_halfdr(calibrate --images "${dir}/views" --out "${dir}/calibrated_rig.yaml" --report "${dir}/calibration.json")
  figures_only("${dir}" eval_xtion calibration)
  if(DEFINED CONES)
    run_halfdr(import stereo --left "${CONES}/im2.png" --right "${CONES}/im6.png" --left-disparity "${CONES}/disp2.pgm"
               --right-disparity "${CONES}/disp6.pgm" --disparity-scale 4 --focal-px 1000 --baseline-mm 100 --seed 1
               --out "${dir}/cones")
    run_halfdr(eval --dataset "${dir}/cones" --use-masks --json "${dir}/eval_cones.json")
    figures_only("${dir}" eval_cones)
  endif()
endfunction()

outputs("${WORK}/free")
foreach(assignment ${forced_environment})
  string(REGEX MATCH "^[^=]*" variable "${assignment}")
  string(REGEX REPLACE "^[^=]*=" "" value "${assignment}")
  set(ENV{${variable}} "${value}")
endforeach()
# OpenCV names a feature it does not know and goes on: such a name would leave its kernel free.
execute_process(COMMAND "${EXE}" --version OUTPUT_QUIET ERROR_VARIABLE err)
if(err MATCHES "unknown CPU feature")
  message(FATAL_ERROR "OPENCV_CPU_DISABLE names a feature OpenCV does not know: ${err}")
endif()
outputs("${WORK}/forced")

# Every output of the free run, the figures in place of the JSON they came from.
file(GLOB_RECURSE names RELATIVE "${WORK}/free" "${WORK}/free/*")
list(FILTER names EXCLUDE REGEX "(^|/)(eval|eval_xtion|eval_cones|calibration)\\.json$|/summary\\.json$")
list(SORT names)
set(different "")
set(compared 0)
foreach(name ${names})
  math(EXPR compared "${compared} + 1")
  if(NOT EXISTS "${WORK}/forced/${name}")
    string(APPEND different "  ${name}: missing from the forced run\n")
    continue()
  endif()
  execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${WORK}/free/${name}" "${WORK}/forced/${name}"
                  RESULT_VARIABLE differs)
  if(differs)
    string(APPEND different "  ${name}\n")
  endif()
endforeach()
if(compared LESS 100)
  message(FATAL_ERROR "only ${compared} outputs to compare; expected at least 100")
endif()
if(different)
  message(FATAL_ERROR "outputs that differ between free dispatch and the baseline (free: ${WORK}/free, forced: "
                      "${WORK}/forced):\n${different}")
endif()
message("${compared} outputs identical with every dispatch free and forced to the baseline")
