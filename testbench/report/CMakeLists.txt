# The evaluation's HTML report and its SVG charts; the speed targets of the benchmarks.
halfdr_library(report
  SOURCES src/report.cpp src/speed_targets.cpp src/svg_chart.cpp
  PUBLIC halfdr_display nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc opencv_imgcodecs)
