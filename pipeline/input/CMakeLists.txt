# Where the frames come from: datasets, devices (OpenNI2), the triplet assembler, and the
# record headers of .oni recordings (read without OpenNI2).
halfdr_library(input
  SOURCES src/dataset.cpp src/device_uri.cpp src/frame_source.cpp src/oni_file.cpp src/playback_clock.cpp src/prefetch.cpp src/triplet_assembler.cpp
  PUBLIC halfdr_robot
  PRIVATE opencv_imgproc opencv_imgcodecs)
# Live and recorded sensors through OpenNI2 (openni2_source.h, openni2_recorder.h); without
# it the factories say how to enable it.
if(HALFDR_WITH_OPENNI2)
  target_sources(halfdr_input PRIVATE src/oni_clock.cpp src/openni2_recorder.cpp src/openni2_session.cpp src/openni2_source.cpp)
  target_link_libraries(halfdr_input PRIVATE PkgConfig::OPENNI2)
  halfdr_use_private_openni2(halfdr_input)
else()
  target_sources(halfdr_input PRIVATE src/openni2_unavailable.cpp)
endif()
