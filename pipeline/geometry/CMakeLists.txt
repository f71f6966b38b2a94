# Cameras, poses, rigs and their file formats, rectification and calibration.
halfdr_library(geometry
  SOURCES src/calibration.cpp src/camera.cpp src/lens_fit.cpp src/pose.cpp src/pose_yaml.cpp src/rectification.cpp src/rig.cpp
          src/rig_formats.cpp
  PUBLIC halfdr_common
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d)
