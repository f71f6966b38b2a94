#include "halfdr/method/background_memory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/geometry/camera.h"
#include "halfdr/method/hidden_area.h"
#include "memory_rule.h"

namespace halfdr {

namespace {

using memory::CenterRow;
using memory::MeanAt;
using memory::Rule;

constexpr float kNever = -std::numeric_limits<float>::infinity();

std::uint16_t ToMm(float depth_m) {
  const float mm = depth_m * 1e3f + 0.5f;
  return mm >= 1.0f && mm < 65535.0f ? static_cast<std::uint16_t>(mm) : kNoDepth;
}

}  // namespace

BackgroundMemory::BackgroundMemory(BackgroundMemoryParams params) : params_(params) {
  HALFDR_CHECK(params_.max_samples >= 1 && params_.max_samples <= 255 && params_.edge_px >= 0 && params_.change_radius_px >= 0 &&
               params_.confirm_frames >= 1);
}

void BackgroundMemory::Reset(const cv::Mat& past_bgr, const cv::Mat& past_depth_mm, cv::Size size) {
  HALFDR_CHECK(past_bgr.empty() || (past_bgr.type() == CV_8UC3 && past_bgr.size() == size));
  HALFDR_CHECK(past_depth_mm.empty() || (past_depth_mm.type() == CV_16UC1 && past_depth_mm.size() == size));
  depth_mm_ = cv::Mat::zeros(size, CV_16UC1);
  // A depth without its color is no memory: the memory holds what it has a color for.
  past_depth_mm_ = past_depth_mm.empty() || past_bgr.empty() ? cv::Mat() : past_depth_mm.clone();
  time_s_ = cv::Mat(size, CV_32FC1, cv::Scalar(kNever));
  source_ = cv::Mat::zeros(size, CV_8UC1);
  pending_color_ = cv::Mat::zeros(size, CV_8UC3);
  pending_depth_mm_ = cv::Mat::zeros(size, CV_16UC1);
  pending_call_ = cv::Mat::zeros(size, CV_32SC1);
  pending_count_ = cv::Mat::zeros(size, CV_8UC1);
  changed_ = cv::Mat::zeros(size, CV_8UC1);
  changed_regions_ = cv::Mat::zeros(size, CV_8UC1);
  frame_marks_ = cv::Mat::zeros(size, CV_8UC1);
  recovered_calls_ = 0;
  last_time_s_ = -std::numeric_limits<double>::infinity();
  time_base_s_ = 0;
  if (past_bgr.empty()) {
    for (cv::Mat& plane : mean16_) plane = cv::Mat::zeros(size, CV_16UC1);
    samples_ = cv::Mat::zeros(size, CV_8UC1);
    return;
  }
  cv::Mat past16;
  past_bgr.convertTo(past16, CV_16UC3, 16.0);
  std::vector<cv::Mat> planes;
  cv::split(past16, planes);
  for (std::size_t k = 0; k < 3; ++k) mean16_[k] = planes[k];
  samples_ = cv::Mat(size, CV_8UC1, cv::Scalar(1));
  source_.setTo(static_cast<int>(MemorySource::kPast));
}

void BackgroundMemory::ObserveCenter(const cv::Mat& color_bgr, const cv::Mat& depth_mm, const cv::Mat& arm_mask,
                                     double t_s) {
  HALFDR_CHECK(started() && color_bgr.size() == size() && color_bgr.type() == CV_8UC3);
  HALFDR_CHECK(depth_mm.empty() || (depth_mm.size() == size() && depth_mm.type() == CV_16UC1));
  HALFDR_CHECK(arm_mask.empty() || (arm_mask.size() == size() && arm_mask.type() == CV_8UC1));
  if (last_time_s_ == -std::numeric_limits<double>::infinity()) time_base_s_ = t_s;
  last_time_s_ = std::max(last_time_s_, t_s);
  const float t = static_cast<float>(t_s - time_base_s_);
  // The arm area grown by edge_px, inside its bounding box only; the buffer is cleared
  // where the last frame's was set.
  const cv::Rect box = arm_mask.empty() ? cv::Rect() : cv::boundingRect(arm_mask);
  const bool has_arm = !box.empty();
  if (excluded_.size() != size()) {
    excluded_ = cv::Mat::zeros(size(), CV_8UC1);
    excluded_box_ = cv::Rect();
  }
  excluded_(excluded_box_).setTo(0);
  excluded_box_ = cv::Rect();
  if (has_arm) {
    const int r = params_.edge_px;
    excluded_box_ = cv::Rect(box.x - r, box.y - r, box.width + 2 * r, box.height + 2 * r) & cv::Rect(cv::Point(), size());
    if (r > 0) {
      cv::dilate(arm_mask(excluded_box_), excluded_(excluded_box_),
                 cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
    } else {
      arm_mask(excluded_box_).copyTo(excluded_(excluded_box_));
    }
  }
  frame_marks_.setTo(0);
  const Rule rule(params_);
  const std::uint8_t kCenter = static_cast<std::uint8_t>(MemorySource::kCenter);
  const memory::RowKernel lanes = memory::ChooseRowKernel(rule);
  // Every pixel's memory is its own: bands of rows in parallel give the same bytes.
  cv::parallel_for_(cv::Range(0, samples_.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const CenterRow row{color_bgr.ptr<std::uint8_t>(v),
                          depth_mm.empty() ? nullptr : depth_mm.ptr<std::uint16_t>(v),
                          has_arm ? excluded_.ptr<std::uint8_t>(v) : nullptr,
                          MeanRow(v),
                          samples_.ptr<std::uint8_t>(v),
                          depth_mm_.ptr<std::uint16_t>(v),
                          time_s_.ptr<float>(v),
                          source_.ptr<std::uint8_t>(v),
                          frame_marks_.ptr<std::uint8_t>(v)};
      int u = lanes != nullptr ? lanes(rule, row, samples_.cols, t, kCenter) : 0;
      for (; u < samples_.cols; ++u) {
        if (row.excluded != nullptr && row.excluded[u] != 0) continue;
        if (rule.Take(MeanAt(row.mean, u), row.samples + u, row.depth_memory + u, row.color + 3 * u,
                      row.depth != nullptr ? row.depth[u] : kNoDepth)) {
          row.changed[u] = 255;
        }
        row.time[u] = t;
        row.source[u] = kCenter;
      }
    }
  }, 4);
  AddChanges();
}

void BackgroundMemory::AddChanges() {
  // Only the box of this frame's marks, and the opening's reach around it, is touched:
  // outside it the marks are 0, and so is their opening.
  const cv::Rect marked = cv::boundingRect(frame_marks_);
  if (marked.empty()) return;
  const int reach = kChangeRegionPx;
  const cv::Rect box = cv::Rect(marked.x - reach, marked.y - reach, marked.width + 2 * reach, marked.height + 2 * reach) &
                       cv::Rect(cv::Point(), size());
  cv::Mat marks = frame_marks_(box);
  cv::Mat changed = changed_(box);
  cv::bitwise_or(changed, marks, changed);
  // A change of the scene is a region: at least kChangeRegionPx pixels across in one frame.
  // The sensors' noise replaces single pixels and thin lines along depth edges, never a
  // region (docs/method.md#visibility); the opening keeps only the regions.
  const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(kChangeRegionPx, kChangeRegionPx));
  cv::morphologyEx(marks, marks, cv::MORPH_OPEN, square);
  cv::Mat regions = changed_regions_(box);
  cv::bitwise_or(regions, marks, regions);
}

