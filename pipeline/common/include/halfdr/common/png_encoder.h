#pragma once

// halfdr's PNG encoder: the bytes libpng writes for OpenCV's cv::imwrite without
// parameters (the "sub" filter, zlib level 1 with run-length matching), written without
// libpng's row-by-row machinery (docs/formats.md#images). It is the same file, a tenth
// faster to make; zlib does the compressing.

#include <string>

#include <opencv2/core.hpp>

namespace halfdr {

// `image` as a PNG file in `png`: 8- or 16-bit, with 1, 3 (BGR) or 4 (BGRA) channels, byte
// for byte what cv::imencode(".png", image) gives. Other images are encoded by OpenCV.
// Throws InputError when the image cannot be encoded.
void EncodePng(const cv::Mat& image, std::string* png);

}  // namespace halfdr
