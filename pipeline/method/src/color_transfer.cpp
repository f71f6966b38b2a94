#include "halfdr/method/color_transfer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "halfdr/common/error.h"
#include "halfdr/geometry/camera.h"
#include "halfdr/method/hidden_area.h"

namespace halfdr {

namespace {

std::uint8_t Clamp8(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
}

// The gain of c = g s over the pairs `use` marks: the ratio of the sums, which noise and
// misregistration in either image do not bias (a least-squares slope would shrink toward
// 0 with the side's noise).
ChannelMap RatioOfSums(const std::vector<float>& s, const std::vector<float>& c, const std::vector<char>& use) {
  double sum_s = 0, sum_c = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!use[i]) continue;
    sum_s += s[i];
    sum_c += c[i];
  }
  ChannelMap map;
  if (sum_s > 0) map.gain = sum_c / sum_s;
  return map;
}

}  // namespace

cv::Vec3b ColorMap::Apply(const cv::Vec3b& bgr) const {
  cv::Vec3b out;
  for (int k = 0; k < 3; ++k) out[k] = Clamp8(channels[static_cast<std::size_t>(k)].gain * bgr[k]);
  return out;
}

ChannelMap FitChannel(const std::vector<float>& side, const std::vector<float>& center) {
  HALFDR_CHECK(side.size() == center.size());
  std::vector<char> use(side.size(), 1);
  ChannelMap map = RatioOfSums(side, center, use);
  std::vector<double> residual(side.size());
  for (int round = 0; round < 2; ++round) {
    if (side.empty()) break;
    for (std::size_t i = 0; i < side.size(); ++i) residual[i] = std::abs(center[i] - map.gain * side[i]);
    // The median residual (any selection gives the same value); the pairs are then judged
    // by the same residuals computed again, in the same arithmetic.
    const auto middle = residual.begin() + static_cast<std::ptrdiff_t>(residual.size() / 2);
    std::nth_element(residual.begin(), middle, residual.end());
    const double limit = 2.5 * std::max(1.4826 * *middle, 0.5);  // at least 1.25 levels: 8-bit rounding
    for (std::size_t i = 0; i < side.size(); ++i) use[i] = std::abs(center[i] - map.gain * side[i]) <= limit;
    map = RatioOfSums(side, center, use);
  }
  return map;
}

ColorTransfer::ColorTransfer(const Rig& rig, ColorTransferParams params) : params_(params), center_(rig.center()) {
  HALFDR_CHECK(params_.stride_px >= 1 && params_.smoothing > 0 && params_.smoothing <= 1);
  for (int k = 0; k < 2; ++k) {
    const CameraRole role = kSideRoles[static_cast<std::size_t>(k)];
    has_side_[static_cast<std::size_t>(k)] = rig.has(role);
    if (!rig.has(role)) continue;
    sides_[static_cast<std::size_t>(k)] = rig.camera(role);
    X_SC_[static_cast<std::size_t>(k)] = rig.camera(role).X_CW() * center_.X_WC();
  }
  if (params_.enabled) center_rays_ = center_.ImageRays();
}

