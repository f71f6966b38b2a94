#include "halfdr/sim/truth/evaluation.h"

#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "halfdr/common/error.h"

namespace halfdr::sim {

void ColorError::Add(const cv::Vec3b& a, const cv::Vec3b& b) {
  for (int k = 0; k < 3; ++k) {
    const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
    squared += d * d;
    absolute += std::abs(d);
  }
  ++pixels;
}

void ColorError::Add(const ColorError& other) {
  squared += other.squared;
  absolute += other.absolute;
  pixels += other.pixels;
}

double ColorError::psnr_db() const {
  if (pixels == 0) return std::numeric_limits<double>::quiet_NaN();
  const double mse = squared / (3.0 * static_cast<double>(pixels));
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

double ColorError::mae() const {
  return pixels > 0 ? absolute / (3.0 * static_cast<double>(pixels)) : std::numeric_limits<double>::quiet_NaN();
}

const char* ToString(CoverMethod method) {
  switch (method) {
    case CoverMethod::kPipeline:
      return "pipeline";
    case CoverMethod::kPastOnly:
      return "past_only";
    case CoverMethod::kHomography:
      return "homography";
    case CoverMethod::kInpaint:
      return "inpaint";
  }
  return "?";
}

void Scores::Add(const Scores& o) {
  recovered += o.recovered;
  correct += o.correct;
  recoverable += o.recoverable;
  class_c += o.class_c;
  class_c_to_past += o.class_c_to_past;
  for (std::size_t i = 0; i < confusion.size(); ++i) {
    for (std::size_t j = 0; j < confusion[i].size(); ++j) confusion[i][j] += o.confusion[i][j];
  }
  depth_error_correct_mm += o.depth_error_correct_mm;
  depth_error_wrong_mm += o.depth_error_wrong_mm;
  for (std::size_t m = 0; m < color.size(); ++m) {
    color[m].Add(o.color[m]);
    for (std::size_t c = 0; c < color_by_class[m].size(); ++c) color_by_class[m][c].Add(o.color_by_class[m][c]);
  }
  changed += o.changed;
  changed_from_past += o.changed_from_past;
  for (std::size_t m = 0; m < color_changed.size(); ++m) color_changed[m].Add(o.color_changed[m]);
  times.arm_area_ms += o.times.arm_area_ms;
  times.hidden_area_ms += o.times.hidden_area_ms;
  times.fill_blend_ms += o.times.fill_blend_ms;
  times.class_image_ms += o.times.class_image_ms;
  frames += o.frames;
}

namespace {

// JSON has no infinity or NaN: a perfect PSNR is written as null with a flag elsewhere,
// no pixels as null.
nlohmann::json Number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

}  // namespace

nlohmann::json Scores::ToJson() const {
  nlohmann::json out;
  out["frames"] = frames;
  out["precision"] = precision();
  out["recall"] = recall();
  out["class_c_detection"] = class_c_detection();
  out["recovered_pixels"] = recovered;
  out["correct_pixels"] = correct;
  out["recoverable_pixels"] = recoverable;
  out["class_c_pixels"] = class_c;
  for (CoverMethod m : kCoverMethods) {
    const ColorError& e = color[static_cast<int>(m)];
    out["psnr_db"][ToString(m)] = Number(e.psnr_db());
    out["color_mae"][ToString(m)] = Number(e.mae());
    for (OcclusionClass c : kTrueClasses) {
      const ColorError& ec = color_by_class[static_cast<int>(m)][static_cast<int>(c)];
      out["psnr_db_by_true_class"][ToString(m)][ToString(c)] = Number(ec.psnr_db());
      out["color_mae_by_true_class"][ToString(m)][ToString(c)] = Number(ec.mae());
    }
  }
  for (CoverClass p : kPipelineClasses) {
    for (OcclusionClass c : kTrueClasses) {
      out["confusion"][ToString(p)][ToString(c)] = confusion[static_cast<int>(p)][static_cast<int>(c)];
    }
  }
  if (changed > 0) {
    out["changed"]["pixels"] = changed;
    out["changed"]["pipeline_from_past"] = static_cast<double>(changed_from_past) / static_cast<double>(changed);
    for (CoverMethod m : kCoverMethods) out["changed"]["psnr_db"][ToString(m)] = Number(color_changed[static_cast<int>(m)].psnr_db());
  }
  const std::int64_t wrong = recovered - correct;
  out["depth_error_mm"] = {{"correct", Number(correct > 0 ? depth_error_correct_mm / static_cast<double>(correct) : NAN)},
                           {"wrong", Number(wrong > 0 ? depth_error_wrong_mm / static_cast<double>(wrong) : NAN)}};
  const double n = frames > 0 ? frames : 1;
  out["ms_per_frame"] = {{"arm_area", times.arm_area_ms / n},
                         {"hidden_area", times.hidden_area_ms / n},
                         {"fill_blend", times.fill_blend_ms / n},
                         {"class_image", times.class_image_ms / n},
                         {"total", times.total_ms() / n}};
  return out;
}

namespace {

// A side view warped into the center by the homography of feature matches outside the
// arm: the planar-background assumption of most earlier see-through systems.
bool WarpByHomography(const cv::Mat& side_bgr, const cv::Mat& side_arm, const cv::Mat& center_bgr,
                      const cv::Mat& center_arm, cv::Mat* warped, cv::Mat* valid) {
  cv::Ptr<cv::ORB> orb = cv::ORB::create(2000);
  cv::Mat side_gray, center_gray;
  cv::cvtColor(side_bgr, side_gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(center_bgr, center_gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> side_points, center_points;
  cv::Mat side_descriptors, center_descriptors;
  orb->detectAndCompute(side_gray, side_arm == 0, side_points, side_descriptors);
  orb->detectAndCompute(center_gray, center_arm == 0, center_points, center_descriptors);
  if (side_descriptors.empty() || center_descriptors.empty()) return false;
  cv::BFMatcher matcher(cv::NORM_HAMMING, /*crossCheck=*/true);
  std::vector<cv::DMatch> matches;
  matcher.match(side_descriptors, center_descriptors, matches);
  if (matches.size() < 8) return false;
  std::vector<cv::Point2f> from, to;
  for (const cv::DMatch& m : matches) {
    from.push_back(side_points[static_cast<std::size_t>(m.queryIdx)].pt);
    to.push_back(center_points[static_cast<std::size_t>(m.trainIdx)].pt);
  }
  const cv::Mat H = cv::findHomography(from, to, cv::RANSAC, 3.0);
  if (H.empty()) return false;
  cv::warpPerspective(side_bgr, *warped, H, center_bgr.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  // Valid where the warp lands inside the side image and not on the side view's own arm.
  cv::Mat usable = side_arm == 0;
  cv::warpPerspective(usable, *valid, H, center_bgr.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  return true;
}

}  // namespace

Baselines ComputeBaselines(const SimulatedFrame& frame, const cv::Mat& arm_mask, const cv::Mat& past_bgr) {
  Baselines b;
  const cv::Mat& center = frame.views.center().color_bgr;
  b.past_only = past_bgr.clone();

  cv::Mat sum = cv::Mat::zeros(center.size(), CV_32FC3);
  cv::Mat count = cv::Mat::zeros(center.size(), CV_32FC1);
  for (CameraRole side : kSideRoles) {
    cv::Mat warped, valid;
    if (!WarpByHomography(frame.views[side].color_bgr, frame.arm_mask[side], center, arm_mask, &warped, &valid)) continue;
    cv::Mat warped_f;
    warped.convertTo(warped_f, CV_32FC3);
    cv::add(sum, warped_f, sum, valid);
    cv::add(count, 1.0, count, valid);
  }
  b.homography = cv::Mat::zeros(center.size(), CV_8UC3);
  for (int v = 0; v < center.rows; ++v) {
    for (int u = 0; u < center.cols; ++u) {
      const float n = count.at<float>(v, u);
      if (n > 0) {
        const cv::Vec3f s = sum.at<cv::Vec3f>(v, u) / n;
        b.homography.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<std::uint8_t>(s[0]),
                                                     cv::saturate_cast<std::uint8_t>(s[1]),
                                                     cv::saturate_cast<std::uint8_t>(s[2]));
      }
    }
  }
  cv::inpaint(center, arm_mask, b.inpaint, 5.0, cv::INPAINT_TELEA);
  return b;
}

Scores ScoreFrame(const SimulatedFrame& truth, const HalfDrResult& result, const Baselines& baselines,
                  double focal_px, double baseline_m) {
  Scores s;
  s.frames = 1;
  s.times = result.times;
  const cv::Mat& truth_class = truth.truth_class;
  const cv::Mat& truth_depth = truth.arm_free.center().depth_mm;
  const cv::Mat& truth_color = truth.arm_free.center().color_bgr;
  const double fb_mm = focal_px * baseline_m * 1e3;
  const std::array<const cv::Mat*, 4> covers = {&result.cover_bgr, &baselines.past_only, &baselines.homography,
                                                &baselines.inpaint};
  for (int v = 0; v < truth_class.rows; ++v) {
    const std::uint8_t* changed = truth.changed.empty() ? nullptr : truth.changed.ptr<std::uint8_t>(v);
    for (int u = 0; u < truth_class.cols; ++u) {
      const int pipeline_class = result.class_map.at<std::uint8_t>(v, u);
      const auto cls = static_cast<OcclusionClass>(truth_class.at<std::uint8_t>(v, u));
      if (pipeline_class != 0) ++s.confusion[static_cast<std::size_t>(pipeline_class)][static_cast<std::size_t>(cls)];
      if (cls == OcclusionClass::kNotArm || cls == OcclusionClass::kNoBackground) continue;
      // Color errors over the true arm area (where the arm hides a background).
      for (CoverMethod m : kCoverMethods) {
        const cv::Vec3b got = covers[static_cast<int>(m)]->at<cv::Vec3b>(v, u);
        const cv::Vec3b want = truth_color.at<cv::Vec3b>(v, u);
        s.color[static_cast<int>(m)].Add(got, want);
        s.color_by_class[static_cast<int>(m)][static_cast<int>(cls)].Add(got, want);
        if (changed != nullptr && changed[u] != 0) s.color_changed[static_cast<int>(m)].Add(got, want);
      }
      if (changed != nullptr && changed[u] != 0) {
        ++s.changed;
        if (pipeline_class == static_cast<int>(CoverClass::kPast)) ++s.changed_from_past;
      }
      const bool left_sees = cls == OcclusionClass::kLeftOnly || cls == OcclusionClass::kBoth;
      const bool right_sees = cls == OcclusionClass::kRightOnly || cls == OcclusionClass::kBoth;
      if (left_sees || right_sees) ++s.recoverable;
      if (cls == OcclusionClass::kNeither) {
        ++s.class_c;
        if (pipeline_class == static_cast<int>(CoverClass::kPast)) ++s.class_c_to_past;
      }
      if (pipeline_class == 0 || pipeline_class == static_cast<int>(CoverClass::kPast)) continue;
      ++s.recovered;
      const int source = result.hidden.source.at<std::uint8_t>(v, u);
      const double z_mm = truth_depth.at<std::uint16_t>(v, u);
      const double error_mm = std::abs(1e3 * result.hidden.depth_m.at<float>(v, u) - z_mm);
      // Half a pixel of disparity in depth: z^2 / (2 f b).
      const bool close = error_mm <= z_mm * z_mm / (2 * fb_mm);
      const bool seen = (source == 1 && left_sees) || (source == 2 && right_sees);
      if (close && seen) {
        ++s.correct;
        s.depth_error_correct_mm += error_mm;
      } else {
        s.depth_error_wrong_mm += error_mm;
      }
    }
  }
  return s;
}

}  // namespace halfdr::sim
