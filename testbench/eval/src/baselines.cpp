#include "halfdr/eval/baselines.h"

#include <array>
#include <vector>

#include <tbb/task_group.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/method/inpaint.h"
#include "hamming_match.h"

namespace halfdr {

const char* ToString(CoverMethod method) { return NameOf(kCoverMethodNames, method); }

namespace {

// ORB features of an image outside a mask (the arm): the planar baseline's input.
struct Features {
  std::vector<cv::KeyPoint> points;
  cv::Mat descriptors;
};

Features OrbFeatures(const cv::Mat& bgr, const cv::Mat& arm) {
  cv::Ptr<cv::ORB> orb = cv::ORB::create(2000);
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  Features f;
  orb->detectAndCompute(gray, arm == 0, f.points, f.descriptors);
  return f;
}

// A side view warped into the center by the homography of feature matches outside the
// arm: the planar-background assumption of most earlier see-through systems.
bool WarpByHomography(const cv::Mat& side_bgr, const cv::Mat& side_arm, const Features& center, cv::Size center_size,
                      cv::Mat* warped, cv::Mat* valid) {
  const Features side = OrbFeatures(side_bgr, side_arm);
  if (side.descriptors.empty() || center.descriptors.empty()) return false;
  // cv::BFMatcher(NORM_HAMMING, crossCheck)'s matches, faster.
  const std::vector<cv::DMatch> matches = CrossCheckedHammingMatches(side.descriptors, center.descriptors);
  if (matches.size() < 8) return false;
  std::vector<cv::Point2f> from, to;
  for (const cv::DMatch& m : matches) {
    from.push_back(side.points[static_cast<std::size_t>(m.queryIdx)].pt);
    to.push_back(center.points[static_cast<std::size_t>(m.trainIdx)].pt);
  }
  const cv::Mat H = cv::findHomography(from, to, cv::RANSAC, 3.0);
  if (H.empty()) return false;
  cv::warpPerspective(side_bgr, *warped, H, center_size, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  // Valid where the warp lands inside the side image and not on the side view's own arm.
  cv::Mat usable = side_arm == 0;
  cv::warpPerspective(usable, *valid, H, center_size, cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  return true;
}

}  // namespace

Baselines ComputeBaselines(const Triplet& frame, const TruthFrame& truth, const cv::Mat& past_bgr) {
  Baselines b;
  const cv::Mat& center = frame.views.center().color_bgr;
  const cv::Mat& arm_mask = truth.arm_mask.center();
  if (!past_bgr.empty()) b.past_only = past_bgr.clone();

  // The inpainting, and each side's features, matches and warp, are independent of each
  // other: they run side by side (each is deterministic: OpenCV's RANSAC seeds its own
  // generator), and the sides are summed in their order after.
  tbb::task_group work;
  work.run([&] { b.inpaint = InpaintTelea(center, arm_mask); });
  const Features center_features = OrbFeatures(center, arm_mask);
  std::array<cv::Mat, 2> warped, valid;
  std::array<bool, 2> warped_ok{};
  for (std::size_t k = 0; k < kSideRoles.size(); ++k) {
    const RgbdView& view = frame.views[kSideRoles[k]];
    if (!view.present()) continue;
    work.run([&, k] {
      const cv::Mat& own_arm = truth.arm_mask[kSideRoles[k]];
      const cv::Mat side_arm = own_arm.empty() ? cv::Mat(cv::Mat::zeros(view.color_bgr.size(), CV_8UC1)) : own_arm;
      warped_ok[k] = WarpByHomography(view.color_bgr, side_arm, center_features, center.size(), &warped[k], &valid[k]);
    });
  }
  work.wait();
  cv::Mat sum = cv::Mat::zeros(center.size(), CV_32FC3);
  cv::Mat count = cv::Mat::zeros(center.size(), CV_32FC1);
  for (std::size_t k = 0; k < kSideRoles.size(); ++k) {
    if (!warped_ok[k]) continue;
    cv::Mat warped_f;
    warped[k].convertTo(warped_f, CV_32FC3);
    cv::add(sum, warped_f, sum, valid[k]);
    cv::add(count, 1.0, count, valid[k]);
  }
  b.homography = cv::Mat::zeros(center.size(), CV_8UC3);
  for (int v = 0; v < center.rows; ++v) {
    const float* n_row = count.ptr<float>(v);
    const cv::Vec3f* sum_row = sum.ptr<cv::Vec3f>(v);
    cv::Vec3b* out = b.homography.ptr<cv::Vec3b>(v);
    for (int u = 0; u < center.cols; ++u) {
      const float n = n_row[u];
      if (n > 0) {
        const cv::Vec3f s = sum_row[u] / n;
        out[u] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(s[0]), cv::saturate_cast<std::uint8_t>(s[1]),
                           cv::saturate_cast<std::uint8_t>(s[2]));
      }
    }
  }
  return b;
}

}  // namespace halfdr
