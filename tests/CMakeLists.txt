find_package(GTest REQUIRED)
include(GoogleTest)

# Under the sanitizers (HALFDR_SANITIZE, and HALFDR_FUZZ, which builds everything with
# them), leaks inside third-party libraries are suppressed (see the file).
set(HALFDR_TEST_ENVIRONMENT "")
if(HALFDR_SANITIZE OR HALFDR_FUZZ)
  set(HALFDR_TEST_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_suppressions.txt:print_suppressions=0")
endif()

# Real data beside the repository (../shared/data): the Middlebury stereo pairs and two real
# .oni recordings. The tests whose data is absent are skipped.
set(HALFDR_SHARED_DATA_DIR "${HALFDR_SOURCE_DIR}/../shared/data" CACHE PATH
    "The real data of the accuracy tests (Middlebury pairs) and the .oni reader's tests; tests whose data is absent are skipped")

# Unit tests of pipeline/, one file per source file (tests/ mirrors the sources).
add_executable(pipeline_tests
  pipeline/common/csv_test.cpp
  pipeline/common/format_test.cpp
  pipeline/common/images_test.cpp
  pipeline/common/png_encoder_test.cpp
  pipeline/common/random_test.cpp
  pipeline/common/worker_threads_test.cpp
  pipeline/common/yaml_fields_test.cpp
  pipeline/geometry/calibration_test.cpp
  pipeline/geometry/camera_test.cpp
  pipeline/geometry/rectification_test.cpp
  pipeline/geometry/rig_test.cpp
  pipeline/geometry/rig_formats_test.cpp
  pipeline/input/dataset_test.cpp
  pipeline/input/device_uri_test.cpp
  pipeline/input/frame_source_test.cpp
  pipeline/input/oni_file_test.cpp
  pipeline/input/playback_clock_test.cpp
  pipeline/input/prefetch_test.cpp
  pipeline/input/triplet_assembler_test.cpp
  pipeline/method/background_memory_test.cpp
  pipeline/method/color_transfer_test.cpp
  pipeline/method/half_dr_test.cpp
  pipeline/method/hidden_area_test.cpp
  pipeline/method/visibility_test.cpp
  pipeline/method/params_test.cpp
  pipeline/method/rectified_search_test.cpp
  pipeline/method/side_depth_test.cpp
  pipeline/method/inpaint_test.cpp
  pipeline/method/landing_scan_test.cpp
  pipeline/robot/arm_area_test.cpp
  pipeline/robot/joint_state_test.cpp
  pipeline/robot/robot_model_test.cpp
  pipeline/robot/trajectory_test.cpp
  test_main.cpp
  test_support.cpp
)
target_link_libraries(pipeline_tests PRIVATE halfdr_pipeline halfdr_warnings GTest::gtest GTest::gmock
                      opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d opencv_photo)
# method/src: the tests of private parts (landing_scan_test.cpp).
target_include_directories(pipeline_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HALFDR_SOURCE_DIR}/pipeline/method/src)
target_compile_definitions(pipeline_tests PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}"
                                                  HALFDR_SHARED_DATA_DIR="${HALFDR_SHARED_DATA_DIR}"
                                                  HALFDR_TEST_WITH_OSMESA=$<BOOL:${HALFDR_WITH_OSMESA}>)
