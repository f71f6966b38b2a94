# Truth, metrics, baselines, gates, evaluation and the stereo importer.
halfdr_library(eval
  SOURCES src/baselines.cpp src/dataset_truth.cpp src/evaluation.cpp src/figure_text.cpp src/gates.cpp
          src/hamming_match.cpp src/metrics.cpp src/reprojection.cpp src/stereo_import.cpp src/truth.cpp
  PUBLIC halfdr_method
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d opencv_photo TBB::tbb)
# The matcher's popcount has an instruction of its own on AVX-512 processors with VPOPCNTDQ
# (Highway's AVX3_DL target, which it builds only when asked).
set_source_files_properties(src/hamming_match.cpp PROPERTIES COMPILE_DEFINITIONS HWY_WANT_AVX3_DL)
