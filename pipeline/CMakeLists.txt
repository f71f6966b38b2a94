# halfdr_pipeline: what runs with real sensors. No Embree, no Bullet.
add_library(halfdr_pipeline SHARED
  src/common/data_path.cpp
  src/common/error.cpp
  src/common/files.cpp
  src/common/markup.cpp
  src/common/portable_libm.cpp
  src/common/version.cpp
  src/common/format.cpp
  src/common/simd.cpp
  src/common/worker_threads.cpp
  src/common/yaml_fields.cpp
  src/eval/baselines.cpp
  src/eval/dataset_truth.cpp
  src/eval/evaluation.cpp
  src/eval/figure_text.cpp
  src/eval/gates.cpp
  src/eval/hamming_match.cpp
  src/eval/metrics.cpp
  src/eval/reprojection.cpp
  src/eval/stereo_import.cpp
  src/eval/truth.cpp
  src/geometry/calibration.cpp
  src/geometry/camera.cpp
  src/geometry/pose.cpp
  src/geometry/pose_yaml.cpp
  src/geometry/rectification.cpp
  src/geometry/rig.cpp
  src/geometry/rig_formats.cpp
  src/input/dataset.cpp
  src/input/device_uri.cpp
  src/input/frame_source.cpp
  src/input/triplet_assembler.cpp
  src/method/background_memory.cpp
  src/method/memory_rows.cpp
  src/method/color_transfer.cpp
  src/method/side_depth.cpp
  src/method/half_dr.cpp
  src/method/hidden_area.cpp
  src/method/visibility.cpp
  src/method/cover_colors.cpp
  src/display/colorize.cpp
  src/display/palette.cpp
  src/display/ticks.cpp
  src/method/hidden_area_names.cpp
  src/method/landing_scan.cpp
  src/method/inpaint.cpp
  src/method/rectified_search.cpp
  src/method/params.cpp
  src/robot/arm_area.cpp
  src/robot/joint_state.cpp
  src/robot/robot_model.cpp
  src/robot/triangle_mesh.cpp
  src/robot/trajectory.cpp
)
add_library(halfdr::pipeline ALIAS halfdr_pipeline)
# Highway's per-target builds include their own file through src/ (HWY_TARGET_INCLUDE).
target_include_directories(halfdr_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The matcher's popcount has an instruction of its own on AVX-512 processors with VPOPCNTDQ
# (Highway's AVX3_DL target, which it builds only when asked).
set_source_files_properties(src/eval/hamming_match.cpp PROPERTIES COMPILE_DEFINITIONS HWY_WANT_AVX3_DL)
# The shipped data when nothing else says where it is (halfdr/common/data_path.h).
set_source_files_properties(src/common/data_path.cpp PROPERTIES COMPILE_DEFINITIONS HALFDR_BUILD_DATA_DIR="${HALFDR_SOURCE_DIR}")
set_source_files_properties(src/common/version.cpp PROPERTIES COMPILE_DEFINITIONS HALFDR_VERSION="${PROJECT_VERSION}")
# The git commit, looked up at every build (cmake/git_commit.cmake) into a generated header
# that only version.cpp includes.
set(HALFDR_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/halfdr_commit.h)
add_custom_target(halfdr_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${HALFDR_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${HALFDR_COMMIT_HEADER}
  COMMENT "halfdr: the git commit for --version and the JSON outputs")
add_dependencies(halfdr_pipeline halfdr_commit)
set_property(SOURCE src/common/version.cpp APPEND PROPERTY INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_target_properties(halfdr_pipeline PROPERTIES EXPORT_NAME pipeline)
target_include_directories(halfdr_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(halfdr_pipeline
  PUBLIC Eigen3::Eigen yaml-cpp opencv_core nlohmann_json::nlohmann_json
  PRIVATE halfdr_warnings opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d opencv_photo urdfdom::urdfdom_model assimp::assimp
          console_bridge::console_bridge PkgConfig::TINYXML TBB::tbb)

if(HALFDR_WITH_OSMESA)
  target_sources(halfdr_pipeline PRIVATE src/robot/arm_area_osmesa.cpp)
  target_compile_definitions(halfdr_pipeline PRIVATE HALFDR_HAVE_OSMESA=1)
  target_link_libraries(halfdr_pipeline PRIVATE PkgConfig::OSMESA)
endif()

# Live and recorded sensors through OpenNI2 (openni2_source.h, openni2_recorder.h); without
# it the factories say how to enable it.
if(HALFDR_WITH_OPENNI2)
  target_sources(halfdr_pipeline PRIVATE
    src/input/oni_clock.cpp
    src/input/openni2_recorder.cpp
    src/input/openni2_session.cpp
    src/input/openni2_source.cpp
  )
  target_link_libraries(halfdr_pipeline PRIVATE PkgConfig::OPENNI2)
  halfdr_use_private_openni2(halfdr_pipeline)
else()
  target_sources(halfdr_pipeline PRIVATE src/input/openni2_unavailable.cpp)
endif()

install(TARGETS halfdr_pipeline EXPORT halfdrTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/halfdr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
