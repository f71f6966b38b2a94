#include "halfdr/sim/scene/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/random.h"
#include "halfdr/common/error.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

using halfdr::testing::ScratchDir;
using halfdr::testing::SourcePath;

// u * width rounds in float, which moves the sample by about 1e-7 of the image's width,
// that is below 1e-5 of a texel for these small images; colors are in [0, 1].
constexpr float kSampleTolerance = 1e-5f;

cv::Mat RandomImage(int width, int height, std::uint64_t seed) {
  Random random(seed);
  cv::Mat bgr(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < 3 * width; ++x) bgr.ptr<std::uint8_t>(y)[x] = random.Next() & 0xFF;
  }
  return bgr;
}

cv::Mat Checkerboard(int size) {
  cv::Mat bgr(size, size, CV_8UC3);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const std::uint8_t value = (x + y) % 2 == 0 ? 255 : 0;
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(value, value, value);
    }
  }
  return bgr;
}

Eigen::Vector3f Texel(const Texture& texture, int x, int y) {
  const cv::Vec3f value = texture.image().at<cv::Vec3f>(y, x);
  return Eigen::Vector3f(value[0], value[1], value[2]);
}

float TexelU(const Texture& texture, double x) {
  return static_cast<float>((x + 0.5) / texture.width());
}
float TexelV(const Texture& texture, double y) {
  return static_cast<float>((y + 0.5) / texture.height());
}

TEST(TextureTest, FloatsAreLinearizedSrgb) {
  cv::Mat bgr(1, 3, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 128, 255);
  bgr.at<cv::Vec3b>(0, 1) = cv::Vec3b(10, 10, 10);
  bgr.at<cv::Vec3b>(0, 2) = cv::Vec3b(255, 255, 255);
  const Texture texture(bgr);
  ASSERT_EQ(texture.width(), 3);
  ASSERT_EQ(texture.height(), 1);
  ASSERT_EQ(texture.image().type(), CV_32FC3);
  // Reference values of the sRGB transfer function (IEC 61966-2-1); 1e-6 is float rounding.
  EXPECT_NEAR(Texel(texture, 0, 0)[0], 0.0f, 1e-6f);
  EXPECT_NEAR(Texel(texture, 0, 0)[1], 0.2158605f, 1e-6f);
  EXPECT_NEAR(Texel(texture, 0, 0)[2], 1.0f, 1e-6f);
  EXPECT_NEAR(Texel(texture, 1, 0)[0], 10 / 255.0f / 12.92f, 1e-6f);  // the linear segment
}

TEST(TextureTest, BilinearIsExactAtTexelCenters) {
  const Texture texture(RandomImage(7, 5, 11));
  for (int y = 0; y < texture.height(); ++y) {
    for (int x = 0; x < texture.width(); ++x) {
      const Eigen::Vector3f sample = texture.Sample(TexelU(texture, x), TexelV(texture, y));
      EXPECT_LT((sample - Texel(texture, x, y)).cwiseAbs().maxCoeff(), kSampleTolerance)
          << "texel (" << x << ", " << y << "): " << sample.transpose() << " vs "
          << Texel(texture, x, y).transpose();
    }
  }
}

TEST(TextureTest, MidpointBetweenTexelsIsTheirAverage) {
  const Texture texture(RandomImage(7, 5, 12));
  for (int y = 0; y + 1 < texture.height(); ++y) {
    for (int x = 0; x + 1 < texture.width(); ++x) {
      const Eigen::Vector3f across = texture.Sample(TexelU(texture, x + 0.5), TexelV(texture, y));
      const Eigen::Vector3f down = texture.Sample(TexelU(texture, x), TexelV(texture, y + 0.5));
      const Eigen::Vector3f corner =
          texture.Sample(TexelU(texture, x + 0.5), TexelV(texture, y + 0.5));
      const Eigen::Vector3f expected_across = (Texel(texture, x, y) + Texel(texture, x + 1, y)) / 2;
      const Eigen::Vector3f expected_down = (Texel(texture, x, y) + Texel(texture, x, y + 1)) / 2;
      const Eigen::Vector3f expected_corner =
          (Texel(texture, x, y) + Texel(texture, x + 1, y) + Texel(texture, x, y + 1) +
           Texel(texture, x + 1, y + 1)) /
          4;
      EXPECT_LT((across - expected_across).cwiseAbs().maxCoeff(), kSampleTolerance);
      EXPECT_LT((down - expected_down).cwiseAbs().maxCoeff(), kSampleTolerance);
      EXPECT_LT((corner - expected_corner).cwiseAbs().maxCoeff(), kSampleTolerance);
    }
  }
}

