#pragma once

// The background memory (docs/method.md#background-memory): per center pixel, the last
// background seen there, with its depth, its time and where it came from. The center's own
// pixels outside the arm area keep it fresh, and so do the arm pixels the side cameras
// recover; the pixels no side camera sees are filled from it. The past image is only its
// starting state, of unknown age (before the first frame).
//
// Per pixel and frame, an observation of color c and depth z (0: none) against the memory
// (color m, depth z_m, n samples):
//   - agrees (every channel within color_change_levels of m, and the depths within
//     max(depth_floor_mm, depth_ratio z_m) or one of them unknown): m takes the running
//     mean over at most max_samples observations, and the time is the observation's;
//   - disagrees: the background changed, and the observation replaces the memory (n = 1).
//     A side camera's recovered pixel that agrees only renews the time (the memory keeps
//     the center's own color, not an interpolated one); one that disagrees replaces the
//     memory only when the same pixel's recovered observation in the next frame agrees
//     with it: a single wrong match does not overwrite what the center saw. And it
//     replaces it only near where the center has seen the background change.
// The center pixels within edge_px of the arm area are not taken: the arm model's edge and
// a sensor's lateral jitter mix arm and background there.
//
// Memory and time are bounded: a fixed set of images of the center's size, one pass over
// them per frame (16 pixels at a time), and passes over the arm's box.

#include <array>
#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>

namespace halfdr {

struct HiddenArea;

struct BackgroundMemoryParams {
  bool enabled = true;  // off: the past image alone fills what no side camera sees
  // A filled pixel older than this is marked stale in the class map (CoverClass::kStale);
  // 0: never marked. The past image's own pixels are of unknown age, older than any limit.
  double max_age_s = 1.0;
  int edge_px = 2;
  int max_samples = 8;
  double color_change_levels = 16.0;
  double depth_floor_mm = 10.0;
  double depth_ratio = 0.02;
  // Whether a recovered pixel that disagrees with the memory may replace it: after
  // confirm_frames frames in a row of matches that agree with each other. Off, recovered
  // pixels only renew what agrees and fill what the memory does not hold. On by default
  // since the side depths are prepared (side_depth.h): fewer wrong matches persist, and
  // the changed regions come within 1 % of the least stale fraction any method reaches
  // (docs/method.md#background-memory).
  bool replace_from_sides = true;
  int confirm_frames = 2;
  // With replace_from_sides: a recovered pixel may replace what the memory holds only
  // within this many pixels of where the center has seen the background change (0:
  // anywhere). What the memory holds is the center's own view (or a confirmed match): where
  // the scene has not changed around the arm it is right, and a match that disagrees with
  // it is wrong.
  int change_radius_px = 128;
  // Whether a recovered pixel that agrees with the memory shows the memory's color
  // instead of this frame's match (Steady).
  bool steady = true;
};

// Where a memory pixel's content came from.
enum class MemorySource : std::uint8_t { kNone = 0, kPast = 1, kCenter = 2, kLeft = 3, kRight = 4 };

class BackgroundMemory {
 public:
  // The age of the past image's pixels.
  static constexpr double kUnknownAge = std::numeric_limits<double>::infinity();

  explicit BackgroundMemory(BackgroundMemoryParams params = {});

  // Empties the memory and starts it from the past image (CV_8UC3, may be empty: then the
  // memory starts with nothing) and its depth (CV_16UC1 millimetres, 0 = unknown; may be
  // empty: none; see RememberedDepth) for images of `size`.
  void Reset(const cv::Mat& past_bgr, const cv::Mat& past_depth_mm, cv::Size size);
  bool started() const { return !samples_.empty(); }
  // The images' size (empty before Reset).
  cv::Size size() const { return samples_.size(); }
  // The time of the last observation (-inf before any).
  double last_time_s() const { return last_time_s_; }

  // The center view outside its arm area (CV_8UC1 mask, 255 = arm), at time t_s.
  void ObserveCenter(const cv::Mat& color_bgr, const cv::Mat& depth_mm, const cv::Mat& arm_mask, double t_s);
  // The arm pixels the side cameras recovered this frame (hidden.source 1 or 2), inside
  // `roi` (empty: everywhere).
  void ObserveRecovered(const HiddenArea& hidden, double t_s, cv::Rect roi = {});

