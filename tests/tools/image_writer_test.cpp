#include "image_writer.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/png_encoder.h"
#include "test_support.h"

namespace halfdr::cli {
namespace {

using testing::ScratchDir;

std::string Bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The image numbered k: its pixels tell it apart from every other.
cv::Mat Numbered(int k, int type) {
  cv::Mat image(24, 32, type, cv::Scalar::all(0));
  cv::putText(image, std::to_string(k), {1, 20}, cv::FONT_HERSHEY_PLAIN, 1.2, cv::Scalar::all(200 + k % 50));
  image.at<std::uint8_t>(0, 0) = static_cast<std::uint8_t>(k);
  return image;
}

TEST(ImageWriterTest, EveryImageQueuedIsWrittenWholeByEachOfTheThreads) {
  const ScratchDir dir;
  // More images than the queue holds, of two sizes and types, so that the threads take
  // turns and the buffers of written images are reused for later copies.
  constexpr int kImages = 60;
  {
    ImageWriter writer(5, 2);
    cv::Mat image;
    for (int k = 0; k < kImages; ++k) {
      image = Numbered(k, k % 3 == 0 ? CV_8UC3 : CV_8UC1);
      writer.Write((dir.path() / (std::to_string(k) + ".png")).string(), image);
      image.setTo(cv::Scalar::all(255));  // the copy queued must not see this
    }
    writer.Finish();
  }
  for (int k = 0; k < kImages; ++k) {
    std::string expected;
    EncodePng(Numbered(k, k % 3 == 0 ? CV_8UC3 : CV_8UC1), &expected);
    EXPECT_EQ(Bytes(dir.path() / (std::to_string(k) + ".png")), expected) << k;
  }
  // Nothing half-written is left beside them.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().extension(), ".png") << entry.path();
    ++files;
  }
  EXPECT_EQ(files, kImages);
}

TEST(ImageWriterTest, AFailedWriteIsThrownNamingTheFile) {
  const ScratchDir dir;
  ImageWriter writer(4, 2);
  const std::string bad = (dir.path() / "no" / "such" / "x.png").string();
  writer.Write(bad, Numbered(1, CV_8UC1));
  try {
    writer.Finish();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(bad));
  }
}

}  // namespace
}  // namespace halfdr::cli
