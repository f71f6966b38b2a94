# The arm: its URDF model and meshes, joint states, trajectories and the arm area it covers
# in each view.
halfdr_library(robot
  SOURCES src/arm_area.cpp src/joint_state.cpp src/robot_model.cpp src/triangle_mesh.cpp src/trajectory.cpp
  PUBLIC halfdr_geometry
  PRIVATE opencv_imgproc urdfdom::urdfdom_model assimp::assimp console_bridge::console_bridge PkgConfig::TINYXML TBB::tbb)
if(HALFDR_WITH_OSMESA)
  target_sources(halfdr_robot PRIVATE src/arm_area_osmesa.cpp)
  target_compile_definitions(halfdr_robot PRIVATE HALFDR_HAVE_OSMESA=1)
  target_link_libraries(halfdr_robot PRIVATE PkgConfig::OSMESA)
endif()
