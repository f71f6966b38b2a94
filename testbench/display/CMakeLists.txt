# The pictures for people: the palette, color maps and axis ticks.
halfdr_library(display
  SOURCES src/colorize.cpp src/palette.cpp src/ticks.cpp
  PUBLIC halfdr_eval
  PRIVATE opencv_imgproc)
