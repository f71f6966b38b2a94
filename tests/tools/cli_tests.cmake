# The halfdr command line, run as a user runs it. Arguments are separated by "|".
set(hp3j ${HALFDR_SOURCE_DIR}/robots/hp3j)
set(paper_rig ${HALFDR_SOURCE_DIR}/scenes/rigs/paper_rig.yaml)

halfdr_cli_test(help ARGS "--help" EXPECT "robot")
halfdr_cli_test(bare ARGS "" EXPECT "serve")
halfdr_cli_test(robot_check ARGS "robot|check" EXPECT "6 movable")
halfdr_cli_test(robot_pose ARGS "robot|pose|--q-deg|0,90,90,0,0,0" EXPECT "0.5320    0.0000    0.2920")
halfdr_cli_test(robot_pose_orbit ARGS "robot|pose|--orbit|${hp3j}/debris_removal_orbit.yaml|--t|4.5|--json"
                EXPECT "\"tool0\"")
halfdr_cli_test(rig_check ARGS "rig|check|${paper_rig}" EXPECT "parallel-view: yes")
halfdr_cli_test(orbit ARGS "orbit|--csv|orbit.csv" EXPECT "271 frames at 30.0 Hz")
add_test(NAME cli.orbit_csv_reads_back
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/orbit_csv
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/orbit_csv.cmake)
set_tests_properties(cli.orbit_csv_reads_back PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
# The demo (tests/tools/demo.cmake). Under the sanitizers a stretch of the orbit, the arm
# over the debris: every code path (eval with its baselines and report, the run with its
# images and video) in 12 frames. In the plain build the whole orbit, which is also the
# paper scene's accuracy gate (accuracy.paper_scene_perfect_sensors, below).
if(HALFDR_SANITIZE)
  add_test(NAME cli.demo
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DFRAMES=120:132 -DCOUNT=12
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/demo -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/demo.cmake)
  set_tests_properties(cli.demo PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" TIMEOUT 900)
endif()

halfdr_cli_test(unknown_command FAIL ARGS "fly" EXPECT "unknown command \"fly\"; expected one of: robot, rig, orbit, demo")
halfdr_cli_test(pose_count FAIL ARGS "robot|pose|--q-deg|0,0,0"
                EXPECT "3 joint positions given; robot \"motoman_hp3j\" has 6")
halfdr_cli_test(pose_limit FAIL ARGS "robot|pose|--q-deg|0,0,0,0,0,400"
                EXPECT "joint \"joint_t\" position 400 deg is outside its limits")
halfdr_cli_test(pose_nan FAIL ARGS "robot|pose|--q-deg|0,nan,0,0,0,0"
                EXPECT "--q-deg: nan should be a finite number")
halfdr_cli_test(pose_nothing FAIL ARGS "robot|pose" EXPECT "give joint angles with --q-deg")
halfdr_cli_test(missing_rig FAIL ARGS "rig|check|absent.yaml" EXPECT "absent.yaml: cannot open the file")
halfdr_cli_test(missing_urdf FAIL ARGS "robot|check|--urdf|absent.urdf" EXPECT "absent.urdf: cannot open the URDF")
halfdr_cli_test(orbit_is_not_a_rig FAIL ARGS "rig|check|${hp3j}/debris_removal_orbit.yaml"
                EXPECT "unknown key \"orbit\"")
halfdr_cli_test(rig_is_not_an_orbit FAIL ARGS "orbit|${paper_rig}" EXPECT "missing \"orbit\"")

# The simulator.
set(paper_scene ${HALFDR_SOURCE_DIR}/scenes/paper_debris.yaml)
set(HALFDR_CONES_DIR "${HALFDR_SOURCE_DIR}/../shared/data/middlebury-cones" CACHE PATH
    "The Middlebury Cones pair for the real-data gates (skipped when absent)")
halfdr_cli_test(scene_check ARGS "scene|check|${paper_scene}" EXPECT "debris debris_3")
halfdr_cli_test(render ARGS "render|--scene|${paper_scene}|--out|ds|--frames|130:136|--every|2"
                EXPECT "wrote 3 frames of scene \"paper_debris\"")
add_test(NAME cli.render_reads_back
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/render_reads_back
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/render_reads_back.cmake)
set_tests_properties(cli.render_reads_back PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
halfdr_cli_test(render_frames FAIL ARGS "render|--scene|${paper_scene}|--out|ds|--frames|9:3"
                EXPECT "--frames \"9:3\": expected A:B (frames A to B-1, 0 <= A < B <= 271)")
halfdr_cli_test(render_no_scene FAIL ARGS "render|--scene|absent.yaml|--out|ds" EXPECT "absent.yaml: cannot open the file")
halfdr_cli_test(render_rig_as_scene FAIL ARGS "render|--scene|${paper_rig}|--out|ds" EXPECT "missing \"scene\"")
halfdr_cli_test(texture ARGS "texture|brick|--out|wall.png|--width|200|--height|100" EXPECT "wall.png")
halfdr_cli_test(texture_bad_out FAIL ARGS "texture|brick|--out|no/such/dir/wall.png" EXPECT "cannot open the image for writing")

# Same scene and seed, same bytes: two renders of the same frames compared file by file.
add_test(NAME cli.render_deterministic
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/render_deterministic
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/render_twice.cmake)

# The paper scene's outputs, byte for byte, as recorded (see the script to record anew).
add_test(NAME cli.paper_scene_digests
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene}
                 -DDIGESTS=${CMAKE_CURRENT_SOURCE_DIR}/tools/paper_scene_digests.txt
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/paper_scene_digests
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/paper_scene_digests.cmake)
# The same bytes with every run-time dispatch free and forced to x86-64's baseline: Embree,
# OpenCV, libm and halfdr's own vector code (render, run, eval, noise, a changing scene,
# and the Cones pair's import where it is present).
# Under the sanitizers, which look for memory errors, the render, runs and eval only (114 s
# there in full).
set(dispatch_cones "")
if(HALFDR_SANITIZE)
  set(dispatch_cones -DQUICK=ON)
elseif(EXISTS "${HALFDR_CONES_DIR}/im2.png")
  set(dispatch_cones "-DCONES=${HALFDR_CONES_DIR}")
endif()
add_test(NAME cli.dispatch_invariance
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene}
                 -DCHANGING=${HALFDR_SOURCE_DIR}/scenes/changing/arm_pushes_debris.yaml ${dispatch_cones}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/dispatch_invariance
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/dispatch_invariance.cmake)
set_tests_properties(cli.dispatch_invariance PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# The pipeline.
add_test(NAME cli.render_then_run
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/render_then_run -DOSMESA=${HALFDR_WITH_OSMESA}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/render_then_run.cmake)
halfdr_cli_test(run_not_a_dataset FAIL ARGS "run|--input|.|--out|out" EXPECT "not a halfdr dataset (no dataset.yaml")
halfdr_cli_test(run_bad_mode FAIL ARGS "run|--scene|${paper_scene}|--out|out|--mode|magic"
                EXPECT "mode \"magic\": expected paper or zero-crossing")
halfdr_cli_test(run_bad_alpha FAIL ARGS "run|--scene|${paper_scene}|--out|out|--alpha|2" EXPECT "--alpha: alpha (2): expected a number in [0, 1]")
halfdr_cli_test(eval_bad_param FAIL ARGS "eval|--scene|${paper_scene}|--max-e-px|nan|--json|e.json"
                EXPECT "--max-e-px: nan should be a finite number")
halfdr_cli_test(run_no_input FAIL ARGS "run|--out|out" EXPECT "run: give --input DATASET, --scene FILE or --driver openni2|oni")
halfdr_cli_test(serve_no_input FAIL ARGS "serve" EXPECT "serve: give --input DATASET, --scene FILE or --driver openni2|oni")
halfdr_cli_test(serve_bad_bind FAIL ARGS "serve|--scene|${paper_scene}|--bind|nowhere"
                EXPECT "--bind nowhere: expected an IP address (127.0.0.1, ::1, 0.0.0.0, ...)")
halfdr_cli_test(serve_bad_port FAIL ARGS "serve|--scene|${paper_scene}|--port|70000"
                EXPECT "--port 70000: expected 0 (any free port) to 65535")
halfdr_cli_test(serve_no_clients FAIL ARGS "serve|--scene|${paper_scene}|--max-clients|0" EXPECT "--max-clients 0: expected at least 1")
halfdr_cli_test(serve_bad_quality FAIL ARGS "serve|--scene|${paper_scene}|--quality|0"
                EXPECT "--quality 0: expected a JPEG quality from 1 to 100")

# Accuracy gates (label accuracy): the paper scene with perfect sensors, all 271 frames:
# the demo's evaluation, its outputs read back as in cli.demo.
# Each gate keeps its stated margin below what was measured, or is the validation issue's
# goal where that is higher (tests/gates/paper_scene_perfect.yaml; docs/gate_margins.md,
# generated from the last run, gives what each reaches and its margin).
# Under the sanitizers cli.demo runs the same code on 12 frames; the gates run here.
if(NOT HALFDR_SANITIZE)
  add_test(NAME accuracy.paper_scene_perfect_sensors
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DCOUNT=271
                   -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/paper_scene_perfect.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_paper
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/demo.cmake)
  set_tests_properties(accuracy.paper_scene_perfect_sensors PROPERTIES LABELS accuracy TIMEOUT 600)
  set_tests_properties(accuracy.paper_scene_perfect_sensors PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
endif()

# Accuracy gates as a user's CI runs them (tests/tools/gates.cmake).
find_program(HALFDR_PYTHON3 python3)
add_test(NAME cli.gates
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} "-DPYTHON=${HALFDR_PYTHON3}"
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/gates -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/gates.cmake)
set_tests_properties(cli.gates PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" TIMEOUT 600)
if(NOT HALFDR_WITH_OSMESA)
  set_tests_properties(cli.gates PROPERTIES DISABLED TRUE)  # eval runs the pipeline on the robot model
endif()

# One version in CMakeLists.txt, the changelog, CITATION.cff, package.xml and --version, and
# with the commit in every JSON output (tests/tools/version.cmake).
set(version_bench "")
if(TARGET sim_bench)
  set(version_bench -DBENCH=$<TARGET_FILE:sim_bench>)
endif()
add_test(NAME cli.version
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSOURCE=${HALFDR_SOURCE_DIR} -DSCENE=${paper_scene}
                 ${version_bench} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/version
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/version.cmake)
set_tests_properties(cli.version PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" TIMEOUT 600)
if(NOT HALFDR_WITH_OSMESA)
  set_tests_properties(cli.version PROPERTIES DISABLED TRUE)  # eval and run draw the arm area
endif()

# How the gates read an undefined figure (tests/tools/gate_semantics.cmake).
add_test(NAME cli.gate_semantics
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/gate_semantics
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/gate_semantics.cmake)

# Calibrated rigs (docs/method.md#calibrated-rigs): the paper scene, every frame, on rigs
# the pipeline serves rectified: side sensors misaligned (yawed 0.6 deg, rolled 0.4 deg),
# toed in 10 deg and raised 30 mm, and lenses with k1 = -0.1, k2 = 0.05. The gates are the
# calibrated-rigs issue's: at least 0.99 / 0.985 / 0.95, and no figure more than 0.005 below
# the ideal rig's on the same frames (0.9956, 0.9940, 0.9920 on all 271 frames): so 0.9906,
# 0.9890, 0.9870. Measured: misaligned 0.9914 / 0.9903 / 0.9881, toed in 0.9912 / 0.9905 /
# 0.9872, distorted 0.9942 / 0.9900 / 0.9913. The unequal rig (parallel, its side sensors
# 0.15 m and 0.26 m from the center, principal points off center) holds each side's own
# baseline: 0.9988 / 0.9944 / 0.9984, 44.8 dB.
# Under the sanitizers (the build that looks for memory errors, four times slower) the
# rigs run through the same code on frames 130 to 132 without gates; the gates run in
# the plain build.
foreach(rig misaligned toed_in distorted unequal unequal_focal)
  if(HALFDR_SANITIZE)
    add_test(NAME accuracy.${rig}_rig_runs
             COMMAND $<TARGET_FILE:halfdr> eval --scene ${paper_scene} --frames 130:133 --mode zero-crossing
                     --rig ${HALFDR_SOURCE_DIR}/scenes/rigs/${rig}_rig.yaml
                     --json ${CMAKE_CURRENT_BINARY_DIR}/${rig}_rig_runs.json
                     --gate ${HALFDR_SOURCE_DIR}/tests/gates/rig_runs_frames_130_133.yaml)
    set_tests_properties(accuracy.${rig}_rig_runs PROPERTIES LABELS accuracy ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
    continue()
  endif()
  add_test(NAME accuracy.${rig}_rig
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} -DEVERY=1
                   "-DARGS=--rig|${HALFDR_SOURCE_DIR}/scenes/rigs/${rig}_rig.yaml|--mode|zero-crossing"
                   -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/rig_${rig}.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_${rig}_rig
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_gate.cmake)
  # Long (label long), as the calibration gates below: every frame of the paper scene, each.
  set_tests_properties(accuracy.${rig}_rig PROPERTIES LABELS "accuracy;long" TIMEOUT 900 ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
endforeach()

# Calibration from simulated images (docs/method.md#calibration): 120 views of the board
# on the paper rig, 60 with the xtion color noise and 60 on the distorted rig (seed 2),
# calibrated and compared with the true rig. The calibrated-rigs issue's goals are the
# ceilings: focal lengths within 0.3 %, principal points within 1 px, relative rotations
# within 0.05 deg and translations within 1 mm; with the xtion color noise within twice
# that. Measured (worst camera or pair): paper rig 0.0487 %, 0.193 px, 0.0140 deg,
# 0.235 mm; xtion color 0.0499 %, 0.307 px, 0.0154 deg, 0.257 mm; distorted rig 0.0914 %,
# 0.202 px, 0.0184 deg, 0.268 mm. Each gate is the measured error and a quarter more,
# rounded up, so that it fails when an error grows by a quarter (the margin of the
# proportions' gates, docs/gate_margins.md). Under the sanitizers one small set is
# calibrated without gates.
set(calibration_gates "focal_percent:0.061|principal_point_px:0.25|rotation_deg:0.018|translation_mm:0.3")
if(HALFDR_SANITIZE)
  add_test(NAME accuracy.calibration_runs
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> "-DRENDER=--views|12|--seed|2"
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/calibration_runs
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/calibration_gate.cmake)
  set_tests_properties(accuracy.calibration_runs PROPERTIES LABELS accuracy ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
else()
  foreach(case "paper_rig|--views|120|--seed|2|${calibration_gates}"
               "xtion_color|--views|60|--seed|2|--sensor|xtion|focal_percent:0.063|principal_point_px:0.39|rotation_deg:0.02|translation_mm:0.33"
               "distorted_rig|--rig|${HALFDR_SOURCE_DIR}/scenes/rigs/distorted_rig.yaml|--views|60|--seed|2|focal_percent:0.12|principal_point_px:0.26|rotation_deg:0.023|translation_mm:0.34")
    string(REPLACE "|" ";" fields "${case}")
    list(GET fields 0 name)
    list(SUBLIST fields 1 -1 rest)
    set(render "")
    set(gates "")
    foreach(field ${rest})
      if(field MATCHES ":")
        list(APPEND gates "${field}")
      else()
        list(APPEND render "${field}")
      endif()
    endforeach()
    string(REPLACE ";" "|" render "${render}")
    string(REPLACE ";" "|" gates "${gates}")
    add_test(NAME accuracy.calibration_${name}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> "-DRENDER=${render}" "-DGATES=${gates}"
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/calibration_${name}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/calibration_gate.cmake)
    # Long (label long): CI runs them in a leg of their own (.ci/run); `tools/setup test`,
    # the main suite, leaves them out, `tools/setup long` runs them.
    set_tests_properties(accuracy.calibration_${name} PROPERTIES LABELS "accuracy;long" TIMEOUT 600
                         ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" FIXTURES_SETUP calibrated_${name})
  endforeach()
  # The pipeline on the paper rig's calibration, on images of the true rig: the paper
  # scene, every frame, zero-crossing mode (tests/gates/rig_calibrated.yaml has its
  # measured figures).
  add_test(NAME accuracy.calibrated_rig
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} -DEVERY=1
                   "-DARGS=--pipeline-rig|${CMAKE_CURRENT_BINARY_DIR}/cli_work/calibration_paper_rig/rig.yaml|--mode|zero-crossing"
                   -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/rig_calibrated.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_calibrated_rig
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_gate.cmake)
  set_tests_properties(accuracy.calibrated_rig PROPERTIES LABELS "accuracy;long" TIMEOUT 900 ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}"
                       FIXTURES_REQUIRED calibrated_paper_rig)
endif()

# Something in front of the arm (scenes/hard/lamp_in_front.yaml): where the lamp hides the
# arm from the center sensor, the pipeline keeps the live pixel. Gates: at least 99 % of
# those pixels kept, and the arm area's IoU against the simulator's visible arm at least
# 0.99. Measured every 5th frame: 99.9987 % of 668,539 pixels kept, IoU 0.99998 (0.596
# with --foreground-margin-mm 0).
add_test(NAME accuracy.foreground_in_front_of_the_arm
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${HALFDR_SOURCE_DIR}/scenes/hard/lamp_in_front.yaml
                 -DEVERY=5 -DARGS=--mode|zero-crossing
                 -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/foreground_in_front.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_foreground
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_gate.cmake)
set_tests_properties(accuracy.foreground_in_front_of_the_arm PROPERTIES LABELS accuracy TIMEOUT 600
                     ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# The same scene through Xtion-like sensors (noise, holes, unsynchronized sensors), with
# the parts stacked (xtion_stacked, halfdr 0.1.0's xtion: 1.2 to 1.6 times the depth noise
# real sensors were measured at). The method's gates are met on that harsher sensor, so
# that the gentler, truer xtion preset does not pass them for the method (docs/results.md,
# "Sensor fidelity", has both presets' figures). The figures and the gates:
# tests/gates/paper_scene_xtion.yaml.
# Scored against the arm-free view in the center sensor's colors, the past image alone is
# the static scene's background up to its noise (41.9 dB), as it is exact with perfect
# sensors: on a static scene neither test asks the pipeline to beat it; the changing
# scenes' tests do (changed:beats:past_only).
# Every frame; under the sanitizers every 10th.
set(xtion_every 1)
if(HALFDR_SANITIZE)
  set(xtion_every 10)
endif()
add_test(NAME accuracy.paper_scene_xtion_sensors
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} -DEVERY=${xtion_every} -DARGS=--sensor|xtion_stacked
                 -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/paper_scene_xtion.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_paper_xtion
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_gate.cmake)
set_tests_properties(accuracy.paper_scene_xtion_sensors PROPERTIES LABELS accuracy TIMEOUT 600
                     ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# Twice the xtion model's random parts: the side depths' smoothing, gaps and shadows
# (side_depth.h) keep the recall (0.63 without them). Under the sanitizers every 30th
# frame, to keep that leg's time (the gate file has both samples' figures).
set(level_2_every 10)
if(HALFDR_SANITIZE)
  set(level_2_every 30)
endif()
add_test(NAME accuracy.paper_scene_xtion_noise_level_2
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} -DEVERY=${level_2_every} "-DARGS=--sensor|xtion_stacked|--noise-level|2|--mode|zero-crossing"
                 -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/paper_scene_xtion_noise_level_2.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_paper_xtion_level_2
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_gate.cmake)
set_tests_properties(accuracy.paper_scene_xtion_noise_level_2 PROPERTIES LABELS accuracy TIMEOUT 600
                     ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# The held-out grid's generated scenes, written once for the benchmark and cli.shipped_scenes.
set(generated_scenes ${CMAKE_CURRENT_BINARY_DIR}/cli_work/generated_scenes)
# The held-out benchmark: every scene kind at eight seeds, pooled per kind and over all
# (tests/tools/heldout.cmake; under the sanitizers one frame per scene, without the gates).
add_test(NAME accuracy.heldout_benchmark
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DGRID=${HALFDR_SOURCE_DIR}/scenes/sweeps/heldout.yaml
                 -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/heldout.yaml -DQUICK=${HALFDR_SANITIZE} -DSCENES=${generated_scenes}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_heldout -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/heldout.cmake)
set_tests_properties(accuracy.heldout_benchmark PROPERTIES LABELS accuracy TIMEOUT 900 ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# The external-dataset path: a simulated dataset scored from its masks and arm-free images
# alone, the true classes recomputed by reprojection, agrees with the simulator's own truth.
add_test(NAME accuracy.external_truth_agrees_with_simulator
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} -DEVERY=10 -DTOLERANCE=0.002
                 -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/external_truth.yaml
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/external_truth
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/external_truth_gate.cmake)
set_tests_properties(accuracy.external_truth_agrees_with_simulator PROPERTIES LABELS accuracy TIMEOUT 600
                     ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# Real photographs: the Middlebury Cones pair (../shared/data, beside the repository, when
# it is there), imported with f = 1000 px, b = 100 mm and the synthetic arm of seed 1, run
# one-sided. Zero-crossing: 27.5 dB on the arm pixels the left view truly sees and 10 dB
# above inpainting there, precision and recall 0.99; paper mode: recall 0.95 at precision
# 0.99.
if(EXISTS "${HALFDR_CONES_DIR}/im2.png")
  set(cones "--left|${HALFDR_CONES_DIR}/im2.png|--right|${HALFDR_CONES_DIR}/im6.png|--left-disparity|${HALFDR_CONES_DIR}/disp2.pgm|--right-disparity|${HALFDR_CONES_DIR}/disp6.pgm|--disparity-scale|4|--focal-px|1000|--baseline-mm|100|--seed|1")
  add_test(NAME accuracy.middlebury_cones
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> "-DIMPORT=${cones}"
                   -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/middlebury_cones.yaml
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_cones
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_gate.cmake)
  set_tests_properties(accuracy.middlebury_cones PROPERTIES LABELS accuracy TIMEOUT 600
                       ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
  add_test(NAME cli.your_own_data
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DCONES=${HALFDR_CONES_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/your_own_data
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/your_own_data.cmake)
  set_tests_properties(cli.your_own_data PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
else()
  message(STATUS "halfdr: ${HALFDR_CONES_DIR} is absent: the Middlebury Cones gates are not run")
endif()

# Scenes that change after the past image was taken: inside the changed region the past
# image is stale; the pipeline must beat the past image alone there, with perfect and with
# Xtion-like sensors, and the background memory keep what it was measured at
# (tests/gates/changing_scenes.yaml says what and why).
foreach(changing block_falls lights_dim)
  foreach(sensor perfect xtion_stacked)
    add_test(NAME accuracy.changed_${changing}_${sensor}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${HALFDR_SOURCE_DIR}/scenes/changing/${changing}.yaml
                     -DEVERY=15 "-DARGS=--mode|zero-crossing|--sensor|${sensor}"
                     -DGATE_FILE=${HALFDR_SOURCE_DIR}/tests/gates/changing_scenes.yaml
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/accuracy_${changing}_${sensor}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/accuracy_gate.cmake)
    set_tests_properties(accuracy.changed_${changing}_${sensor} PROPERTIES LABELS accuracy TIMEOUT 600
                         ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
  endforeach()
endforeach()

# The sensor check's bad input (its figures: tests/sim/sensor/fidelity_test.cpp).
halfdr_cli_test(sensor_check_bad_sensor FAIL ARGS "sensor|check|--sensor|kinect" EXPECT "--sensor: kinect not in {perfect,xtion,xtion_stacked}")
halfdr_cli_test(sensor_check_bad_frames FAIL ARGS "sensor|check|--scene|${paper_scene}|--scene-frames|9:3"
                EXPECT "--scene-frames \"9:3\": expected A:B")
halfdr_cli_test(sensor_check_rig_and_scene FAIL ARGS "sensor|check|--scene|${paper_scene}|--rig|${HALFDR_SOURCE_DIR}/scenes/rigs/paper_rig.yaml"
                EXPECT "give --rig or --scene (whose rig is used), not both")

# Hard scenes.
halfdr_cli_test(scene_generate ARGS "scene|generate|--kind|u_channel|--seed|4|--out|u.yaml" EXPECT "scene \"u_channel_4\": 4 bodies")
halfdr_cli_test(scene_kinds ARGS "scene|kinds" EXPECT "debris_near_board")
halfdr_cli_test(scene_generate_bad_kind FAIL ARGS "scene|generate|--kind|maze|--out|m.yaml"
                EXPECT "scene kind \"maze\": expected one of u_channel, bin")
halfdr_cli_test(eval_sensor_on_dataset FAIL ARGS "eval|--dataset|absent|--sensor|xtion|--json|e.json"
                EXPECT "--sensor, --noise-level, --seed and --rig change a simulated scene")

# Behaviours no other test runs (tests/tools/behaviours.cmake).
add_test(NAME cli.behaviours
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} -DSOURCE=${HALFDR_SOURCE_DIR}
                 -DOSMESA=${HALFDR_WITH_OSMESA} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/behaviours -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/behaviours.cmake)
set_tests_properties(cli.behaviours PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" TIMEOUT 600)

# The same bytes with 1, 2 and all threads (tests/tools/threads.cmake).
add_test(NAME cli.same_bytes_any_thread_count
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/threads -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/threads.cmake)
set_tests_properties(cli.same_bytes_any_thread_count PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" TIMEOUT 600)
if(NOT HALFDR_WITH_OSMESA)
  set_tests_properties(cli.same_bytes_any_thread_count PROPERTIES DISABLED TRUE)  # run and eval use the robot model
endif()

# Every shipped scene and sweep grid (tests/tools/shipped_scenes.cmake).
set(shipped_frames 130:132)
if(HALFDR_SANITIZE)
  set(shipped_frames 130:131)  # one frame each under the sanitizers
endif()
add_test(NAME cli.shipped_scenes
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSOURCE=${HALFDR_SOURCE_DIR} -DFRAMES=${shipped_frames}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/shipped_scenes -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/shipped_scenes.cmake)
set(shipped_environment ${HALFDR_TEST_ENVIRONMENT} HALFDR_GENERATED_SCENES_DIR=${generated_scenes})
set_tests_properties(cli.shipped_scenes PROPERTIES ENVIRONMENT "${shipped_environment}" TIMEOUT 600)

# halfdr view on every kind of image, and the eval report's pictures (tests/tools/pictures.cmake).
add_test(NAME cli.pictures
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} -DVERSION=${PROJECT_VERSION}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/pictures -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/pictures.cmake)
set_tests_properties(cli.pictures PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" TIMEOUT 300)

# Validation.
add_test(NAME cli.eval_report
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/eval_report -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/eval_report.cmake)
set_tests_properties(cli.eval_report PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
halfdr_cli_test(eval_bad_mode FAIL ARGS "eval|--scene|${paper_scene}|--frames|130:131|--mode|magic|--json|e.json"
                EXPECT "mode \"magic\": expected paper or zero-crossing")

# Sweeps and their reports (tests/tools/sweep.cmake): a tiny grid run, run again, restarted
# and sharded; the grid's errors; the report of the shards and of made-up results, which
# reads what cli.sweep_grid leaves.
foreach(scenario grid errors report)
  set(name cli.sweep_${scenario})
  if(scenario STREQUAL "report")
    set(name cli.report_sweep)
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSCENE=${paper_scene} -DSCENARIO=${scenario}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/sweep_${scenario}
                   -DGRID_WORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/sweep_grid
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/sweep.cmake)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
endforeach()
set_tests_properties(cli.sweep_grid PROPERTIES FIXTURES_SETUP sweep_results)
set_tests_properties(cli.report_sweep PROPERTIES FIXTURES_REQUIRED sweep_results)
halfdr_cli_test(sweep_missing_grid FAIL ARGS "sweep|--grid|absent.yaml|--out|r.jsonl"
                EXPECT "absent.yaml: cannot open the file (does it exist?)")
halfdr_cli_test(sweep_bad_shard FAIL ARGS "sweep|--grid|absent.yaml|--out|r.jsonl|--shard|3/2"
                EXPECT "--shard \"3/2\": expected K/N with 0 <= K < N")
halfdr_cli_test(sweep_shard_not_a_number FAIL ARGS "sweep|--grid|absent.yaml|--out|r.jsonl|--shard|x"
                EXPECT "--shard \"x\": expected K/N with 0 <= K < N")
halfdr_cli_test(report_missing_file FAIL ARGS "report|absent.jsonl|--out|rep"
                EXPECT "absent.jsonl: cannot open the file")

# halfdr bench: the programs' own output, then the table of speed targets made from it; a
# target whose benchmarks did not run (here all but the arm area's) says so.
if(HALFDR_BENCHMARKS)
  halfdr_cli_test(bench_targets ARGS "bench|--benchmark_filter=BM_ArmArea/frame:135|--benchmark_min_time=0.01"
                  EXPECT "BM_ArmArea/frame:135;== targets;arm area, three views (frame 135);not run")
endif()
