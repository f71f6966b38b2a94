#pragma once

// Validation of the half-DR pipeline against the simulator's ground truth
// (docs/method.md#metrics), per frame and accumulated over a sequence.
//
// A pixel the pipeline recovered from camera K is correct when the point it implies (the
// center ray at the recovered depth) is within half a pixel of disparity of X_gt, the
// first hit of the center ray in the arm-free scene, and camera K sees X_gt (the truth
// class says so). Over the arm pixels that have a background:
//   precision          correct recovered / recovered
//   recall             correct recovered / pixels of class a, b or both
//   class_c_detection  class c pixels sent to the past image / class c pixels
// The color error of a cover image is measured against the arm-free center render inside
// the arm area: PSNR (peak 255) and mean absolute error in 8-bit levels, per channel.
// In a scene that changed after the past image was taken, the same is measured inside the
// changed region, where the past image is stale: the pipeline's past fill and the
// past-only baseline are scored against what is there now.

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "halfdr/method/half_dr.h"
#include "halfdr/sim/render/simulator.h"

namespace halfdr::sim {

// Squared and absolute color errors, accumulated.
struct ColorError {
  double squared = 0;   // sum over pixels and channels
  double absolute = 0;  // sum over pixels and channels
  std::int64_t pixels = 0;
  void Add(const cv::Vec3b& a, const cv::Vec3b& b);
  void Add(const ColorError& other);
  double psnr_db() const;  // +inf for no error, NaN for no pixels
  double mae() const;
};

// The true classes the evaluation counts (OcclusionClass without kNotArm).
inline constexpr std::array<OcclusionClass, 5> kTrueClasses = {OcclusionClass::kLeftOnly, OcclusionClass::kRightOnly,
                                                               OcclusionClass::kBoth, OcclusionClass::kNeither,
                                                               OcclusionClass::kNoBackground};
inline constexpr std::array<CoverClass, 4> kPipelineClasses = {CoverClass::kOwnSide, CoverClass::kLeftFromRight,
                                                               CoverClass::kRightFromLeft, CoverClass::kPast};

// The methods whose cover images are compared.
enum class CoverMethod { kPipeline, kPastOnly, kHomography, kInpaint };
inline constexpr std::array<CoverMethod, 4> kCoverMethods = {CoverMethod::kPipeline, CoverMethod::kPastOnly,
                                                             CoverMethod::kHomography, CoverMethod::kInpaint};
const char* ToString(CoverMethod method);

struct Scores {
  std::int64_t recovered = 0;
  std::int64_t correct = 0;
  std::int64_t recoverable = 0;  // class a, b or both
  std::int64_t class_c = 0;
  std::int64_t class_c_to_past = 0;
  // confusion[pipeline class][true class] pixel counts, indexed by the enums' values.
  std::array<std::array<std::int64_t, 6>, 5> confusion{};
  double depth_error_correct_mm = 0;  // sums of |recovered - true| depth
  double depth_error_wrong_mm = 0;
  std::array<ColorError, 4> color;                  // by CoverMethod, all arm pixels with a background
  std::array<std::array<ColorError, 6>, 4> color_by_class{};  // [CoverMethod][OcclusionClass]
  // Inside the changed region (SimulatedFrame::changed) of the true arm area: the pixels,
  // each method's color error, and the pixels the pipeline filled from the past image.
  std::int64_t changed = 0;
  std::int64_t changed_from_past = 0;
  std::array<ColorError, 4> color_changed{};  // by CoverMethod
  StageTimes times;
  int frames = 0;

  void Add(const Scores& other);
  double precision() const { return recovered > 0 ? static_cast<double>(correct) / static_cast<double>(recovered) : 0; }
  double recall() const { return recoverable > 0 ? static_cast<double>(correct) / static_cast<double>(recoverable) : 0; }
  double class_c_detection() const {
    return class_c > 0 ? static_cast<double>(class_c_to_past) / static_cast<double>(class_c) : 1.0;
  }
  nlohmann::json ToJson() const;
};

// The baselines' cover images for a frame, each inside the center arm area.
struct Baselines {
  cv::Mat past_only;   // the past image
  cv::Mat homography;  // the side views warped into the center by a homography each (feature matches), averaged
  cv::Mat inpaint;     // OpenCV's inpainting (Telea) of the arm area in the center image
};
Baselines ComputeBaselines(const SimulatedFrame& frame, const cv::Mat& arm_mask, const cv::Mat& past_bgr);

// Scores one frame: the pipeline's result against the simulated frame's truth.
Scores ScoreFrame(const SimulatedFrame& truth, const HalfDrResult& result, const Baselines& baselines,
                  double focal_px, double baseline_m);

}  // namespace halfdr::sim
