#include "halfdr/method/background_memory.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/geometry/camera.h"
#include "halfdr/method/hidden_area.h"

namespace halfdr {

namespace {

constexpr float kNever = -std::numeric_limits<float>::infinity();

std::uint16_t ToMm(float depth_m) {
  const float mm = depth_m * 1e3f + 0.5f;
  return mm >= 1.0f && mm < 65535.0f ? static_cast<std::uint16_t>(mm) : kNoDepth;
}

// The agree-or-replace rule in integers: colors in 1/16 levels, weights in 1/65536.
struct Rule {
  int color16 = 256;
  int depth_floor_mm = 10;
  int depth_ratio_q16 = 1311;
  int max_samples = 8;
  std::array<int, 256> weight_q16{};  // 65536 / n

  explicit Rule(const BackgroundMemoryParams& p)
      : color16(static_cast<int>(std::lround(16 * p.color_change_levels))),
        depth_floor_mm(static_cast<int>(std::lround(p.depth_floor_mm))),
        depth_ratio_q16(static_cast<int>(std::lround(65536 * p.depth_ratio))),
        max_samples(p.max_samples) {
    for (int n = 1; n < 256; ++n) weight_q16[static_cast<std::size_t>(n)] = (65536 + n / 2) / n;
  }

  bool Agrees(const std::uint16_t* mean, const std::uint8_t* color, int z_memory, int z) const {
    for (int k = 0; k < 3; ++k) {
      const int d = static_cast<int>(mean[k]) - 16 * color[k];
      if (d > color16 || d < -color16) return false;
    }
    return z_memory == kNoDepth || z == kNoDepth || DepthAgrees(z_memory, z);
  }

  bool DepthAgrees(int z_memory, int z) const {
    const int tolerance = std::max(depth_floor_mm, (z_memory * depth_ratio_q16) >> 16);
    const int dz = z - z_memory;
    return dz <= tolerance && dz >= -tolerance;
  }

