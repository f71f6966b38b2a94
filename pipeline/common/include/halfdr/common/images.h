#pragma once

// Writing halfdr's images: one writer, one speed setting, one message for every way it fails.

#include <filesystem>

#include <opencv2/core.hpp>

namespace halfdr {

// Writes an image as PNG, fast (OpenCV's speed setting), or throws InputError naming the
// file: the images of datasets, of halfdr run, view, texture and calibrate render.
void WritePng(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace halfdr
