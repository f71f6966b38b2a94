#pragma once

// The earlier methods the pipeline's cover image is compared with (docs/method.md#baselines),
// each a cover image inside the center arm area.

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "halfdr/common/enum_names.h"
#include "halfdr/eval/truth.h"
#include "halfdr/input/frame_source.h"

namespace halfdr {

// The methods whose cover images are compared.
enum class CoverMethod { kPipeline, kPastOnly, kHomography, kInpaint };
inline constexpr std::array<CoverMethod, 4> kCoverMethods = {CoverMethod::kPipeline, CoverMethod::kPastOnly,
                                                             CoverMethod::kHomography, CoverMethod::kInpaint};
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<CoverMethod>, 4> kCoverMethodNames{{
    {CoverMethod::kPipeline, "pipeline"},
    {CoverMethod::kPastOnly, "past_only"},
    {CoverMethod::kHomography, "homography"},
    {CoverMethod::kInpaint, "inpaint"},
}};
const char* ToString(CoverMethod method);

struct Baselines {
  cv::Mat past_only;   // the past image; empty when there is none
  cv::Mat homography;  // the side views warped into the center by a homography each (feature matches),
                       // averaged; black where none lands
  cv::Mat inpaint;     // OpenCV's inpainting (Telea) of the arm area in the center image
  // Why the homography and inpainting covers are empty, when they were not computed.
  std::string not_computed;
};

// The baselines for a frame: the center arm area is truth.arm_mask.center(); the side
// views (those present) with their true arm masks (none known: the whole view is usable).
Baselines ComputeBaselines(const Triplet& frame, const TruthFrame& truth, const cv::Mat& past_bgr);

}  // namespace halfdr