TEST(TextureTest, ClampsToTheEdgeTexels) {
  const Texture texture(RandomImage(6, 4, 13));
  const int last_x = texture.width() - 1;
  const int last_y = texture.height() - 1;
  for (int y = 0; y < texture.height(); ++y) {
    const float v = TexelV(texture, y);
    // Between the image's edge and the first texel center there is nothing to blend with.
    for (const float u : {-3.0f, -0.01f, 0.0f, 0.5f / static_cast<float>(texture.width())}) {
      EXPECT_LT((texture.Sample(u, v) - Texel(texture, 0, y)).cwiseAbs().maxCoeff(),
                kSampleTolerance)
          << "u = " << u;
    }
    for (const float u : {1.0f, 1.01f, 7.0f}) {
      EXPECT_LT((texture.Sample(u, v) - Texel(texture, last_x, y)).cwiseAbs().maxCoeff(),
                kSampleTolerance)
          << "u = " << u;
    }
  }
  EXPECT_LT((texture.Sample(-1, -1) - Texel(texture, 0, 0)).cwiseAbs().maxCoeff(),
            kSampleTolerance);
  EXPECT_LT((texture.Sample(2, 2) - Texel(texture, last_x, last_y)).cwiseAbs().maxCoeff(),
            kSampleTolerance);
  // Coordinates a broken ray might produce stay inside the image.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(texture.Sample(nan, nan, nan).allFinite());
  EXPECT_TRUE(texture.Sample(inf, -inf, inf).allFinite());
}

TEST(TextureTest, FootprintSelectsCoarserLevels) {
  const Texture texture(Checkerboard(16));
  const float u = TexelU(texture, 5);
  const float v = TexelV(texture, 7);
  const float texel = Texel(texture, 5, 7)[0];
  ASSERT_EQ(texel, 1.0f);
  // At or below one texel the full-size image is sampled: the white cell itself.
  for (const float footprint : {0.0f, 0.5f, 1.0f}) {
    EXPECT_NEAR(texture.Sample(u, v, footprint)[1], 1.0f, kSampleTolerance) << footprint;
  }
  // From two texels on, every level holds the average of black and white cells (0.5 in
  // linear light). 0.02 leaves room for another low-pass filter than a 2 x 2 box.
  for (const float footprint : {2.0f, 3.0f, 4.0f, 8.0f, 16.0f, 1e6f}) {
    const Eigen::Vector3f sample = texture.Sample(u, v, footprint);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sample[c], 0.5f, 0.02f) << "footprint " << footprint;
  }
  // Halfway between levels 0 and 1 in log2 (footprint sqrt 2), trilinear blends the white
  // texel and the grey of level 1 equally.
  EXPECT_NEAR(texture.Sample(u, v, std::sqrt(2.0f))[0], 0.75f, 0.02f);
}

TEST(TextureTest, CoarsestLevelIsTheMean) {
  // 5 x 3 is not a power of two, so the pyramid has odd sizes on the way to 1 x 1.
  cv::Mat bgr(3, 5, CV_8UC3, cv::Scalar(255, 255, 255));
  bgr(cv::Rect(0, 0, 5, 1)).setTo(cv::Scalar(0, 0, 0));
  const Texture texture(bgr);
  const Eigen::Vector3f sample = texture.Sample(0.3f, 0.8f, 1e4f);
  // Two white rows of three; halving odd sizes weights rows unevenly, hence 0.1.
  EXPECT_NEAR(sample[0], 2.0f / 3.0f, 0.1f);
}

TEST(TextureTest, ConstructorRejectsEmptyAndWrongTypes) {
  // Braces: clang reads the statement Texture(cv::Mat()); as a declaration of cv::Mat.
  EXPECT_INPUT_ERROR(Texture{cv::Mat()},
                     "texture image is empty (expected an 8-bit BGR image, CV_8UC3)");
  EXPECT_INPUT_ERROR(Texture(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0))),
                     "texture image has type CV_8UC1 (expected an 8-bit BGR image, CV_8UC3)");
  EXPECT_INPUT_ERROR(Texture(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0, 0, 0))),
                     "texture image has type CV_32FC3");
  EXPECT_INPUT_ERROR(Texture(cv::Mat(4, 4, CV_8UC4, cv::Scalar(0, 0, 0, 0))),
                     "texture image has type CV_8UC4");
}

