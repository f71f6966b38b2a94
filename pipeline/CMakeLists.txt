# halfdr_pipeline: what runs with real sensors. No Embree, no Bullet.
add_library(halfdr_pipeline
  src/arm_area.cpp
  src/camera.cpp
  src/dataset.cpp
  src/error.cpp
  src/frame_source.cpp
  src/geometry.cpp
  src/half_dr.cpp
  src/hidden_area.cpp
  src/rig.cpp
  src/robot_model.cpp
  src/trajectory.cpp
  src/yaml_fields.cpp
)
add_library(halfdr::pipeline ALIAS halfdr_pipeline)
target_include_directories(halfdr_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(halfdr_pipeline
  PUBLIC Eigen3::Eigen yaml-cpp opencv_core
  PRIVATE halfdr_warnings opencv_imgproc opencv_imgcodecs opencv_calib3d urdfdom::urdfdom_model assimp::assimp
          console_bridge::console_bridge PkgConfig::TINYXML)

if(HALFDR_WITH_OSMESA)
  target_sources(halfdr_pipeline PRIVATE src/arm_area_osmesa.cpp)
  target_compile_definitions(halfdr_pipeline PRIVATE HALFDR_HAVE_OSMESA=1)
  target_link_libraries(halfdr_pipeline PRIVATE PkgConfig::OSMESA)
endif()
