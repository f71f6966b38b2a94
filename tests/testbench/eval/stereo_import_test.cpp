// ImportStereoPair (halfdr/eval/stereo_import.h): a synthetic rectified pair with known
// disparities becomes a one-sided dataset whose depths, arm and true classes follow from
// the disparities; every bad input is refused before anything is written; and the
// dataset runs and scores through the library (DatasetTruthSource, Evaluate).

#include "halfdr/eval/stereo_import.h"

#include <opencv2/imgcodecs.hpp>

#include "halfdr/common/error.h"
#include "halfdr/eval/dataset_truth.h"
#include "halfdr/eval/evaluation.h"
#include "test_support.h"

namespace halfdr {
namespace {

using testing::ScratchDir;

constexpr int kWidth = 96;
constexpr int kHeight = 48;

// A textured wall at disparity 8 px with a box at 16 px in the middle columns of the
// right view; the left view is the same scene seen from b to the left (a point at column
// u_R has u_L = u_R + d). Disparities stored times 4, as Middlebury's quarter-size maps.
struct Pair {
  ScratchDir dir;
  StereoImportOptions options;
  cv::Mat right_disparity;
  Pair() {
    cv::Mat left(kHeight, kWidth, CV_8UC3), right(kHeight, kWidth, CV_8UC3);
    cv::Mat left_d(kHeight, kWidth, CV_8UC1), right_d(kHeight, kWidth, CV_8UC1);
    // Texture as a function of the scene point: column on the wall (u_R + 8), or on the box.
    const auto wall = [](int x, int v) { return cv::Vec3b(static_cast<std::uint8_t>(7 * x % 251), static_cast<std::uint8_t>(13 * v % 251), 90); };
    const auto box = [](int x, int v) { return cv::Vec3b(200, static_cast<std::uint8_t>(11 * x % 241), static_cast<std::uint8_t>(5 * v % 241)); };
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const bool on_box_right = u >= 40 && u < 56;
        right.at<cv::Vec3b>(v, u) = on_box_right ? box(u + 16, v) : wall(u + 8, v);
        right_d.at<std::uint8_t>(v, u) = on_box_right ? 64 : 32;
        // In the left view the box spans u_L = u_R + 16, i.e. columns 56 to 71.
        const bool on_box_left = u >= 56 && u < 72;
        left.at<cv::Vec3b>(v, u) = on_box_left ? box(u, v) : wall(u, v);
        left_d.at<std::uint8_t>(v, u) = on_box_left ? 64 : 32;
      }
    }
    cv::imwrite((dir.path() / "left.png").string(), left);
    cv::imwrite((dir.path() / "right.png").string(), right);
    cv::imwrite((dir.path() / "left.pgm").string(), left_d);
    cv::imwrite((dir.path() / "right.pgm").string(), right_d);
    right_disparity = right_d;
    options.left_image = dir.path() / "left.png";
    options.right_image = dir.path() / "right.png";
    options.left_disparity = dir.path() / "left.pgm";
    options.right_disparity = dir.path() / "right.pgm";
    options.disparity_scale = 4;
    options.focal_px = 500;
    options.baseline_mm = 80;  // f b = 40000 mm px: the wall at 5 m, the box at 2.5 m
    cv::Mat arm = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
    arm(cv::Rect(30, 10, 30, 20)).setTo(255);  // over the wall and the box's left part
    cv::imwrite((dir.path() / "arm.png").string(), arm);
    options.arm_mask = dir.path() / "arm.png";
    options.out = dir.path() / "ds";
  }
};