TEST(TextureTest, LoadReadsAPng) {
  const ScratchDir scratch;
  const cv::Mat bgr = RandomImage(9, 4, 14);
  const std::filesystem::path file = scratch.path() / "random.png";
  ASSERT_TRUE(cv::imwrite(file.string(), bgr));
  const Texture loaded = Texture::Load(file);
  const Texture direct(bgr);
  ASSERT_EQ(loaded.width(), 9);
  ASSERT_EQ(loaded.height(), 4);
  EXPECT_EQ(cv::norm(loaded.image(), direct.image(), cv::NORM_INF), 0.0);
}

TEST(TextureTest, LoadNamesAFileItCannotRead) {
  const ScratchDir scratch;
  const std::filesystem::path missing = scratch.path() / "missing.png";
  EXPECT_INPUT_ERROR(Texture::Load(missing),
                     missing.string() + ": cannot read the image (no such file); expected a texture (PNG or JPEG)");
  const std::filesystem::path garbage = scratch.Write("garbage.png", "this is not a PNG file\n");
  EXPECT_INPUT_ERROR(Texture::Load(garbage),
                     garbage.string() + ": cannot read the image (not an image file OpenCV decodes); expected a texture");
}

TEST(BrickWallTest, SizeTypeAndDeterminism) {
  const cv::Mat wall = GenerateBrickWall({});
  ASSERT_EQ(wall.cols, 1000);
  ASSERT_EQ(wall.rows, 800);
  ASSERT_EQ(wall.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(wall, GenerateBrickWall({}), cv::NORM_INF), 0.0);

  BrickWallSpec other;
  other.seed = 2;
  const cv::Mat wall_2 = GenerateBrickWall(other);
  // Another seed lays out other colors everywhere, not a few pixels.
  cv::Mat differs;
  cv::compare(wall.reshape(1), wall_2.reshape(1), differs, cv::CMP_NE);
  EXPECT_GT(cv::countNonZero(differs), static_cast<int>(differs.total() / 2));

  BrickWallSpec small;
  small.width_px = 123;
  small.height_px = 45;
  const cv::Mat small_wall = GenerateBrickWall(small);
  EXPECT_EQ(small_wall.cols, 123);
  EXPECT_EQ(small_wall.rows, 45);
}

