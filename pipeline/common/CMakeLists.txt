# What every part uses: errors, files, formatting, YAML fields, the data path, the version,
# SIMD dispatch, worker threads.
halfdr_library(common
  SOURCES src/csv.cpp src/data_path.cpp src/error.cpp src/files.cpp src/format.cpp src/images.cpp src/json_lines.cpp src/png_encoder.cpp src/markup.cpp src/portable_libm.cpp
          src/simd.cpp src/version.cpp src/worker_threads.cpp src/yaml_fields.cpp
  PUBLIC Eigen3::Eigen yaml-cpp opencv_core nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb opencv_imgcodecs opencv_imgproc ZLIB::ZLIB)
# The shipped data when nothing else says where it is (halfdr/common/data_path.h).
set_source_files_properties(src/data_path.cpp PROPERTIES COMPILE_DEFINITIONS HALFDR_BUILD_DATA_DIR="${HALFDR_SOURCE_DIR}")
set_source_files_properties(src/version.cpp PROPERTIES COMPILE_DEFINITIONS HALFDR_VERSION="${PROJECT_VERSION}")
# The git commit, looked up at every build (cmake/git_commit.cmake) into a generated header
# that only version.cpp includes.
set(HALFDR_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/halfdr_commit.h)
add_custom_target(halfdr_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${HALFDR_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${HALFDR_COMMIT_HEADER}
  COMMENT "halfdr: the git commit for --version and the JSON outputs")
add_dependencies(halfdr_common halfdr_commit)
set_property(SOURCE src/version.cpp APPEND PROPERTY INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/generated)
