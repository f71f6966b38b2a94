#include "halfdr/common/images.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "test_support.h"

namespace halfdr {
namespace {

using testing::ScratchDir;

std::string Bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A 16-bit depth image with a gradient, as a dataset holds one.
cv::Mat Depth() {
  cv::Mat depth(12, 20, CV_16UC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(1000 + 37 * u + 101 * v);
  }
  return depth;
}

TEST(ReadImageTest, WhatWritePngWroteReadsBackTheSame) {
  const ScratchDir dir;
  const cv::Mat depth = Depth();
  WritePng(dir.path() / "d.png", depth);
  const cv::Mat read = ReadImage(dir.path() / "d.png", cv::IMREAD_UNCHANGED, "a depth image");
  ASSERT_EQ(read.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(read, depth, cv::NORM_INF), 0.0);
  // As imread reads it, with the flags given.
  EXPECT_EQ(cv::norm(ReadImage(dir.path() / "d.png", cv::IMREAD_ANYDEPTH, "x"),
                     cv::imread((dir.path() / "d.png").string(), cv::IMREAD_ANYDEPTH), cv::NORM_INF),
            0.0);
}

TEST(ReadImageTest, EachWayItFailsIsOneMessageAndNothingElseOnStderr) {
  const ScratchDir dir;
  WritePng(dir.path() / "good.png", Depth());
  const std::string png = Bytes(dir.path() / "good.png");
  std::string bad_crc = png;
  bad_crc[45] = static_cast<char>(bad_crc[45] ^ 0x5A);  // inside the IDAT chunk's data
  cv::Mat color(8, 8, CV_8UC3, cv::Scalar(10, 200, 30));
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", color, jpeg);
  const struct {
    std::string name, bytes, why;
  } cases[] = {
      {"cut.png", png.substr(0, png.size() / 2), "a PNG cut off at byte " + std::to_string(png.size() / 2) + ", in its IDAT chunk"},
      {"crc.png", bad_crc, "a damaged PNG: its IDAT chunk at byte 33 fails its CRC"},
      {"header.png", png.substr(0, 20), "a PNG cut off at byte 20, in its IHDR chunk"},
      {"cut.jpg", std::string(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(jpeg.size() / 2)),
       "a JPEG cut off before its end"},
      {"text.png", "not an image\n", "not an image file OpenCV decodes"},
      {"empty.png", "", "an empty file"},
  };
  for (const auto& c : cases) {
    const std::filesystem::path file = dir.Write(c.name, c.bytes);
    ::testing::internal::CaptureStderr();
    EXPECT_INPUT_ERROR(ReadImage(file, cv::IMREAD_UNCHANGED, "a depth image"),
                       file.string() + ": cannot read the image (" + c.why + "); expected a depth image");
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << c.name;
  }
  EXPECT_INPUT_ERROR(ReadImage(dir.path() / "absent.png", cv::IMREAD_UNCHANGED, "x"),
                     "absent.png: cannot read the image (no such file); expected x");
  EXPECT_INPUT_ERROR(ReadImage(dir.path(), cv::IMREAD_UNCHANGED, "x"), ": cannot read the image (a directory); expected x");
}

}  // namespace
}  // namespace halfdr