TEST(BrickWallTest, ShippedPictureIsReproducible) {
  // PNG is lossless, so the decoded pixels equal the generator's output byte for byte;
  // when this fails, regenerate with `halfdr texture brick --out scenes/textures/brick_wall.png`.
  const std::filesystem::path shipped = SourcePath("scenes/textures/brick_wall.png");
  const cv::Mat file = cv::imread(shipped.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(file.empty()) << shipped;
  ASSERT_EQ(file.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(file, GenerateBrickWall({}), cv::NORM_INF), 0.0);
}

TEST(BrickWallTest, RejectsBadSpecsListingEveryProblem) {
  BrickWallSpec spec;
  spec.width_px = 0;
  spec.height_px = -5;
  spec.mortar_px = -1;
  spec.course_height_px = std::nan("");
  EXPECT_INPUT_ERROR(GenerateBrickWall(spec),
                     "brick wall: width_px (0) should be between 1 and 16384");
  EXPECT_INPUT_ERROR(GenerateBrickWall(spec), "brick wall: height_px (-5)");
  EXPECT_INPUT_ERROR(GenerateBrickWall(spec), "brick wall: mortar_px (-1) should be zero or more");
  EXPECT_INPUT_ERROR(GenerateBrickWall(spec), "brick wall: course_height_px (nan)");
  BrickWallSpec thin;
  thin.brick_length_px = 8;
  EXPECT_INPUT_ERROR(GenerateBrickWall(thin),
                     "brick wall: brick_length_px (8) should be finite and at least 4 px more "
                     "than mortar_px (6)");
}

// Rows of the default wall that lie on the horizontal joints, and rows well inside the
// courses, from the spec's geometry: joints are centered on multiples of the course height.
struct WallRows {
  cv::Scalar mortar_bgr;  // mean over the joint rows, in [0, 255]
  cv::Scalar brick_bgr;   // mean over the course middles (vertical joints included)
};

WallRows MeanOfRows(const cv::Mat& wall, const BrickWallSpec& spec) {
  const int course = static_cast<int>(spec.course_height_px);
  cv::Mat mortar_mask(wall.size(), CV_8U, cv::Scalar(0));
  cv::Mat brick_mask(wall.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < wall.rows; ++y) {
    const int in_course = y % course;
    // A face starts at least 2 px from the course boundary (half the 6 px joint, less at
    // most 1 px of jitter) and its edge wobbles by under 1 px, so the pixel rows either
    // side of the boundary are always mortar.
    if (in_course == 0 || in_course == course - 1) mortar_mask.row(y).setTo(255);
    if (in_course >= 12 && in_course <= 28) brick_mask.row(y).setTo(255);
  }
  return {cv::mean(wall, mortar_mask), cv::mean(wall, brick_mask)};
}

TEST(BrickWallTest, JointsAreLightGreyAndCoursesRed) {
  const BrickWallSpec spec;
  const cv::Mat wall = GenerateBrickWall(spec);
  const WallRows rows = MeanOfRows(wall, spec);
  const double mortar_brightness =
      (rows.mortar_bgr[0] + rows.mortar_bgr[1] + rows.mortar_bgr[2]) / 3;
  const double brick_brightness = (rows.brick_bgr[0] + rows.brick_bgr[1] + rows.brick_bgr[2]) / 3;
  // Measured for seed 1 (of 255): mortar 187 bright with red 10 above blue, bricks 93
  // bright with red 92 above blue. The bounds say "light grey" and "red" with room for
  // retuning the palette.
  EXPECT_GT(mortar_brightness, 150);
  EXPECT_LT(std::abs(rows.mortar_bgr[2] - rows.mortar_bgr[0]), 20);
  EXPECT_GT(mortar_brightness - brick_brightness, 50);
  EXPECT_GT(rows.brick_bgr[2] - rows.brick_bgr[0], 60);
}

TEST(BrickWallTest, BrickFacesHaveRedHues) {
  const BrickWallSpec spec;
  const cv::Mat wall = GenerateBrickWall(spec);
  cv::Mat hsv;
  cv::cvtColor(wall, hsv, cv::COLOR_BGR2HSV);
  const int course = static_cast<int>(spec.course_height_px);
  const double length = spec.brick_length_px;
  int faces = 0;
  int red = 0;
  for (int y = 0; y < wall.rows; ++y) {
    const int in_course = y % course;
    if (in_course < 12 || in_course > 28) continue;
    const double shift = (y / course) % 2 == 1 ? length / 2 : 0;
    for (int x = 0; x < wall.cols; ++x) {
      const double along = std::fmod(x + 0.5 + shift, length);
      if (along < 12 || along > length - 12) continue;  // clear of the vertical joints
      ++faces;
      const cv::Vec3b pixel = hsv.at<cv::Vec3b>(y, x);
      // OpenCV's hue is degrees / 2: reds, oranges and browns are within 36 degrees of red.
      const bool reddish = pixel[0] <= 18 || pixel[0] >= 170;
      if (reddish && pixel[1] >= 60) ++red;
    }
  }
  ASSERT_GT(faces, 100000);
  // All of them are for seed 1; lime specks (light, less saturated) and grain on the
  // darkest bricks may push a few percent out for other palettes or seeds.
  EXPECT_GT(static_cast<double>(red) / faces, 0.95);
}

TEST(BrickWallTest, TextureIsRichEverywhere) {
  // The half-DR pipeline matches pixels between views: no patch may be flat, at full size
  // or at the 0.4 px per mm the cameras see the board at from 1.3 m.
  const cv::Mat wall = GenerateBrickWall({});
  cv::Mat gray;
  cv::cvtColor(wall, gray, cv::COLOR_BGR2GRAY);
  cv::Mat seen;
  cv::resize(gray, seen, cv::Size(), 0.4, 0.4, cv::INTER_AREA);
  const auto min_patch_stddev = [](const cv::Mat& image, int patch) {
    double lowest = 1e9;
    for (int y = 0; y + patch <= image.rows; y += patch) {
      for (int x = 0; x + patch <= image.cols; x += patch) {
        cv::Scalar mean, stddev;
        cv::meanStdDev(image(cv::Rect(x, y, patch, patch)), mean, stddev);
        lowest = std::min(lowest, stddev[0]);
      }
    }
    return lowest;
  };
  // Standard deviations in gray levels (of 255). The lowest measured over seeds 1 to 5 are
  // 5.3 (full size) and 7.7 (as seen); the thresholds leave room for other seeds and are
  // far above a flat-shaded wall, whose brick interiors measure below 1.
  EXPECT_GT(min_patch_stddev(gray, 10), 3.0);
  EXPECT_GT(min_patch_stddev(seen, 8), 4.0);
}

}  // namespace
}  // namespace halfdr::sim
