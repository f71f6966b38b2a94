// InpaintTelea (inpaint.h) against OpenCV's inpainting over the whole image: the same
// pixels for masks in the middle, at each border and corner, in pieces far apart, of one
// pixel, for radii of 1 to 9 px, and a copy for an empty mask.
#include "halfdr/method/inpaint.h"

#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "test_support.h"

namespace halfdr {
namespace {

constexpr int kWidth = 200;
constexpr int kHeight = 150;

cv::Mat Texture() {
  cv::Mat image(kHeight, kWidth, CV_8UC3);
  cv::RNG rng(4242);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, cv::Size(7, 7), 2.0);
  return image;
}

TEST(InpaintTest, InTheMasksBoxItIsTheWholeImagesInpainting) {
  const cv::Mat image = Texture();
  const std::vector<std::vector<cv::Rect>> masks = {{cv::Rect(70, 50, 60, 40)},
                                                    {cv::Rect(0, 0, 30, 25)},
                                                    {cv::Rect(kWidth - 40, kHeight - 12, 40, 12)},
                                                    {cv::Rect(0, 60, 12, 60), cv::Rect(kWidth - 9, 20, 9, 100)},
                                                    {cv::Rect(100, 0, 3, kHeight)},
                                                    {cv::Rect(60, 60, 1, 1)}};
  for (double radius : {1.0, 5.0, 9.0}) {
    for (std::size_t i = 0; i < masks.size(); ++i) {
      cv::Mat mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
      for (const cv::Rect& r : masks[i]) mask(r).setTo(255);
      cv::Mat whole;
      cv::inpaint(image, mask, whole, radius, cv::INPAINT_TELEA);
      EXPECT_EQ(cv::norm(InpaintTelea(image, mask, radius), whole, cv::NORM_INF), 0.0) << "mask " << i << ", radius " << radius;
    }
  }
  const cv::Mat copy = InpaintTelea(image, cv::Mat::zeros(kHeight, kWidth, CV_8UC1));
  EXPECT_EQ(cv::norm(copy, image, cv::NORM_INF), 0.0);
  EXPECT_NE(copy.data, image.data);
}

}  // namespace
}  // namespace halfdr
