# halfdr_pipeline: what runs with real sensors. No Embree, no Bullet.
add_library(halfdr_pipeline SHARED
  src/arm_area.cpp
  src/camera.cpp
  src/dataset.cpp
  src/common/format.cpp
  src/error.cpp
  src/frame_source.cpp
  src/geometry.cpp
  src/half_dr.cpp
  src/hidden_area.cpp
  src/joint_state.cpp
  src/rig.cpp
  src/robot_model.cpp
  src/trajectory.cpp
  src/triplet_assembler.cpp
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

# Live and recorded sensors through OpenNI2 (openni2_source.h); without it the factory
# says how to enable it.
if(HALFDR_WITH_OPENNI2)
  target_sources(halfdr_pipeline PRIVATE src/openni2_source.cpp)
  target_link_libraries(halfdr_pipeline PRIVATE PkgConfig::OPENNI2)
  halfdr_use_private_openni2(halfdr_pipeline)
else()
  target_sources(halfdr_pipeline PRIVATE src/openni2_unavailable.cpp)
endif()