  // Where a pixel recovered this frame agrees with what the memory holds there (the
  // center's running mean, or the past image), its cover takes the memory's color: the
  // center's own colors, its noise averaged over up to max_samples views, and the same from
  // frame to frame. A match that disagrees (a change, or a wrong match) keeps its own
  // color. Only inside `roi` (empty: everywhere); the recovered pixels all lie in the
  // arm's box. Returns how many pixels took the memory's. Does nothing unless params.steady.
  int Steady(HiddenArea* hidden, cv::Rect roi = {}) const;

  // The memory's content as an 8-bit image inside `roi` (empty: everywhere; outside it
  // the images are left as they were), with `known` 255 where it holds something.
  void Image(cv::Mat* color_bgr, cv::Mat* known, cv::Rect roi = {}) const;
  // The age at t_s of a pixel's content: kUnknownAge for the past image's pixels and
  // where the memory holds nothing.
  double AgeAt(int v, int u, double t_s) const;
  MemorySource SourceAt(int v, int u) const { return static_cast<MemorySource>(source_.at<std::uint8_t>(v, u)); }
  const cv::Mat& depth_mm() const { return depth_mm_; }
  // *depth_mm (CV_16UC1 of the memory's size) inside `roi`: the depth of what the memory
  // holds, the past view's depth where it still holds the past image, 0 where unknown;
  // outside roi it is left as it was. The rules above take the past image's depth as
  // unknown (its age is unknown too): only the visibility test reads it (visibility.h).
  void RememberedDepth(cv::Rect roi, cv::Mat* depth_mm) const;
  // Forgets the depth (its own and the past view's) inside `roi` where `where` (CV_8UC1)
  // is not 0: a sensor has seen the remembered surface gone there.
  void ForgetDepth(const cv::Mat& where, cv::Rect roi);
  // 255 where the center has seen the background change (an observation replaced what the
  // memory held), CV_8UC1.
  const cv::Mat& changed() const { return changed_; }
  // 255 where the center has seen a region change: the observations of one frame that
  // replaced what the memory held, opened by a kChangeRegionPx square (single pixels and
  // thin lines, the sensors' noise along edges, are no region), CV_8UC1.
  const cv::Mat& changed_regions() const { return changed_regions_; }
  static constexpr int kChangeRegionPx = 3;
  // Which marks NearChange looks for.
  enum class ChangeKind { kAny, kRegions };
  // *near (CV_8UC1 of the memory's size) is 255 inside `roi` where a pixel within
  // change_radius_px lies in changed() (kAny) or changed_regions() (kRegions) (everywhere
  // when the radius is 0: no limit), 0 there otherwise; outside roi it is left as it was.
  void NearChange(cv::Rect roi, cv::Mat* near, ChangeKind kind = ChangeKind::kAny) const;

 private:
  BackgroundMemoryParams params_;
  // Pointers to row v of the three planes of the mean.
  std::array<std::uint16_t*, 3> MeanRow(int v);
  std::array<const std::uint16_t*, 3> MeanRow(int v) const;
  // Adds this frame's marks to changed_ and its regions to changed_regions_.
  void AddChanges();

  std::array<cv::Mat, 3> mean16_;  // CV_16UC1 B, G, R planes: the running mean in 1/16 levels
  cv::Mat depth_mm_;  // CV_16UC1, 0 = unknown
  cv::Mat past_depth_mm_;  // CV_16UC1, the past view's depth; empty: none
  cv::Mat time_s_;    // CV_32FC1, seconds after time_base_s_; -inf = the past image or nothing
  cv::Mat samples_;   // CV_8UC1, 0 = nothing held
  cv::Mat source_;    // CV_8UC1, MemorySource
  // The last recovered observation that disagreed with the memory, per pixel.
  cv::Mat pending_color_;     // CV_8UC3
  cv::Mat pending_depth_mm_;  // CV_16UC1, 0 = none pending
  cv::Mat pending_call_;      // CV_32SC1, the ObserveRecovered call that left it
  cv::Mat pending_count_;     // CV_8UC1, how many frames in a row it has matched alike
  cv::Mat changed_;           // CV_8UC1, 255 where the center saw the background change
  cv::Mat changed_regions_;   // CV_8UC1, 255 where it saw a region change
  cv::Mat frame_marks_;       // CV_8UC1, this frame's changes (a buffer)
  cv::Mat near_change_;       // CV_8UC1, NearChange of the arm's box (a buffer)
  cv::Mat excluded_;          // CV_8UC1, the arm area grown by edge_px (a buffer)
  cv::Rect excluded_box_;     // where excluded_ was last set
  int recovered_calls_ = 0;
  double time_base_s_ = 0;
  double last_time_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace halfdr
