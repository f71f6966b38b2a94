# The evaluation's HTML report and its SVG charts.
halfdr_library(report
  SOURCES src/report.cpp src/svg_chart.cpp
  PUBLIC halfdr_display nlohmann_json::nlohmann_json
  PRIVATE opencv_imgproc opencv_imgcodecs)