void ColorTransfer::Fit(const cv::Mat& center_bgr, const cv::Mat& center_depth_mm, const cv::Mat& center_arm_mask,
                        const std::array<const cv::Mat*, 2>& side_bgr, const std::array<const cv::Mat*, 2>& side_depth_mm,
                        const std::array<const cv::Mat*, 2>& side_arm_mask) {
  if (!params_.enabled || center_depth_mm.empty()) return;
  const int stride = params_.stride_px;
  const int guard = 8;  // away from the arm: its edge mixes arm and background
  const bool center_has_arm = !center_arm_mask.empty();
  // The two sides are fitted in parallel: each writes its own map.
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& sides) {
    for (std::size_t k = static_cast<std::size_t>(sides.start); k < static_cast<std::size_t>(sides.end); ++k) {
      if (!has_side_[k] || side_bgr[k] == nullptr || side_bgr[k]->empty() || side_depth_mm[k]->empty()) continue;
      const PinholeCamera& side = sides_[k];
      const cv::Mat& arm = side_arm_mask[k] != nullptr ? *side_arm_mask[k] : cv::Mat();
      const bool side_has_arm = !arm.empty();
      std::array<std::vector<float>, 3> s, c;
      for (std::size_t ch = 0; ch < 3; ++ch) {
        s[ch].reserve(static_cast<std::size_t>(center_bgr.rows / stride + 1) * static_cast<std::size_t>(center_bgr.cols / stride + 1));
        c[ch].reserve(s[ch].capacity());
      }
      for (int v = guard; v < center_bgr.rows - guard; v += stride) {
        const auto* depth = center_depth_mm.ptr<std::uint16_t>(v);
        const auto* rays = center_rays_.ptr<cv::Vec2f>(v);
        const auto* color = center_bgr.ptr<cv::Vec3b>(v);
        for (int u = guard; u < center_bgr.cols - guard; u += stride) {
          if (depth[u] == kNoDepth) continue;
          if (center_has_arm &&
              (center_arm_mask.at<std::uint8_t>(v, u) != 0 || center_arm_mask.at<std::uint8_t>(v - guard, u) != 0 ||
               center_arm_mask.at<std::uint8_t>(v + guard, u) != 0 || center_arm_mask.at<std::uint8_t>(v, u - guard) != 0 ||
               center_arm_mask.at<std::uint8_t>(v, u + guard) != 0)) {
            continue;
          }
          const double z = 1e-3 * depth[u];
          const Eigen::Vector3d p_C(rays[u][0] * z, rays[u][1] * z, z);
          const Eigen::Vector3d p_S = X_SC_[k] * p_C;
          if (!(p_S.z() > 0)) continue;
          const Eigen::Vector2d uv = side.ImagePointFromCamera(p_S);
          const int us = static_cast<int>(std::lround(uv.x()));
          const int vs = static_cast<int>(std::lround(uv.y()));
          if (us < 0 || vs < 0 || us >= side_bgr[k]->cols || vs >= side_bgr[k]->rows) continue;
          if (side_has_arm && arm.at<std::uint8_t>(vs, us) != 0) continue;
          const std::uint16_t zs = side_depth_mm[k]->at<std::uint16_t>(vs, us);
          const double expected_mm = 1e3 * p_S.z();
          if (zs == kNoDepth || std::abs(zs - expected_mm) > std::max(10.0, 0.02 * expected_mm)) continue;
          const cv::Vec3b side_color = side_bgr[k]->at<cv::Vec3b>(vs, us);
          for (std::size_t ch = 0; ch < 3; ++ch) {
            s[ch].push_back(side_color[static_cast<int>(ch)]);
            c[ch].push_back(color[u][static_cast<int>(ch)]);
          }
        }
      }
      ColorMap& map = maps_[k];
      map.pairs = static_cast<int>(s[0].size());
      if (map.pairs < params_.min_pairs) continue;
      const double w = map.fitted ? params_.smoothing : 1.0;
      for (std::size_t ch = 0; ch < 3; ++ch) {
        const ChannelMap fit = FitChannel(s[ch], c[ch]);
        map.channels[ch].gain += w * (fit.gain - map.channels[ch].gain);
      }
      map.fitted = true;
    }
  });
}

void ColorTransfer::Apply(HiddenArea* hidden, cv::Rect roi) const {
  HALFDR_CHECK(hidden != nullptr);
  if (!params_.enabled || (!maps_[0].fitted && !maps_[1].fitted)) return;
  const cv::Rect all(cv::Point(), hidden->source.size());
  roi = roi.empty() ? all : roi & all;
  // Each map as a table per channel: tables[k][256 ch + level], the identity where unfitted.
  std::array<std::array<std::uint8_t, 3 * 256>, 2> tables{};
  for (std::size_t k = 0; k < 2; ++k) {
    for (int level = 0; level < 256; ++level) {
      const cv::Vec3b gray(static_cast<std::uint8_t>(level), static_cast<std::uint8_t>(level), static_cast<std::uint8_t>(level));
      const cv::Vec3b mapped = maps_[k].fitted ? maps_[k].Apply(gray) : gray;
      for (std::size_t ch = 0; ch < 3; ++ch) tables[k][256 * ch + static_cast<std::size_t>(level)] = mapped[static_cast<int>(ch)];
    }
  }
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* source = hidden->source.ptr<std::uint8_t>(v);
    auto* cover = hidden->cover_bgr.ptr<std::uint8_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (source[u] == 0) continue;
      const std::array<std::uint8_t, 3 * 256>& table = tables[source[u] == 1 ? 0 : 1];
      std::uint8_t* c = cover + 3 * u;
      for (std::size_t ch = 0; ch < 3; ++ch) c[ch] = table[256 * ch + c[ch]];
    }
  }
}

}  // namespace halfdr
