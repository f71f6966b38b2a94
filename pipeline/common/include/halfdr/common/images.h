#pragma once

// Reading and writing halfdr's images: one reader and one writer, each with one message for
// every way it fails.

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

namespace halfdr {

// Reads an image file as cv::imread does with `flags` (cv::IMREAD_UNCHANGED, ...), or throws
// InputError "PATH: cannot read the image (WHY); expected EXPECTED", where WHY is one of: no
// such file, a directory, a PNG cut off or with a damaged chunk, a JPEG cut off before its
// end, or data no decoder of OpenCV reads. A PNG's chunks are checked (lengths and CRCs)
// before it is decoded, and the data decoded from memory, so that neither OpenCV nor libpng
// prints a warning of its own: a bad image gives halfdr's one line.
cv::Mat ReadImage(const std::filesystem::path& path, int flags, const std::string& expected);

// Writes an image as PNG, fast (the bytes of OpenCV's speed setting, png_encoder.h), or
// throws InputError naming the file: the images of datasets, of halfdr run, view, texture
// and calibrate render. The file appears whole or not at all (written beside, then renamed).
void WritePng(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace halfdr
