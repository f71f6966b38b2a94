#include "halfdr/common/png_encoder.h"

#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "halfdr/common/random.h"
#include "test_support.h"

namespace halfdr {
namespace {

// What OpenCV (libpng) writes for the image, without parameters.
std::string OpenCvPng(const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(".png", image, bytes));
  return std::string(bytes.begin(), bytes.end());
}

// An image of the type whose content is runs of one value between noise, like halfdr's
// outputs (flat masks and codes beside textured color), so that zlib's run-length matching,
// its literals and several blocks are all exercised.
cv::Mat Image(int rows, int cols, int type, Random* random) {
  cv::Mat image(rows, cols, type);
  const int bytes_per_row = static_cast<int>(image.elemSize()) * cols;
  for (int v = 0; v < rows; ++v) {
    auto* row = image.ptr<unsigned char>(v);
    const bool flat = random->Uniform() < 0.4;
    const auto level = static_cast<unsigned char>(random->Uniform(0.0, 256.0));
    for (int i = 0; i < bytes_per_row; ++i) {
      row[i] = flat || random->Uniform() < 0.5 ? level : static_cast<unsigned char>(random->Uniform(0.0, 256.0));
    }
  }
  return image;
}

TEST(EncodePngTest, WritesTheBytesOpenCvWritesForEveryTypeAndSize) {
  Random random(38);
  // From one pixel, through the sizes where libpng narrows zlib's window (up to 16 KiB of
  // rows), to a camera's image, whose data spans many IDAT chunks.
  const std::vector<cv::Size> sizes = {{1, 1}, {1, 9}, {9, 1}, {2, 3}, {7, 5}, {33, 17}, {64, 64}, {100, 41}, {128, 127}, {320, 240}, {640, 480}};
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    for (const cv::Size& size : sizes) {
      const cv::Mat image = Image(size.height, size.width, type, &random);
      std::string png;
      EncodePng(image, &png);
      EXPECT_EQ(png, OpenCvPng(image)) << cv::typeToString(type) << " " << size;
    }
  }
}

TEST(EncodePngTest, WritesFlatAndViewedImagesAsOpenCvDoes) {
  // All zeros (one long run), and a view into a larger image (rows not contiguous).
  const cv::Mat zeros = cv::Mat::zeros(480, 640, CV_8UC3);
  std::string png;
  EncodePng(zeros, &png);
  EXPECT_EQ(png, OpenCvPng(zeros));
  Random random(7);
  const cv::Mat big = Image(60, 90, CV_16UC1, &random);
  const cv::Mat view = big(cv::Rect(5, 7, 40, 30));
  EncodePng(view, &png);
  EXPECT_EQ(png, OpenCvPng(view));
  // What it decodes to is the image.
  const cv::Mat back = cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(back, view, cv::NORM_INF), 0.0);
}

TEST(EncodePngTest, RefusesAnEmptyImageAndLeavesOtherTypesToOpenCv) {
  std::string png;
  EXPECT_THROW(EncodePng(cv::Mat(), &png), InputError);
  const cv::Mat signed_image(4, 4, CV_16SC1, cv::Scalar(-3));
  EncodePng(signed_image, &png);
  EXPECT_EQ(png, OpenCvPng(signed_image));
}

}  // namespace
}  // namespace halfdr