void BackgroundMemory::ObserveRecovered(const HiddenArea& hidden, double t_s, cv::Rect roi) {
  HALFDR_CHECK(started() && hidden.source.size() == size());
  const cv::Rect all(cv::Point(), size());
  roi = roi.empty() ? all : roi & all;
  if (last_time_s_ == -std::numeric_limits<double>::infinity()) time_base_s_ = t_s;
  last_time_s_ = std::max(last_time_s_, t_s);
  const float t = static_cast<float>(t_s - time_base_s_);
  ++recovered_calls_;
  const Rule rule(params_);
  // Where a recovered pixel may replace what the memory holds: within change_radius_px of a
  // pixel where the center saw the background change.
  const int radius = params_.change_radius_px;
  if (radius > 0) NearChange(roi, &near_change_);
  const auto near_change = [&](int v, int u) { return near_change_.at<std::uint8_t>(v, u) != 0; };
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* from = hidden.source.ptr<std::uint8_t>(v);
    const auto* color = hidden.cover_bgr.ptr<std::uint8_t>(v);
    const auto* depth = hidden.depth_m.ptr<float>(v);
    const std::array<std::uint16_t*, 3> mean = MeanRow(v);
    auto* n = samples_.ptr<std::uint8_t>(v);
    auto* z_memory = depth_mm_.ptr<std::uint16_t>(v);
    auto* time = time_s_.ptr<float>(v);
    auto* source = source_.ptr<std::uint8_t>(v);
    auto* pending_color = pending_color_.ptr<std::uint8_t>(v);
    auto* pending_depth = pending_depth_mm_.ptr<std::uint16_t>(v);
    auto* pending_call = pending_call_.ptr<std::int32_t>(v);
    auto* pending_count = pending_count_.ptr<std::uint8_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (from[u] == 0) continue;
      const std::uint16_t z = ToMm(depth[u]);
      if (z == kNoDepth) continue;
      const std::uint8_t* c = color + 3 * u;
      // What the center saw is trusted over one recovered match: a recovered pixel that
      // disagrees with it waits for a second one that agrees with it.
      // An agreeing match confirms the memory: its time is renewed, its color kept (the
      // center's own view, not an interpolated one). One that disagrees, a change or a
      // wrong match, replaces it only when the next frame's match agrees with it.
      if (n[u] > 0 && rule.Agrees(MeanAt(mean, u), c, z_memory[u], z)) {
        time[u] = t;
        pending_depth[u] = kNoDepth;
        continue;
      }
      if (n[u] > 0 && !params_.replace_from_sides) continue;
      if (n[u] > 0 && radius > 0 && !near_change(v, u)) continue;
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
        rule.Take(MeanAt(mean, u), n + u, z_memory + u, c, z);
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
  HALFDR_CHECK(hidden != nullptr && started() && hidden->source.size() == size());
  if (!params_.steady) return 0;
  const cv::Rect all(cv::Point(), size());
  roi = roi.empty() ? all : roi & all;
  const Rule rule(params_);
  int steadied = 0;
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* from = hidden->source.ptr<std::uint8_t>(v);
    auto* color = hidden->cover_bgr.ptr<std::uint8_t>(v);
    const auto* depth = hidden->depth_m.ptr<float>(v);
    const std::array<const std::uint16_t*, 3> mean = MeanRow(v);
    const auto* n = samples_.ptr<std::uint8_t>(v);
    const auto* z_memory = depth_mm_.ptr<std::uint16_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (from[u] == 0 || n[u] == 0) continue;
      const std::uint16_t z = ToMm(depth[u]);
      std::uint8_t* c = color + 3 * u;
      if (z == kNoDepth || !rule.Agrees(std::array<std::uint16_t, 3>{mean[0][u], mean[1][u], mean[2][u]}, c, z_memory[u], z)) continue;
      for (std::size_t k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>((mean[k][u] + 8) >> 4);
      ++steadied;
    }
  }
  return steadied;
}