  // Joins the observation to the mean when it agrees; else it replaces the memory.
  void Take(std::uint16_t* mean, std::uint8_t* n, std::uint16_t* z_memory, const std::uint8_t* color, int z) const {
    if (*n > 0 && Agrees(mean, color, *z_memory, z)) {
      const int samples = std::min<int>(*n + 1, max_samples);
      const int w = weight_q16[static_cast<std::size_t>(samples)];
      *n = static_cast<std::uint8_t>(samples);
      for (int k = 0; k < 3; ++k) mean[k] = static_cast<std::uint16_t>(mean[k] + (((16 * color[k] - mean[k]) * w + 32768) >> 16));
      if (z != kNoDepth) {
        *z_memory = static_cast<std::uint16_t>(*z_memory == kNoDepth ? z : *z_memory + (((z - *z_memory) * w + 32768) >> 16));
      }
    } else {
      *n = 1;
      for (int k = 0; k < 3; ++k) mean[k] = static_cast<std::uint16_t>(16 * color[k]);
      *z_memory = static_cast<std::uint16_t>(z);
    }
  }
};

}  // namespace

BackgroundMemory::BackgroundMemory(BackgroundMemoryParams params) : params_(params) {
  HALFDR_CHECK(params_.max_samples >= 1 && params_.max_samples <= 255 && params_.edge_px >= 0 &&
               params_.confirm_frames >= 1);
}

void BackgroundMemory::Reset(const cv::Mat& past_bgr, cv::Size size) {
  HALFDR_CHECK(past_bgr.empty() || (past_bgr.type() == CV_8UC3 && past_bgr.size() == size));
  depth_mm_ = cv::Mat::zeros(size, CV_16UC1);
  time_s_ = cv::Mat(size, CV_32FC1, cv::Scalar(kNever));
  source_ = cv::Mat::zeros(size, CV_8UC1);
  pending_color_ = cv::Mat::zeros(size, CV_8UC3);
  pending_depth_mm_ = cv::Mat::zeros(size, CV_16UC1);
  pending_call_ = cv::Mat::zeros(size, CV_32SC1);
  pending_count_ = cv::Mat::zeros(size, CV_8UC1);
  recovered_calls_ = 0;
  last_time_s_ = -std::numeric_limits<double>::infinity();
  time_base_s_ = 0;
  if (past_bgr.empty()) {
    color16_ = cv::Mat::zeros(size, CV_16UC3);
    samples_ = cv::Mat::zeros(size, CV_8UC1);
    return;
  }
  past_bgr.convertTo(color16_, CV_16UC3, 16.0);
  samples_ = cv::Mat(size, CV_8UC1, cv::Scalar(1));
  source_.setTo(static_cast<int>(MemorySource::kPast));
}

void BackgroundMemory::ObserveCenter(const cv::Mat& color_bgr, const cv::Mat& depth_mm, const cv::Mat& arm_mask,
                                     double t_s) {
  HALFDR_CHECK(started() && color_bgr.size() == color16_.size() && color_bgr.type() == CV_8UC3);
  HALFDR_CHECK(depth_mm.empty() || (depth_mm.size() == color16_.size() && depth_mm.type() == CV_16UC1));
  HALFDR_CHECK(arm_mask.empty() || (arm_mask.size() == color16_.size() && arm_mask.type() == CV_8UC1));
  if (last_time_s_ == -std::numeric_limits<double>::infinity()) time_base_s_ = t_s;
  last_time_s_ = std::max(last_time_s_, t_s);
  const float t = static_cast<float>(t_s - time_base_s_);
  // The arm area grown by edge_px, inside its bounding box only.
  const bool has_arm = !arm_mask.empty() && cv::countNonZero(arm_mask) > 0;
  if (has_arm) {
    excluded_.create(arm_mask.size(), CV_8UC1);
    excluded_.setTo(0);
    const int r = params_.edge_px;
    const cv::Rect box = cv::boundingRect(arm_mask);
    const cv::Rect grown = cv::Rect(box.x - r, box.y - r, box.width + 2 * r, box.height + 2 * r) & cv::Rect(cv::Point(), arm_mask.size());
    if (r > 0) {
      cv::dilate(arm_mask(grown), excluded_(grown), cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
    } else {
      arm_mask(grown).copyTo(excluded_(grown));
    }
  }
  const Rule rule(params_);
  const std::uint8_t kCenter = static_cast<std::uint8_t>(MemorySource::kCenter);
  for (int v = 0; v < color16_.rows; ++v) {
    const auto* color = color_bgr.ptr<std::uint8_t>(v);
    const auto* depth = depth_mm.empty() ? nullptr : depth_mm.ptr<std::uint16_t>(v);
    const auto* arm = has_arm ? excluded_.ptr<std::uint8_t>(v) : nullptr;
    auto* mean = color16_.ptr<std::uint16_t>(v);
    auto* n = samples_.ptr<std::uint8_t>(v);
    auto* z_memory = depth_mm_.ptr<std::uint16_t>(v);
    auto* time = time_s_.ptr<float>(v);
    auto* source = source_.ptr<std::uint8_t>(v);
    for (int u = 0; u < color16_.cols; ++u) {
      if (arm != nullptr && arm[u] != 0) continue;
      rule.Take(mean + 3 * u, n + u, z_memory + u, color + 3 * u, depth != nullptr ? depth[u] : kNoDepth);
      time[u] = t;
      source[u] = kCenter;
    }
  }
}

void BackgroundMemory::ObserveRecovered(const HiddenArea& hidden, double t_s) {
  HALFDR_CHECK(started() && hidden.source.size() == color16_.size());
  if (last_time_s_ == -std::numeric_limits<double>::infinity()) time_base_s_ = t_s;
  last_time_s_ = std::max(last_time_s_, t_s);
  const float t = static_cast<float>(t_s - time_base_s_);
  ++recovered_calls_;
  const Rule rule(params_);
  for (int v = 0; v < color16_.rows; ++v) {
    const auto* from = hidden.source.ptr<std::uint8_t>(v);
    const auto* color = hidden.cover_bgr.ptr<std::uint8_t>(v);
    const auto* depth = hidden.depth_m.ptr<float>(v);
    auto* mean = color16_.ptr<std::uint16_t>(v);
    auto* n = samples_.ptr<std::uint8_t>(v);
    auto* z_memory = depth_mm_.ptr<std::uint16_t>(v);
    auto* time = time_s_.ptr<float>(v);
    auto* source = source_.ptr<std::uint8_t>(v);
    auto* pending_color = pending_color_.ptr<std::uint8_t>(v);
    auto* pending_depth = pending_depth_mm_.ptr<std::uint16_t>(v);
    auto* pending_call = pending_call_.ptr<std::int32_t>(v);
    auto* pending_count = pending_count_.ptr<std::uint8_t>(v);
    for (int u = 0; u < color16_.cols; ++u) {
      if (from[u] == 0) continue;
      const std::uint16_t z = ToMm(depth[u]);
      if (z == kNoDepth) continue;
      const std::uint8_t* c = color + 3 * u;
      // What the center saw is trusted over one recovered match: a recovered pixel that
      // disagrees with it waits for a second one that agrees with it.
      // An agreeing match confirms the memory: its time is renewed, its color kept (the
      // center's own view, not an interpolated one). One that disagrees, a change or a
      // wrong match, replaces it only when the next frame's match agrees with it.
      if (n[u] > 0 && rule.Agrees(mean + 3 * u, c, z_memory[u], z)) {
        time[u] = t;
        pending_depth[u] = kNoDepth;
        continue;
      }
      if (n[u] > 0 && !params_.replace_from_sides) continue;
      // How many frames in a row, this one included, have matched here alike.
      int in_a_row = 1;
      if (pending_depth[u] != kNoDepth && pending_call[u] == recovered_calls_ - 1) {
        const std::uint8_t* p = pending_color + 3 * u;
        const std::uint16_t pending16[3] = {static_cast<std::uint16_t>(16 * p[0]), static_cast<std::uint16_t>(16 * p[1]),
                                            static_cast<std::uint16_t>(16 * p[2])};
        if (rule.Agrees(pending16, c, pending_depth[u], z)) in_a_row = pending_count[u] + 1;
      }
      if (n[u] == 0 || in_a_row >= params_.confirm_frames) {
        n[u] = 0;  // replaced, not averaged
        rule.Take(mean + 3 * u, n + u, z_memory + u, c, z);
        time[u] = t;
        source[u] = static_cast<std::uint8_t>(from[u] == 1 ? MemorySource::kLeft : MemorySource::kRight);
        pending_depth[u] = kNoDepth;
      } else {
        std::copy(c, c + 3, pending_color + 3 * u);
        pending_depth[u] = z;
        pending_call[u] = recovered_calls_;
        pending_count[u] = static_cast<std::uint8_t>(std::min(in_a_row, 255));
      }
    }
  }
}

int BackgroundMemory::Steady(HiddenArea* hidden, cv::Rect roi) const {
  HALFDR_CHECK(hidden != nullptr && started() && hidden->source.size() == color16_.size());
  if (!params_.steady) return 0;
  const cv::Rect all(cv::Point(), color16_.size());
  roi = roi.empty() ? all : roi & all;
  const Rule rule(params_);
  int steadied = 0;
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* from = hidden->source.ptr<std::uint8_t>(v);
    auto* color = hidden->cover_bgr.ptr<std::uint8_t>(v);
    const auto* depth = hidden->depth_m.ptr<float>(v);
    const auto* mean = color16_.ptr<std::uint16_t>(v);
    const auto* n = samples_.ptr<std::uint8_t>(v);
    const auto* z_memory = depth_mm_.ptr<std::uint16_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (from[u] == 0 || n[u] == 0) continue;
      const std::uint16_t z = ToMm(depth[u]);
      std::uint8_t* c = color + 3 * u;
      if (z == kNoDepth || !rule.Agrees(mean + 3 * u, c, z_memory[u], z)) continue;
      for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>((mean[3 * u + k] + 8) >> 4);
      ++steadied;
    }
  }
  return steadied;
}

void BackgroundMemory::Image(cv::Mat* color_bgr, cv::Mat* known, cv::Rect roi) const {
  HALFDR_CHECK(started() && color_bgr != nullptr && known != nullptr);
  const cv::Rect all(cv::Point(), color16_.size());
  roi = roi.empty() ? all : roi & all;
  if (color_bgr->size() != color16_.size() || color_bgr->type() != CV_8UC3) *color_bgr = cv::Mat::zeros(color16_.size(), CV_8UC3);
  if (known->size() != color16_.size() || known->type() != CV_8UC1) *known = cv::Mat::zeros(color16_.size(), CV_8UC1);
  color16_(roi).convertTo((*color_bgr)(roi), CV_8UC3, 1.0 / 16);  // rounded
  cv::compare(samples_(roi), 0, (*known)(roi), cv::CMP_GT);
}

double BackgroundMemory::AgeAt(int v, int u, double t_s) const {
  const float seen = time_s_.at<float>(v, u);
  return seen == kNever ? kUnknownAge : std::max(0.0, t_s - (time_base_s_ + seen));
}

}  // namespace halfdr
