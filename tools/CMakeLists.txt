add_executable(halfdr halfdr_main.cpp robot_command.cpp rig_command.cpp orbit_command.cpp demo_command.cpp
  render_command.cpp run_command.cpp image_writer.cpp record_command.cpp live_input.cpp live_view.cpp eval_command.cpp scene_command.cpp texture_command.cpp bench_command.cpp
  sensor_command.cpp sweep_command.cpp report_command.cpp pipeline_options.cpp import_command.cpp calibrate_command.cpp cli_checks.cpp stop_signals.cpp
  run_input.cpp serve_command.cpp video_out.cpp view_command.cpp gate_command.cpp gate_output.cpp ${CMAKE_CURRENT_BINARY_DIR}/serve_page.cpp)
# The command files share one heavy set of headers (CLI11, nlohmann-json, OpenCV, the
# libraries'): compiled in batches, each batch parses them once. This halves the tools'
# compile time, which was half of the whole build's.
set_target_properties(halfdr PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# halfdr serve's page, compiled in: the server reads nothing from disk.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/serve_page.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/serve_page.html -DOUT=${CMAKE_CURRENT_BINARY_DIR}/serve_page.cpp
          -DNAME=kServePage -DNAMESPACE=halfdr::cli -P ${HALFDR_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS serve_page.html ${HALFDR_SOURCE_DIR}/cmake/embed_text.cmake VERBATIM)
target_link_libraries(halfdr PRIVATE halfdr_sim halfdr_pipeline halfdr_report halfdr_server halfdr_warnings CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc opencv_videoio opencv_highgui)
# The data: HALFDR_DATA_DIR when set, else the installed share/halfdr beside the binary
# (HALFDR_DATA_FROM_BIN, relative to its directory) when it exists, else the source tree.
halfdr_relative_dir(halfdr_data_from_bin ${CMAKE_INSTALL_BINDIR} ${HALFDR_INSTALL_DATADIR})
target_compile_definitions(halfdr PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}"
                                          HALFDR_DATA_FROM_BIN="${halfdr_data_from_bin}")
halfdr_install_rpath(halfdr ${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_LIBDIR})
install(TARGETS halfdr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Regenerates robots/hp3j/meshes (see robots/hp3j/README.md).
add_executable(hp3j_meshes hp3j_meshes.cpp)
target_link_libraries(hp3j_meshes PRIVATE halfdr_warnings halfdr_pipeline assimp::assimp)

if(HALFDR_BENCHMARKS)
  add_executable(pipeline_bench bench/pipeline_bench.cpp)
  target_link_libraries(pipeline_bench PRIVATE halfdr_sim halfdr_pipeline halfdr_warnings benchmark::benchmark)
  target_compile_definitions(pipeline_bench PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}")
  # The command line end to end: runs the halfdr binary beside it.
  add_executable(cli_bench bench/cli_bench.cpp)
  target_link_libraries(cli_bench PRIVATE halfdr_warnings halfdr_pipeline benchmark::benchmark)  # the version (HALFDR_BENCHMARK_MAIN)
  target_compile_definitions(cli_bench PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}")
  add_dependencies(cli_bench halfdr)
  # halfdr serve's delivery to WebSocket clients on loopback.
  add_executable(serve_bench bench/serve_bench.cpp)
  target_link_libraries(serve_bench PRIVATE halfdr_server halfdr_sim halfdr_pipeline halfdr_warnings
                        benchmark::benchmark opencv_imgcodecs)
  target_compile_definitions(serve_bench PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}")
  target_compile_options(serve_bench PRIVATE ${HALFDR_BEAST_WARNINGS})
endif()
