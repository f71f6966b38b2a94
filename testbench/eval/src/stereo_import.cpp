#include "halfdr/eval/stereo_import.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/images.h"
#include "halfdr/common/random.h"
#include "halfdr/eval/reprojection.h"
#include "halfdr/eval/truth.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/input/dataset.h"

namespace halfdr {

namespace {

namespace fs = std::filesystem;

std::string SizeText(const cv::Mat& image) { return std::to_string(image.cols) + "x" + std::to_string(image.rows); }

cv::Mat ReadImage(const fs::path& path, int flags, const char* what) {
  if (path.empty()) throw InputError(std::string("import stereo: give the ") + what);
  return halfdr::ReadImage(path, flags, std::string("the ") + what + " (PNG, PGM, ...)");
}

// A disparity map as float pixels (0 unknown), checked against its view.
cv::Mat ReadDisparity(const fs::path& path, const cv::Mat& view, const fs::path& view_path, double scale) {
  const cv::Mat stored = ReadImage(path, cv::IMREAD_UNCHANGED, "disparity map");
  if (stored.channels() != 1 || (stored.depth() != CV_8U && stored.depth() != CV_16U)) {
    throw InputError(path.string() + ": " + std::to_string(stored.channels()) +
                     " channel(s); expected a one-channel 8- or 16-bit disparity map");
  }
  if (stored.size() != view.size()) {
    throw InputError(path.string() + ": " + SizeText(stored) + " pixels; its view " + view_path.string() + " is " +
                     SizeText(view));
  }
  cv::Mat disparity;
  stored.convertTo(disparity, CV_32F, 1.0 / scale);
  return disparity;
}

// z = f b / d in millimetres; unknown disparity, or a depth beyond 16 bits, is no return.
cv::Mat DepthFromDisparity(const cv::Mat& disparity, double fb_mm_px) {
  cv::Mat depth(disparity.size(), CV_16UC1);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float d = disparity.at<float>(v, u);
      const double z = d > 0 ? fb_mm_px / d : 0.0;
      depth.at<std::uint16_t>(v, u) = z >= 1 && z <= 65535 ? static_cast<std::uint16_t>(std::lround(z)) : kNoDepth;
    }
  }
  return depth;
}

// A synthetic arm: from a point on the top border, an upper arm and a forearm (bands of
// a tenth of the image width) to a gripper (a disc) in the middle of the image.
cv::Mat SyntheticArm(const cv::Size& size, std::uint64_t seed) {
  Random random(StreamKey(seed, {0x5354455245ull}));  // "STERE"
  const double w = size.width;
  const double h = size.height;
  const cv::Point shoulder(static_cast<int>(random.Uniform(0.2, 0.8) * w), 0);
  const cv::Point elbow(static_cast<int>(random.Uniform(0.15, 0.85) * w), static_cast<int>(random.Uniform(0.25, 0.45) * h));
  const cv::Point hand(static_cast<int>(random.Uniform(0.3, 0.7) * w), static_cast<int>(random.Uniform(0.55, 0.75) * h));
  const int thickness = std::max(3, static_cast<int>(0.1 * w));
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  cv::line(mask, shoulder, elbow, 255, thickness, cv::LINE_8);
  cv::line(mask, elbow, hand, 255, thickness * 4 / 5, cv::LINE_8);
  cv::circle(mask, hand, thickness * 3 / 5, 255, cv::FILLED, cv::LINE_8);
  return mask;
}

void CheckOptions(const StereoImportOptions& o) {
  ProblemList problems;
  const auto positive = [&](const char* option, double value, const char* unit) {
    if (!(value > 0 && std::isfinite(value))) {
      problems.Add(std::string(option) + " (" + FormatNumber(value) + "): expected a positive number" + unit);
    }
  };
  positive("--disparity-scale", o.disparity_scale, " (stored value per pixel of disparity)");
  positive("--focal-px", o.focal_px, " of pixels");
  positive("--baseline-mm", o.baseline_mm, " of millimetres");
  if (!(o.arm_disparity_margin_px >= 0 && o.arm_disparity_margin_px <= 1000)) {
    problems.Add("--arm-disparity-margin-px (" + FormatNumber(o.arm_disparity_margin_px) + "): expected a number in [0, 1000]");
  }
  if (!(o.truth_tolerance_px > 0 && o.truth_tolerance_px <= 100)) {
    problems.Add("--truth-tolerance-px (" + FormatNumber(o.truth_tolerance_px) + "): expected a number in (0, 100]");
  }
  if (o.out.empty()) problems.Add("import stereo: give the output dataset directory with --out");
  problems.ThrowIfAny();
}

}  // namespace

// The arm mask the options give (their file, 255 on the arm), or the synthetic arm.
cv::Mat ImportedArm(const StereoImportOptions& o, const cv::Mat& right) {
  cv::Mat arm;
  if (!o.arm_mask.empty()) {
    arm = ReadImage(o.arm_mask, cv::IMREAD_UNCHANGED, "arm mask");
    if (arm.type() != CV_8UC1 || arm.size() != right.size()) {
      throw InputError(o.arm_mask.string() + ": " + SizeText(arm) + " with " + std::to_string(arm.channels()) +
                       " channel(s); expected an 8-bit one-channel mask of the right view's " + SizeText(right));
    }
    arm = arm != 0;
  } else {
    arm = SyntheticArm(right.size(), o.seed);
  }
  return arm;
}

