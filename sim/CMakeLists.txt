# halfdr_sim: what only the simulator needs (Embree, Bullet). Depends on the pipeline,
# never the other way round.
add_library(halfdr_sim SHARED
  src/physics/arm_links.cpp
  src/physics/bullet_world.cpp
  src/physics/debris_scatter.cpp
  src/physics/physics_world.cpp
  src/render/embree_scene.cpp
  src/render/ground_truth.cpp
  src/render/shade_lanes.cpp
  src/render/shading.cpp
  src/render/tile_tracer.cpp
  src/calibration/board_views.cpp
  src/render/simulator.cpp
  src/render/simulator_frame_source.cpp
  src/scene/bodies.cpp
  src/scene/lights.cpp
  src/scene/materials.cpp
  src/scene/scene.cpp
  src/scene/scene_generator.cpp
  src/scene/texture.cpp
  src/sensor/sensor_model.cpp
  src/sensor/fidelity.cpp
  src/sensor/sensor_noise.cpp
  src/sensor/noise_lanes.cpp
  src/truth/open_truth.cpp
  src/truth/simulator_truth_source.cpp
  src/truth/simulated_dataset.cpp
  src/truth/sweep.cpp
  src/truth/sweep_results.cpp
  src/truth/sweep_report.cpp
  src/truth/sweep_run.cpp
)
add_library(halfdr::sim ALIAS halfdr_sim)
set_target_properties(halfdr_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(halfdr_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(halfdr_sim
  PUBLIC halfdr_pipeline halfdr_testbench opencv_core nlohmann_json::nlohmann_json
  PRIVATE halfdr_warnings embree PkgConfig::BULLET TBB::tbb opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d opencv_photo)
# Highway's per-target builds include their own file through src/ (HWY_TARGET_INCLUDE).
# (No fused multiply-adds anywhere, as the top-level CMakeLists.txt says: each lane rounds as
# the scalar shading and noise do, and a hit's distance as ExactHit computes it.)
target_include_directories(halfdr_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(halfdr_sim PROPERTIES ${HALFDR_UNITY})
set_source_files_properties(src/sensor/noise_lanes.cpp src/render/shade_lanes.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
halfdr_install_rpath(halfdr_sim ${CMAKE_INSTALL_LIBDIR} ${CMAKE_INSTALL_LIBDIR})
install(TARGETS halfdr_sim EXPORT halfdrTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/halfdr/sim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/halfdr)

if(HALFDR_BENCHMARKS)
  add_executable(sim_bench bench/sim_bench.cpp)
  target_link_libraries(sim_bench PRIVATE halfdr_sim halfdr_warnings embree TBB::tbb benchmark::benchmark)
  target_compile_definitions(sim_bench PRIVATE HALFDR_SOURCE_DIR="${HALFDR_SOURCE_DIR}")
endif()

# The simulator as an OpenNI2 driver (three simulated Xtion devices), placed in the build
# tree's private OpenNI2 driver directory (see the top-level CMakeLists.txt).
if(HALFDR_WITH_OPENNI2)
  add_library(halfdr_sim_openni2_driver MODULE
    openni2_driver/sim_config.cpp
    openni2_driver/sim_device.cpp
    openni2_driver/sim_device_driver.cpp
    openni2_driver/sim_feed.cpp
  )
  target_link_libraries(halfdr_sim_openni2_driver PRIVATE halfdr_sim halfdr_warnings PkgConfig::OPENNI2 opencv_imgproc)
  target_include_directories(halfdr_sim_openni2_driver SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIRS})
  set_target_properties(halfdr_sim_openni2_driver PROPERTIES
    OUTPUT_NAME HalfdrSimDevice PREFIX lib SUFFIX .so.0
    LIBRARY_OUTPUT_DIRECTORY ${HALFDR_OPENNI2_DRIVER_DIR}
    CXX_VISIBILITY_PRESET hidden)
  # Kept mapped after OpenNI2 unloads it at shutdown, so that leak reports can name its code.
  target_link_options(halfdr_sim_openni2_driver PRIVATE -Wl,-z,nodelete)
  halfdr_install_rpath(halfdr_sim_openni2_driver ${HALFDR_INSTALL_OPENNI2_DIR}/OpenNI2/Drivers ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS halfdr_sim_openni2_driver LIBRARY DESTINATION ${HALFDR_INSTALL_OPENNI2_DIR}/OpenNI2/Drivers)
endif()