void BackgroundMemory::Image(cv::Mat* color_bgr, cv::Mat* known, cv::Rect roi) const {
  HALFDR_CHECK(started() && color_bgr != nullptr && known != nullptr);
  const cv::Rect all(cv::Point(), size());
  roi = roi.empty() ? all : roi & all;
  if (color_bgr->size() != size() || color_bgr->type() != CV_8UC3) *color_bgr = cv::Mat::zeros(size(), CV_8UC3);
  if (known->size() != size() || known->type() != CV_8UC1) *known = cv::Mat::zeros(size(), CV_8UC1);
  std::array<cv::Mat, 3> planes;
  // Rounded half up, as Steady rounds ((m + 8) >> 4): m / 16 is a multiple of 1/16, and
  // adding 1/64 lifts only the halves over OpenCV's round-half-to-even.
  for (std::size_t k = 0; k < 3; ++k) mean16_[k](roi).convertTo(planes[k], CV_8UC1, 1.0 / 16, 1.0 / 64);
  cv::merge(planes.data(), 3, (*color_bgr)(roi));
  cv::compare(samples_(roi), 0, (*known)(roi), cv::CMP_GT);
}

std::array<std::uint16_t*, 3> BackgroundMemory::MeanRow(int v) {
  return {mean16_[0].ptr<std::uint16_t>(v), mean16_[1].ptr<std::uint16_t>(v), mean16_[2].ptr<std::uint16_t>(v)};
}