gtest_discover_tests(pipeline_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# Unit tests of testbench/.
add_executable(testbench_tests
  testbench/display/colorize_test.cpp
  testbench/display/palette_test.cpp
  testbench/display/ticks_test.cpp
  testbench/eval/baselines_test.cpp
  testbench/eval/evaluation_test.cpp
  testbench/eval/figure_text_test.cpp
  testbench/eval/gates_test.cpp
  testbench/eval/hamming_match_test.cpp
  testbench/eval/metrics_test.cpp
  testbench/eval/reprojection_test.cpp
  testbench/eval/stereo_import_test.cpp
  testbench/report/report_test.cpp
  testbench/report/speed_targets_test.cpp
  testbench/report/svg_chart_test.cpp
  test_main.cpp
  test_support.cpp
)
target_link_libraries(testbench_tests PRIVATE halfdr_testbench halfdr_warnings GTest::gtest GTest::gmock
                      opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d opencv_photo)
# eval/src: the tests of private parts (hamming_match_test.cpp).
target_include_directories(testbench_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HALFDR_SOURCE_DIR}/testbench/eval/src)
target_compile_definitions(testbench_tests PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}")
gtest_discover_tests(testbench_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# Real stereo pairs with true disparity (Middlebury Cones and 2006), beside the repository:
# accuracy gates, skipped where the data is absent.
add_executable(middlebury_tests testbench/eval/middlebury_test.cpp test_main.cpp test_support.cpp)
target_link_libraries(middlebury_tests PRIVATE halfdr_testbench halfdr_warnings GTest::gtest GTest::gmock opencv_imgproc)
target_include_directories(middlebury_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(middlebury_tests PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}"
                                                    HALFDR_SHARED_DATA_DIR="${HALFDR_SHARED_DATA_DIR}")
gtest_discover_tests(middlebury_tests TEST_PREFIX accuracy. DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS accuracy ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# The arm area's tests again, in a program that links GLVND's libOpenGL ahead of
# halfdr_pipeline, as a program linking OpenCV's highgui first does.
if(HALFDR_WITH_OSMESA)
  find_package(OpenGL REQUIRED COMPONENTS OpenGL)
  add_executable(arm_area_opengl_first_tests pipeline/robot/arm_area_opengl_first_test.cpp
                 pipeline/robot/arm_area_test.cpp test_main.cpp test_support.cpp)
  target_link_libraries(arm_area_opengl_first_tests PRIVATE OpenGL::OpenGL halfdr_pipeline halfdr_warnings
                        GTest::gtest GTest::gmock opencv_imgproc)
  target_include_directories(arm_area_opengl_first_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(arm_area_opengl_first_tests PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}"
                                                                 HALFDR_TEST_WITH_OSMESA=1)
  gtest_discover_tests(arm_area_opengl_first_tests TEST_PREFIX opengl_first. DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
endif()

# Unit tests of sim/.
add_executable(sim_tests
  sim/physics/physics_test.cpp
  sim/render/shade_lanes_test.cpp
  sim/sensor/fidelity_test.cpp
  sim/sensor/noise_lanes_test.cpp
  sim/render/simulator_frame_source_test.cpp
  sim/render/simulator_test.cpp
  sim/scene/scene_generator_test.cpp
  sim/scene/scene_test.cpp
  sim/scene/texture_test.cpp
  sim/sensor/sensor_noise_test.cpp
  sim/truth/open_truth_test.cpp
  sim/truth/simulated_dataset_test.cpp
  sim/truth/sweep_results_test.cpp
  sim/truth/sweep_report_test.cpp
  sim/truth/sweep_run_test.cpp
  sim/calibration/board_views_test.cpp
  sim/truth/sweep_test.cpp
  test_main.cpp
  test_support.cpp
)
target_link_libraries(sim_tests PRIVATE halfdr_sim halfdr_pipeline halfdr_warnings opencv_calib3d GTest::gtest GTest::gmock
                      opencv_imgproc opencv_imgcodecs)
# sim/src: the tests of the renderer's private parts (shade_lanes_test.cpp).
target_include_directories(sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HALFDR_SOURCE_DIR}/sim/src)
target_compile_definitions(sim_tests PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}"
                                             HALFDR_TEST_WITH_OSMESA=$<BOOL:${HALFDR_WITH_OSMESA}>)
# The unit-test programs compile as unity builds too, as the libraries do: most of a test
# file's compile time is GoogleTest's headers, parsed once per batch of 8. Some files are
# compiled alone: test files whose file-local helpers share names with another's.
set_target_properties(pipeline_tests testbench_tests sim_tests PROPERTIES ${HALFDR_UNITY})
set_source_files_properties(
  pipeline/method/inpaint_test.cpp pipeline/method/landing_scan_test.cpp pipeline/method/rectified_search_test.cpp pipeline/method/visibility_test.cpp
  sim/calibration/board_views_test.cpp sim/render/simulator_test.cpp sim/truth/sweep_report_test.cpp
  sim/truth/sweep_results_test.cpp testbench/eval/stereo_import_test.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# The command line as a user runs it: exit codes and the messages on stderr.
function(halfdr_cli_test name)
  cmake_parse_arguments(ARG "FAIL" "EXPECT" "ARGS" ${ARGN})
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> "-DARGS=${ARG_ARGS}"
                   "-DEXPECT=${ARG_EXPECT}" -DFAIL=${ARG_FAIL}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/run_cli.cmake)
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
endfunction()
include(tools/cli_tests.cmake)

add_test(NAME robots.hp3j_meshes_reproducible
         COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:hp3j_meshes>
                 -DSHIPPED=${HALFDR_SOURCE_DIR}/robots/hp3j/meshes
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/meshes_work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/meshes_reproducible.cmake)

# The tests added with add_test above and in tools/cli_tests.cmake that are not
# halfdr_cli_test calls.
set_tests_properties(robots.hp3j_meshes_reproducible cli.render_deterministic cli.paper_scene_digests cli.render_then_run
                     PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# Without OSMesa there is no arm rasterizer: the command-line tests that run the pipeline
# from the robot model are not run (CTest lists them as disabled; the unit tests that need
# it skip themselves, SKIP_WITHOUT_OSMESA), and halfdr must say what is missing.
if(NOT HALFDR_WITH_OSMESA)
  get_property(all_tests DIRECTORY PROPERTY TESTS)
  list(FILTER all_tests INCLUDE REGEX "^accuracy\\.")
  set_tests_properties(${all_tests} cli.paper_scene_digests cli.dispatch_invariance cli.eval_report cli.sweep_grid cli.report_sweep
                       PROPERTIES DISABLED TRUE)
  if(TEST cli.demo)
    set_tests_properties(cli.demo PROPERTIES DISABLED TRUE)
  endif()
  halfdr_cli_test(run_without_osmesa FAIL ARGS "run|--scene|${paper_scene}|--frames|130|--out|out"
                  EXPECT "the arm area needs OSMesa, and this halfdr was built without it: install libosmesa6-dev")
endif()

# Without OpenNI2, the live drivers say how to get them.
if(NOT HALFDR_WITH_OPENNI2)
  halfdr_cli_test(run_without_openni2 FAIL
                  ARGS "run|--driver|openni2|--rig|${paper_rig}|--joints|${hp3j}/debris_removal_orbit.yaml|--out|out"
                  EXPECT "--driver openni2: this halfdr was built without OpenNI2; install libopenni2-dev")
endif()

# How fast a command stops on a signal is measured alone on the machine (RUN_SERIAL) against
# 1 s; a sanitizer build is some times slower.
set(stop_limit_s 1)
if(HALFDR_SANITIZE)
  set(stop_limit_s 5)
endif()

# The live OpenNI2 path on halfdr's simulated sensors (tests/tools/openni2_sim.sh).
if(HALFDR_WITH_OPENNI2)
  foreach(scenario live_matches_inprocess record_playback one_sided faults unplug interrupt stdin_joints)
    add_test(NAME openni2.${scenario}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/openni2_sim.sh ${scenario} $<TARGET_FILE:halfdr>
                     ${HALFDR_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/openni2_work/${scenario})
    set_tests_properties(openni2.${scenario} PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" LABELS openni2
                         TIMEOUT 300)
  endforeach()
  set_tests_properties(openni2.interrupt PROPERTIES RUN_SERIAL TRUE
                       ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT};HALFDR_TEST_STOP_LIMIT_S=${stop_limit_s}")
  # Two real Kinect recordings (../shared/data/real-oni; skipped where absent), read back
  # from what record and run write (tests/tools/real_oni.sh).
  find_program(HALFDR_PYTHON3 python3)
  foreach(scenario recordings one_sided)
    add_test(NAME openni2.real_oni_${scenario}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/real_oni.sh ${scenario} $<TARGET_FILE:halfdr>
                     ${HALFDR_SOURCE_DIR} ${HALFDR_SHARED_DATA_DIR} ${CMAKE_CURRENT_BINARY_DIR}/openni2_work/real_${scenario}
                     "${HALFDR_PYTHON3}")
    set_tests_properties(openni2.real_oni_${scenario} PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}"
                         LABELS openni2 TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
endif()

# Bad input of every kind, each with its one-line message (tests/tools/hostile_input.sh).
add_test(NAME cli.hostile_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/hostile_input.sh $<TARGET_FILE:halfdr> ${HALFDR_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work/hostile_input)
set_tests_properties(cli.hostile_input PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" TIMEOUT 600)

# render, run, eval and sweep stopped by SIGINT or SIGTERM (tests/tools/stop_on_signal.sh).
add_test(NAME cli.stop_on_signal
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/stop_on_signal.sh $<TARGET_FILE:halfdr> ${HALFDR_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work/stop_on_signal ${stop_limit_s})
set_tests_properties(cli.stop_on_signal PROPERTIES RUN_SERIAL TRUE ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" TIMEOUT 300)
if(NOT HALFDR_WITH_OSMESA)
  set_tests_properties(cli.stop_on_signal PROPERTIES DISABLED TRUE)  # it runs the pipeline on the robot model
endif()

# The video writer and the image writer (tests/tools/), built from the command line's sources.
add_executable(tools_tests tools/video_out_test.cpp tools/image_writer_test.cpp ${HALFDR_SOURCE_DIR}/tools/video_out.cpp
                           ${HALFDR_SOURCE_DIR}/tools/image_writer.cpp test_main.cpp test_support.cpp)
target_link_libraries(tools_tests PRIVATE halfdr_testbench halfdr_warnings GTest::gtest GTest::gmock opencv_imgcodecs
                      opencv_imgproc opencv_videoio)
target_include_directories(tools_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${HALFDR_SOURCE_DIR}/tools)
target_compile_definitions(tools_tests PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}")
gtest_discover_tests(tools_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# halfdr serve's server: what it serves and what it refuses (tests/server/stream_server_test.cpp).
add_executable(stream_server_tests server/stream_server_test.cpp test_main.cpp)
target_link_libraries(stream_server_tests PRIVATE halfdr_server halfdr_warnings GTest::gtest GTest::gmock)
target_compile_options(stream_server_tests PRIVATE ${HALFDR_BEAST_WARNINGS})
gtest_discover_tests(stream_server_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")

# halfdr serve in headless Chromium (tests/tools/serve_browser.cpp); skipped without it.
add_executable(serve_browser tools/serve_browser.cpp)
target_link_libraries(serve_browser PRIVATE halfdr_warnings nlohmann_json::nlohmann_json)
foreach(scenario controls sensor_lost)
  add_test(NAME serve.browser_${scenario}
           COMMAND serve_browser ${scenario} $<TARGET_FILE:halfdr> ${HALFDR_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/serve_work/${scenario})
  set_tests_properties(serve.browser_${scenario} PROPERTIES LABELS serve SKIP_RETURN_CODE 77 TIMEOUT 300
                       ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
endforeach()
if(NOT HALFDR_WITH_OSMESA)
  set_tests_properties(serve.browser_controls serve.browser_sensor_lost PROPERTIES DISABLED TRUE)  # the arm area
endif()
if(NOT HALFDR_WITH_OPENNI2)
  set_tests_properties(serve.browser_sensor_lost PROPERTIES DISABLED TRUE)  # the simulated sensors
endif()

# A sweep on a one-node Slurm cluster started by the test, as the README runs it
# (tests/tools/slurm_sweep.sh). It needs slurm-wlm and munge (tools/setup installs them) and
# root for Slurm's daemons, and skips itself without them.
add_test(NAME slurm.sweep_four_shards
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/slurm_sweep.sh $<TARGET_FILE:halfdr> ${HALFDR_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm_work)
set_tests_properties(slurm.sweep_four_shards PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900
                     ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}")
if(NOT HALFDR_WITH_OSMESA)
  set_tests_properties(slurm.sweep_four_shards PROPERTIES DISABLED TRUE)  # the sweep runs the pipeline
endif()

# The size limit on the project's sources (tests/tools/source_limits.cmake).
add_test(NAME sources.at_most_500_lines
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${HALFDR_SOURCE_DIR} -DMAX_LINES=500
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/source_limits.cmake)

# No function over 80 lines, class members included (tests/tools/function_limits.cmake).
add_test(NAME sources.functions_at_most_80_lines
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${HALFDR_SOURCE_DIR} -DMAX_LINES=80
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/function_limits.cmake)
# ... and the check sees a member defined in its class's body: a tree whose one header
# holds an 81-line member must fail it, by that member's name.
set(long_member "struct Long {\n  int Count() const {\n")
foreach(i RANGE 1 78)
  string(APPEND long_member "    // line ${i}\n")
endforeach()
string(APPEND long_member "    return 0;\n  }\n};\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/function_limits_case/pipeline/long.h "${long_member}")
add_test(NAME sources.function_limits_sees_class_members
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_BINARY_DIR}/function_limits_case -DMAX_LINES=80
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/function_limits.cmake)
set_tests_properties(sources.function_limits_sees_class_members PROPERTIES
                     PASS_REGULAR_EXPRESSION "pipeline/long.h:Count: 81 lines")

# The documentation: docs/cli.md is what the command line's help says now, and every
# citation of README.md or docs/ in the tree, and every link between them, resolves.
add_test(NAME docs.cli_reference_is_current
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:halfdr> -DSOURCE_DIR=${HALFDR_SOURCE_DIR}
                 -DOUT=${HALFDR_SOURCE_DIR}/docs/cli.md -DCHECK=ON -P ${HALFDR_SOURCE_DIR}/cmake/cli_reference.cmake)
add_test(NAME docs.citations_resolve
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${HALFDR_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/doc_links.cmake)

# The installed package: cmake --install into a temporary prefix outside the source tree
# (under HALFDR_INSTALL_TEST_TMP), a consumer project built against it with
# find_package(halfdr), and the installed halfdr run from there.
set(HALFDR_INSTALL_TEST_TMP /tmp CACHE PATH "Where install.package makes its temporary prefix (outside the source tree)")
set(install_openni2_dir "")
if(HALFDR_WITH_OPENNI2)
  set(install_openni2_dir ${HALFDR_INSTALL_OPENNI2_DIR})
endif()
add_test(NAME install.package
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${HALFDR_SOURCE_DIR} -DBUILD=${CMAKE_BINARY_DIR} -DBUILD_EXE=$<TARGET_FILE:halfdr>
                 -DSCENE=${HALFDR_SOURCE_DIR}/scenes/paper_debris.yaml
                 -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer -DTMP=${HALFDR_INSTALL_TEST_TMP}
                 "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DBINDIR=${CMAKE_INSTALL_BINDIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DDATADIR=${HALFDR_INSTALL_DATADIR}
                 -DCMAKEDIR=${HALFDR_INSTALL_CMAKEDIR} -DOPENNI2_DIR=${install_openni2_dir} -DSANITIZE=${HALFDR_SANITIZE}
                 -DVERSION=${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install.package PROPERTIES ENVIRONMENT "${HALFDR_TEST_ENVIRONMENT}" LABELS install TIMEOUT 300)

# The libraries' order, held by the build (tests/structure).
add_subdirectory(structure)