TEST(StereoImportTest, DepthsArmAndTrueClassesFollowFromTheDisparities) {
  Pair pair;
  const StereoImportReport report = ImportStereoPair(pair.options);
  EXPECT_EQ(report.arm_pixels, 30 * 20);
  EXPECT_DOUBLE_EQ(report.arm_disparity_px, 16 + 8);  // the box's 16 px and the margin
  DatasetTruthSource source(pair.options.out, {true, false, 1.0});
  EXPECT_TRUE(source.rig().has(CameraRole::kLeft));
  EXPECT_FALSE(source.rig().has(CameraRole::kRight));
  EXPECT_TRUE(!source.PastView().present());
  Triplet triplet;
  TruthFrame truth;
  ASSERT_TRUE(source.Next(&triplet, &truth));
  EXPECT_FALSE(triplet.views.right().present());
  // Depth z = f b / d: the wall 5000 mm, the box 2500 mm, the arm f b / 24.
  EXPECT_EQ(triplet.views.left().depth_mm.at<std::uint16_t>(5, 10), 5000);
  EXPECT_EQ(triplet.views.left().depth_mm.at<std::uint16_t>(5, 60), 2500);
  EXPECT_EQ(truth.arm_free_depth_mm.at<std::uint16_t>(20, 45), 2500);
  EXPECT_EQ(triplet.views.center().depth_mm.at<std::uint16_t>(20, 45), 1667);
  // Under the arm (columns 30..59): the wall left of the box (30..39) lands at u + 8 on
  // wall in the left view, and the box (40..55) at u + 16 on the box: seen. The wall right
  // of the box (56..59) lands at 64..67, where the left view shows the box: hidden.
  for (int u = 30; u < 60; ++u) {
    const auto c = static_cast<OcclusionClass>(truth.truth_class.at<std::uint8_t>(20, u));
    EXPECT_EQ(c, u < 56 ? OcclusionClass::kLeftOnly : OcclusionClass::kNeither) << "u " << u;
  }
  EXPECT_EQ(truth.truth_class.at<std::uint8_t>(5, 45), 0);  // outside the arm
  EXPECT_EQ(report.left_sees, 26 * 20);
  EXPECT_EQ(report.hidden, 4 * 20);
}

TEST(StereoImportTest, WallHiddenBehindTheBoxInTheLeftViewIsClassC) {
  Pair pair;
  // An arm over the wall right of the box: wall u_R = 56..63 lands at 64..71, where the
  // left view shows the box: hidden (class c); u_R = 64..69 lands at 72..77: seen.
  cv::Mat arm = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  arm(cv::Rect(56, 10, 14, 20)).setTo(255);
  cv::imwrite(pair.options.arm_mask.string(), arm);
  const StereoImportReport report = ImportStereoPair(pair.options);
  EXPECT_EQ(report.hidden, 8 * 20);
  EXPECT_EQ(report.left_sees, 6 * 20);
  // The pipeline, one-sided, recovers the seen wall and leaves the hidden strip to the
  // fill; scored, precision and recall are perfect on this exact pair.
  DatasetTruthSource source(pair.options.out, {true, false, 1.0});
  EvaluationOptions options;
  options.modes = {HiddenAreaMode::kZeroCrossing};
  const EvaluationResult result = Evaluate(source, nullptr, options);
  const Scores& s = result.totals[0];
  EXPECT_EQ(s.recoverable, 6 * 20);
  EXPECT_EQ(s.class_c, 8 * 20);
  EXPECT_DOUBLE_EQ(s.recall(), 1.0);
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(s.class_c_detection(), 1.0);
}

TEST(StereoImportTest, WithoutTheBaselinesThePipelinesFiguresStayAndTheBaselinesAreAbsent) {
  Pair pair;
  ImportStereoPair(pair.options);
  EvaluationOptions options;
  options.modes = {HiddenAreaMode::kZeroCrossing};
  DatasetTruthSource with_source(pair.options.out, {true, false, 1.0});
  const nlohmann::json with = Evaluate(with_source, nullptr, options).ToJson();
  options.baselines = false;
  DatasetTruthSource without_source(pair.options.out, {true, false, 1.0});
  const nlohmann::json without = Evaluate(without_source, nullptr, options).ToJson();
  ASSERT_TRUE(with["psnr_db"]["inpaint"].is_number());
  ASSERT_TRUE(with["psnr_db"]["homography"].is_number());
  EXPECT_FALSE(with.contains("absent") && with["absent"].contains("psnr_db.inpaint"));
  for (const char* method : {"homography", "inpaint"}) {
    EXPECT_TRUE(without["psnr_db"][method].is_null()) << method;
    EXPECT_THAT(without["absent"][std::string("psnr_db.") + method].get<std::string>(), ::testing::HasSubstr("not computed"));
  }
  EXPECT_EQ(without["psnr_db"]["past_only"], with["psnr_db"]["past_only"]);
  for (const char* figure : {"precision", "recall", "class_c_detection"}) EXPECT_EQ(without[figure], with[figure]) << figure;
  EXPECT_EQ(without["psnr_db"]["pipeline"], with["psnr_db"]["pipeline"]);
}

TEST(StereoImportTest, ASyntheticArmIsTheSameForTheSameSeed) {
  Pair a;
  a.options.arm_mask.clear();
  a.options.seed = 7;
  const StereoImportReport first = ImportStereoPair(a.options);
  a.options.overwrite = true;
  const StereoImportReport again = ImportStereoPair(a.options);
  EXPECT_GT(first.arm_pixels, kWidth * kHeight / 20);
  EXPECT_EQ(first.arm_pixels, again.arm_pixels);
  a.options.seed = 8;
  EXPECT_NE(ImportStereoPair(a.options).arm_pixels, first.arm_pixels);
}