std::array<const std::uint16_t*, 3> BackgroundMemory::MeanRow(int v) const {
  return {mean16_[0].ptr<std::uint16_t>(v), mean16_[1].ptr<std::uint16_t>(v), mean16_[2].ptr<std::uint16_t>(v)};
}

void BackgroundMemory::NearChange(cv::Rect roi, cv::Mat* near, ChangeKind kind) const {
  HALFDR_CHECK(started() && near != nullptr);
  const cv::Rect all(cv::Point(), size());
  roi &= all;
  if (near->size() != size() || near->type() != CV_8UC1) *near = cv::Mat::zeros(size(), CV_8UC1);
  const int radius = params_.change_radius_px;
  if (radius == 0) {
    (*near)(roi).setTo(255);
    return;
  }
  // A box of side 2 radius + 1 around each pixel holds a mark when its sum in the integral
  // image of the marks, over roi grown by the radius, is not 0.
  const cv::Rect grown =
      cv::Rect(roi.x - radius, roi.y - radius, roi.width + 2 * radius, roi.height + 2 * radius) & all;
  const cv::Mat& marks = kind == ChangeKind::kRegions ? changed_regions_ : changed_;
  // No mark within reach (a static scene): near nothing, and no sums to take.
  if (cv::countNonZero(marks(grown)) == 0) {
    (*near)(roi).setTo(0);
    return;
  }
  cv::Mat sums;
  cv::integral(marks(grown), sums, CV_32S);
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const int top = std::max(v - radius, grown.y) - grown.y;
    const int bottom = std::min(v + radius + 1, grown.y + grown.height) - grown.y;
    const auto* upper = sums.ptr<std::int32_t>(top);
    const auto* lower = sums.ptr<std::int32_t>(bottom);
    auto* out = near->ptr<std::uint8_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      const int left = std::max(u - radius, grown.x) - grown.x;
      const int right = std::min(u + radius + 1, grown.x + grown.width) - grown.x;
      out[u] = lower[right] - lower[left] - upper[right] + upper[left] > 0 ? 255 : 0;
    }
  }
}

void BackgroundMemory::RememberedDepth(cv::Rect roi, cv::Mat* depth_mm) const {
  HALFDR_CHECK(started() && depth_mm != nullptr);
  roi &= cv::Rect(cv::Point(), size());
  if (depth_mm->size() != size() || depth_mm->type() != CV_16UC1) *depth_mm = cv::Mat::zeros(size(), CV_16UC1);
  depth_mm_(roi).copyTo((*depth_mm)(roi));
  if (past_depth_mm_.empty()) return;
  const std::uint8_t kFromPast = static_cast<std::uint8_t>(MemorySource::kPast);
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* source = source_.ptr<std::uint8_t>(v);
    const auto* past = past_depth_mm_.ptr<std::uint16_t>(v);
    auto* out = depth_mm->ptr<std::uint16_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      if (out[u] == kNoDepth && source[u] == kFromPast) out[u] = past[u];
    }
  }
}

void BackgroundMemory::ForgetDepth(const cv::Mat& where, cv::Rect roi) {
  HALFDR_CHECK(started() && where.size() == size() && where.type() == CV_8UC1);
  roi &= cv::Rect(cv::Point(), size());
  depth_mm_(roi).setTo(0, where(roi));
  if (!past_depth_mm_.empty()) past_depth_mm_(roi).setTo(0, where(roi));
}

double BackgroundMemory::AgeAt(int v, int u, double t_s) const {
  const float seen = time_s_.at<float>(v, u);
  return seen == kNever ? kUnknownAge : std::max(0.0, t_s - (time_base_s_ + seen));
}

}  // namespace halfdr
