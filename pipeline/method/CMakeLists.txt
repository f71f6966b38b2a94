# The method: the hidden area, the side depths, the visibility rule, the background memory,
# the color transfer, the fill and the blend (docs/method.md).
halfdr_library(method
  SOURCES src/background_memory.cpp src/memory_rows.cpp src/color_transfer.cpp src/cover_colors.cpp src/side_depth.cpp
          src/half_dr.cpp src/hidden_area.cpp src/hidden_area_names.cpp src/landing_scan.cpp src/inpaint.cpp
          src/rectified_search.cpp src/params.cpp src/visibility.cpp
  PUBLIC halfdr_input
  PRIVATE opencv_imgproc opencv_photo TBB::tbb)
set_source_files_properties(src/landing_scan.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