TEST(StereoImportTest, BadInputIsRefusedBeforeAnythingIsWritten) {
  Pair pair;
  StereoImportOptions o = pair.options;
  o.disparity_scale = 0;
  EXPECT_INPUT_ERROR(ImportStereoPair(o), "--disparity-scale (0): expected a positive number");
  o = pair.options;
  o.focal_px = -5;
  EXPECT_INPUT_ERROR(ImportStereoPair(o), "--focal-px (-5): expected a positive number");
  // A disparity map of another size than its view.
  cv::imwrite((pair.dir.path() / "small.pgm").string(), cv::Mat::zeros(kHeight, kWidth - 2, CV_8UC1));
  o = pair.options;
  o.right_disparity = pair.dir.path() / "small.pgm";
  EXPECT_INPUT_ERROR(ImportStereoPair(o), "small.pgm: 94x48 pixels; its view");
  // Views of two sizes.
  cv::imwrite((pair.dir.path() / "wide.png").string(), cv::Mat::zeros(kHeight, kWidth + 4, CV_8UC3));
  o = pair.options;
  o.left_image = pair.dir.path() / "wide.png";
  EXPECT_INPUT_ERROR(ImportStereoPair(o), "wide.png: 100x48 pixels; the right view");
  // A mask of the wrong size or type, and one without arm pixels.
  cv::imwrite((pair.dir.path() / "mask3.png").string(), cv::Mat::zeros(kHeight, kWidth, CV_8UC3));
  o = pair.options;
  o.arm_mask = pair.dir.path() / "mask3.png";
  EXPECT_INPUT_ERROR(ImportStereoPair(o), "mask3.png: 96x48 with 3 channel(s); expected an 8-bit one-channel mask");
  cv::imwrite((pair.dir.path() / "none.png").string(), cv::Mat::zeros(kHeight, kWidth, CV_8UC1));
  o.arm_mask = pair.dir.path() / "none.png";
  EXPECT_INPUT_ERROR(ImportStereoPair(o), "none.png: no arm pixels");
  o = pair.options;
  o.left_disparity = pair.dir.path() / "missing.pgm";
  EXPECT_INPUT_ERROR(ImportStereoPair(o), "missing.pgm: cannot read the image (no such file); expected the disparity map");
  EXPECT_FALSE(std::filesystem::exists(pair.options.out));
}

TEST(StereoImportTest, EvaluationNamesAMissingOrMismatchedTruthImage) {
  Pair pair;
  ImportStereoPair(pair.options);
  const auto frame = pair.options.out / "frames" / FrameDirectoryName(0);
  cv::imwrite((frame / "armfree_center_color.png").string(), cv::Mat::zeros(kHeight - 1, kWidth, CV_8UC3));
  DatasetTruthSource source(pair.options.out, {true, false, 1.0});
  Triplet triplet;
  TruthFrame truth;
  EXPECT_INPUT_ERROR(source.Next(&triplet, &truth),
                     "armfree_center_color.png: 96x47 with 3 channel(s) of 8 bits; expected an 8-bit color image of 96x48");
  // Class codes above 5.
  Pair other;
  ImportStereoPair(other.options);
  const auto frame2 = other.options.out / "frames" / FrameDirectoryName(0);
  cv::imwrite((frame2 / "truth_class.png").string(), cv::Mat(kHeight, kWidth, CV_8UC1, cv::Scalar(9)));
  DatasetTruthSource bad(other.options.out, {true, false, 1.0});
  EXPECT_INPUT_ERROR(bad.Next(&triplet, &truth), "truth_class.png: class code 9; expected 0 to 5");
  // Without truth classes and without the arm-free depth, the class figures are absent.
  std::filesystem::remove(frame2 / "truth_class.png");
  std::filesystem::remove(frame2 / "armfree_center_depth.png");
  DatasetTruthSource colors_only(other.options.out, {true, false, 1.0});
  const EvaluationResult result = Evaluate(colors_only, nullptr, EvaluationOptions{});
  const nlohmann::json j = result.ToJson();
  EXPECT_TRUE(j["precision"].is_null());
  EXPECT_THAT(j["absent"]["recall"].get<std::string>(), ::testing::HasSubstr("neither truth_class nor armfree_center_depth"));
  EXPECT_TRUE(j["psnr_db"]["pipeline"].is_number());
}

}  // namespace
}  // namespace halfdr