// The imported pair's rig: the center (right view) at the origin, the left camera b to its
// left, one focal length for both.
Rig ImportedRig(const StereoImportOptions& o, const cv::Size& size) {
  CameraIntrinsics k{size.width, size.height, o.focal_px, o.focal_px, 0.5 * (size.width - 1), 0.5 * (size.height - 1), {}};
  const Eigen::Isometry3d X_WCenter = PoseFromXyzRpy({0, 0, 0}, {0, 0, 0});
  const Eigen::Isometry3d X_WLeft = PoseFromXyzRpy({0, 1e-3 * o.baseline_mm, 0}, {0, 0, 0});
  return Rig(PerCamera<CameraIntrinsics>(k, k, k), PerCamera<Eigen::Isometry3d>(X_WLeft, X_WCenter, X_WLeft))
      .WithoutSide(CameraRole::kRight);
}

StereoImportReport ImportStereoPair(const StereoImportOptions& o) {
  CheckOptions(o);
  const cv::Mat left = ReadImage(o.left_image, cv::IMREAD_COLOR, "left view");
  const cv::Mat right = ReadImage(o.right_image, cv::IMREAD_COLOR, "right view");
  if (left.size() != right.size()) {
    throw InputError(o.left_image.string() + ": " + SizeText(left) + " pixels; the right view " +
                     o.right_image.string() + " is " + SizeText(right) + " (rectified views have one size)");
  }
  const cv::Mat left_disparity = ReadDisparity(o.left_disparity, left, o.left_image, o.disparity_scale);
  const cv::Mat right_disparity = ReadDisparity(o.right_disparity, right, o.right_image, o.disparity_scale);
  const cv::Mat arm = ImportedArm(o, right);
  StereoImportReport report;
  report.width = right.cols;
  report.height = right.rows;
  report.arm_pixels = cv::countNonZero(arm);
  if (report.arm_pixels == 0) throw InputError(o.arm_mask.string() + ": no arm pixels (all zero); expected a mask with 255 on the arm");

  const double fb = o.focal_px * o.baseline_mm;
  const Rig rig = ImportedRig(o, right.size());

  // The arm: nearer than everything it covers by the margin.
  double max_disparity = 0;
  cv::minMaxLoc(right_disparity, nullptr, &max_disparity, nullptr, nullptr, arm);
  report.arm_disparity_px = max_disparity + o.arm_disparity_margin_px;
  const cv::Mat arm_free_depth = DepthFromDisparity(right_disparity, fb);
  cv::Mat center_depth = arm_free_depth.clone();
  const double arm_z = fb / report.arm_disparity_px;
  center_depth.setTo(cv::Scalar(arm_z >= 1 && arm_z <= 65535 ? std::round(arm_z) : 0.0), arm);
  cv::Mat center = right.clone();
  center.setTo(cv::Scalar(150, 146, 140), arm);  // the arm's grey
  const cv::Mat left_depth = DepthFromDisparity(left_disparity, fb);
  const cv::Mat no_arm = cv::Mat::zeros(left.size(), CV_8UC1);

  PerCamera<RgbdView> views;
  views.left() = {left, left_depth, no_arm};
  views.center() = {center, center_depth, arm};
  const cv::Mat classes = ClassesByReprojection(rig, arm, arm_free_depth, views, {no_arm, arm, cv::Mat()},
                                                o.truth_tolerance_px);
  for (int v = 0; v < classes.rows; ++v) {
    for (int u = 0; u < classes.cols; ++u) {
      const auto c = static_cast<OcclusionClass>(classes.at<std::uint8_t>(v, u));
      report.left_sees += c == OcclusionClass::kLeftOnly;
      report.hidden += c == OcclusionClass::kNeither;
      report.unknown += c == OcclusionClass::kNoBackground;
    }
  }

  DatasetInfo info;
  info.scene = o.name.empty() ? o.right_image.stem().string() : o.name;
  info.rate_hz = 1;
  for (int c = 0; c <= static_cast<int>(OcclusionClass::kNoBackground); ++c) {
    info.truth_classes[static_cast<std::uint8_t>(c)] = ToString(static_cast<OcclusionClass>(c));
  }
  const CameraRole kLeft = CameraRole::kLeft;
  const CameraRole kCenter = CameraRole::kCenter;
  const std::vector<std::pair<std::string, const cv::Mat*>> images = {
      {DatasetImageName(kLeft, CameraImage::kColor), &left},
      {DatasetImageName(kLeft, CameraImage::kDepth), &left_depth},
      {DatasetImageName(kLeft, CameraImage::kArmMask), &no_arm},
      {DatasetImageName(kCenter, CameraImage::kColor), &center},
      {DatasetImageName(kCenter, CameraImage::kDepth), &center_depth},
      {DatasetImageName(kCenter, CameraImage::kArmMask), &arm},
      {ArmFreeImageName(kCenter, CameraImage::kColor), &right},
      {ArmFreeImageName(kCenter, CameraImage::kDepth), &arm_free_depth},
      {kTruthClassImage, &classes}};
  for (const auto& [name, image] : images) info.images.push_back(name);
  DatasetWriter writer(o.out, rig, fs::path(), info, o.overwrite);
  if (o.past_image) writer.WritePastView({right, arm_free_depth, cv::Mat()});
  writer.WriteFrame({0, 0, Eigen::VectorXd()}, images);
  return report;
}

}  // namespace halfdr
