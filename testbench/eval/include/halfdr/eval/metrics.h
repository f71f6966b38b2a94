#pragma once

// The figures of the evaluation (docs/method.md#metrics), per frame and accumulated over a
// sequence.
//
// A pixel the pipeline recovered from side camera K is correct when the point it implies
// (the center ray at the recovered depth) is within half a pixel of K's disparity of X_gt,
// the background the center ray truly meets, and K sees X_gt (the truth class says so).
// Over the arm pixels that have a background:
//   precision          correct recovered / recovered
//   recall             correct recovered / pixels of class a, b or both
//   class_c_detection  class c pixels filled (memory or past image) / class c pixels
// These need the true classes; without them they are absent, with the reason.
// The color error of a cover image is measured against the arm-free center view inside
// the true arm area (without true classes: every pixel of the true center arm mask):
// PSNR (peak 255) and mean absolute error in 8-bit levels, per channel. In a scene that
// changed after the past image was taken, the same is measured inside the changed region.

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "halfdr/eval/baselines.h"
#include "halfdr/eval/truth.h"
#include "halfdr/method/half_dr.h"

namespace halfdr {

// Squared and absolute color errors, accumulated.
struct ColorError {
  double squared = 0;   // sum over pixels and channels
  double absolute = 0;  // sum over pixels and channels
  std::int64_t pixels = 0;
  void Add(const cv::Vec3b& a, const cv::Vec3b& b);
  void Add(const ColorError& other);
  double psnr_db() const;  // +inf for no error, NaN for no pixels
  double mae() const;      // NaN for no pixels
};

// The true classes the evaluation counts (OcclusionClass without kNotArm).
inline constexpr std::array<OcclusionClass, 5> kTrueClasses = {OcclusionClass::kLeftOnly, OcclusionClass::kRightOnly,
                                                               OcclusionClass::kBoth, OcclusionClass::kNeither,
                                                               OcclusionClass::kNoBackground};
inline constexpr std::array<CoverClass, 6> kPipelineClasses = {CoverClass::kOwnSide, CoverClass::kLeftFromRight,
                                                               CoverClass::kRightFromLeft, CoverClass::kPast,
                                                               CoverClass::kForeground, CoverClass::kStale};

// How old the content of the filled pixels is (HalfDrResult::age_s), in bins of seconds:
// [0, 0.1), [0.1, 0.5), [0.5, 1), [1, 2), [2, 5), [5, inf), the past image's own pixels
// (unknown age) and pixels nothing was known for (inpainted).
struct AgeHistogram {
  static constexpr std::array<double, 6> kEdges_s = {0.0, 0.1, 0.5, 1.0, 2.0, 5.0};
  std::array<std::int64_t, 8> counts{};
  double finite_sum_s = 0;
  void Add(float age_s);
  void Add(const AgeHistogram& other);
  std::int64_t total() const;
  // {"pixels", "mean_s" (of the known ages), "past_image", "inpainted", "bins": {"0-0.1 s": fraction, ...}}
  nlohmann::json ToJson() const;
};

struct Scores {
  std::int64_t recovered = 0;
  std::int64_t correct = 0;
  std::int64_t recoverable = 0;  // class a, b or both
  std::int64_t class_c = 0;
  std::int64_t class_c_to_past = 0;
  // confusion[pipeline class][true class] pixel counts, indexed by the enums' values.
  std::array<std::array<std::int64_t, 6>, 7> confusion{};
  // The center's arm area against the true (visible) arm: pixels of each and of both; and
  // the arm-model pixels a nearer surface hides in truth, with how many of them the
  // pipeline kept live (CoverClass::kForeground).
  std::int64_t arm_true = 0;
  std::int64_t arm_pipeline = 0;
  std::int64_t arm_both = 0;
  std::int64_t arm_hidden = 0;
  std::int64_t arm_hidden_kept = 0;
  // The side matches the visibility test rejected (HalfDrResult::rejected_behind_px).
  std::int64_t rejected_behind = 0;
  double depth_error_correct_mm = 0;  // sums of |recovered - true| depth
  double depth_error_wrong_mm = 0;
  std::array<ColorError, 4> color;                            // by CoverMethod
  std::array<std::array<ColorError, 6>, 4> color_by_class{};  // [CoverMethod][OcclusionClass]
  // Inside the changed region of the true arm area: the pixels, each method's color
  // error, the pixels the pipeline filled (from the memory or the past image), and those
  // it filled with content from before the pixel last changed (stale).
  std::int64_t changed = 0;
  std::int64_t changed_from_past = 0;
  std::int64_t changed_from_stale = 0;
  // Of those, the pixels no sensor has seen since they last changed: any method that uses
  // only what the sensors saw fills these with stale content (or none).
  std::int64_t changed_unseen = 0;
  AgeHistogram filled_age;  // the pipeline's filled pixels in the true arm area
  // Flicker: the change of the cover from the previous frame, summed over channels, at the
  // pixels of the true and the pipeline's arm area in both frames where the true
  // background did not change (FlickerMeter, evaluation.h).
  double flicker_absolute = 0;
  std::int64_t flicker_pixels = 0;
  std::array<ColorError, 4> color_changed{};  // by CoverMethod
  StageTimes times;
  int frames = 0;
  int frames_with_classes = 0;
  std::string classes_absent;    // why some frame had no true classes (the first reason)
  std::string past_absent;       // why the past-only baseline is missing, when it is
  std::string baselines_absent;  // why the homography and inpainting baselines are missing

  void Add(const Scores& other);
  static double Ratio(std::int64_t part, std::int64_t whole) {
    return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : std::numeric_limits<double>::quiet_NaN();
  }
  // NaN when there is nothing to count (nothing recovered, nothing recoverable, no class-c
  // pixel): undefined, never perfect; the JSON writes it null with the reason.
  double precision() const { return Ratio(correct, recovered); }
  double recall() const { return Ratio(correct, recoverable); }
  double arm_iou() const {
    const std::int64_t either = arm_true + arm_pipeline - arm_both;
    return either > 0 ? static_cast<double>(arm_both) / static_cast<double>(either) : 1.0;
  }
  double class_c_detection() const { return Ratio(class_c_to_past, class_c); }
  // Figures without a value are null, with their reason under "absent" beside them, keyed
  // by their path: kExact for a PSNR without any error.
  nlohmann::json ToJson() const;
};

// The reason of a null PSNR whose cover equals the truth (the PSNR is infinite). Tables
// print it "exact" and any other null "n/a".
inline constexpr const char* kExact = "exact: the cover equals the truth (infinite PSNR)";

// The half-pixel tolerance of a correct match uses the disparity of the camera that
// found it: side_fb_mm_px[K] = f b_K of the left (0) and right (1) camera in mm px.
Scores ScoreFrame(const TruthFrame& truth, const HalfDrResult& result, const Baselines& baselines,
                  const std::array<double, 2>& side_fb_mm_px);

}  // namespace halfdr
