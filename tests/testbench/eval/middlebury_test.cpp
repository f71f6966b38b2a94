// Real photographs: the Middlebury Cones pair and the seven Middlebury 2006 pairs
// (../shared/data beside the repository; skipped where absent), each imported with
// ImportStereoPair under three synthetic arms, with the past view (the right view and its
// depth, as `import stereo --past` writes it), and run one-sided in zero-crossing mode.
// Gates per pair, its arms' pixels pooled: precision >= 0.995, recall >= 0.99, and the
// cover's PSNR on the arm pixels the left view truly sees within 1 dB of the reference
// that warps the left view by the true disparities (computed here, bilinear). The memory's
// steady colors are off, so that every recovered pixel shows the left view's color, as the
// reference does, not the past image's.

#include <array>
#include <filesystem>
#include <string>

#include <opencv2/imgproc.hpp>

#include "halfdr/eval/dataset_truth.h"
#include "halfdr/eval/evaluation.h"
#include "halfdr/eval/stereo_import.h"
#include "test_support.h"

namespace halfdr {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

constexpr double kFocalPx = 1000;
constexpr double kBaselineMm = 100;
constexpr std::array<std::uint64_t, 3> kArmSeeds = {1, 2, 3};

struct PairFiles {
  fs::path left, right, left_disparity, right_disparity;
  double scale;
};

fs::path DataDir() { return fs::path(HALFDR_SHARED_DATA_DIR); }

PairFiles Files(const std::string& name) {
  if (name == "Cones") {
    const fs::path d = DataDir() / "middlebury-cones";
    return {d / "im2.png", d / "im6.png", d / "disp2.pgm", d / "disp6.pgm", 4.0};
  }
  const fs::path d = DataDir() / "middlebury-2006" / name;
  return {d / "view1.png", d / "view5.png", d / "disp1.png", d / "disp5.png", 3.0};
}

// The reference cover: the left view at (u + d, v), bilinear, d the right view's true
// disparity (from the arm-free center depth, d = f b / z).
cv::Mat WarpByTrueDisparity(const cv::Mat& left_bgr, const cv::Mat& true_depth_mm) {
  cv::Mat map_u(true_depth_mm.size(), CV_32FC1), map_v(true_depth_mm.size(), CV_32FC1);
  for (int v = 0; v < true_depth_mm.rows; ++v) {
    for (int u = 0; u < true_depth_mm.cols; ++u) {
      const std::uint16_t z = true_depth_mm.at<std::uint16_t>(v, u);
      map_u.at<float>(v, u) = z > 0 ? static_cast<float>(u + kFocalPx * kBaselineMm / z) : -1.0f;
      map_v.at<float>(v, u) = static_cast<float>(v);
    }
  }
  cv::Mat warped;
  cv::remap(left_bgr, warped, map_u, map_v, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return warped;
}

class MiddleburyTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MiddleburyTest, PrecisionRecallAndTheCoverHoldOnEveryArm) {
  const PairFiles files = Files(GetParam());
  if (!fs::exists(files.right)) GTEST_SKIP() << files.right << " is absent: this real pair is not tested here";
  Scores pooled;
  ColorError reference;
  for (std::uint64_t seed : kArmSeeds) {
    ScratchDir dir;
    StereoImportOptions o;
    o.left_image = files.left;
    o.right_image = files.right;
    o.left_disparity = files.left_disparity;
    o.right_disparity = files.right_disparity;
    o.disparity_scale = files.scale;
    o.focal_px = kFocalPx;
    o.baseline_mm = kBaselineMm;
    o.seed = seed;
    o.past_image = true;
    o.out = dir.path() / "pair";
    ImportStereoPair(o);
    DatasetTruthSource source(o.out, {true, false, 1.0});
    EvaluationOptions options;
    options.modes = {HiddenAreaMode::kZeroCrossing};
    options.baselines = false;
    options.params.memory.steady = false;
    const EvaluationResult result = Evaluate(source, nullptr, options, [&](const EvaluatedFrame& frame) {
      const cv::Mat warped = WarpByTrueDisparity(frame.triplet.views.left().color_bgr, frame.truth.arm_free_depth_mm);
      for (int v = 0; v < warped.rows; ++v) {
        for (int u = 0; u < warped.cols; ++u) {
          if (frame.truth.truth_class.at<std::uint8_t>(v, u) != static_cast<std::uint8_t>(OcclusionClass::kLeftOnly)) continue;
          reference.Add(warped.at<cv::Vec3b>(v, u), frame.truth.arm_free_bgr.at<cv::Vec3b>(v, u));
        }
      }
    });
    pooled.Add(result.totals[0]);
  }
  const ColorError& cover = pooled.color_by_class[static_cast<int>(CoverMethod::kPipeline)][static_cast<int>(OcclusionClass::kLeftOnly)];
  ASSERT_EQ(cover.pixels, reference.pixels);
  RecordProperty("precision", std::to_string(pooled.precision()));
  RecordProperty("recall", std::to_string(pooled.recall()));
  std::printf("%s: precision %.5f (%lld of %lld), recall %.5f, left-seen cover %.2f dB, true-disparity warp %.2f dB\n",
              GetParam().c_str(), pooled.precision(), static_cast<long long>(pooled.correct),
              static_cast<long long>(pooled.recovered), pooled.recall(), cover.psnr_db(), reference.psnr_db());
  EXPECT_GE(pooled.precision(), 0.995);
  EXPECT_GE(pooled.recall(), 0.99);
  EXPECT_GE(cover.psnr_db(), reference.psnr_db() - 1.0);
}

INSTANTIATE_TEST_SUITE_P(RealPairs, MiddleburyTest,
                         ::testing::Values("Cones", "Baby2", "Bowling2", "Cloth1", "Lampshade2", "Midd2", "Rocks2", "Wood2"));

}  // namespace
}  // namespace halfdr
