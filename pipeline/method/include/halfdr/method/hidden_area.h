#pragma once

// Hidden-area estimation (the paper's section III-B, eqs. 2-6; docs/method.md#hidden-area): for every center arm pixel, the background the arm hides, found in the
// left or right camera's row, or marked dead.
//
// The search runs on a parallel-view pair (rig.h; other rigs through rectification.h): a center pixel (u_C, v) and its background point
// at depth z appear in the left camera at (u_C + f b_L / z, v) and in the right camera at
// (u_C - f b_R / z, v). Rules kept in both modes (docs/method.md#search-rules): only surfaces farther than
// the arm (disparity below the arm's) and nearer than the far limit; side pixels without
// depth or inside that camera's own arm mask are skipped; when several fit, the nearest
// surface behind the arm wins. Each row's arm run is split in halves: the left half is
// searched in the left camera, the right half in the right camera; what is dead is
// searched again in the opposite camera; what is still dead is left to the past image.
//
// Modes:
//   kPaper         the equations as written, in pixels of disparity so that one threshold
//                  fits every rig and depth: J(i) = |f b / z_i - (i - u_C)| over the row
//                  (eq. 4/5 divided by the depth a pixel of disparity spans), d = the best
//                  i, dead unless e = J(d) <= max_e_px and e' = max(J(d-1) - J(d),
//                  J(d+1) - J(d)) < max_e_prime_px (eq. 6); the color and the depth of the
//                  side pixel d (the side camera's own point).
//   kZeroCrossing  the same condition, one row pass per side camera: each pair of
//                  neighbouring side pixels on one surface (their disparities differ by at
//                  most max_step_px) is warped into the center row, and every center arm
//                  pixel between them is a zero crossing of g(i) = f b / z_i - (i - u_C),
//                  found with sub-pixel disparity and colors interpolated between the two
//                  side pixels. The cost is one pass over the side row instead of a search
//                  per arm pixel.

#include <array>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "halfdr/common/enum_names.h"
#include "halfdr/geometry/rectification.h"

namespace halfdr {

enum class HiddenAreaMode { kPaper, kZeroCrossing };
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<HiddenAreaMode>, 2> kHiddenAreaModeNames{{
    {HiddenAreaMode::kPaper, "paper"},
    {HiddenAreaMode::kZeroCrossing, "zero-crossing"},
}};
const char* ToString(HiddenAreaMode mode);
// "paper" or "zero-crossing"; throws InputError naming the value otherwise.
HiddenAreaMode ParseHiddenAreaMode(const std::string& name);

// Every parameter is set from the command line and the parameters file by name
// (params.h), which also holds their accepted ranges.
struct HiddenAreaParams {
  HiddenAreaMode mode = HiddenAreaMode::kZeroCrossing;
  // The far limit: surfaces farther than this are not searched; 0 = none (a sensor's
  // range already shows as pixels without depth).
  double max_depth_m = 0.0;
  // kPaper: bounds on e and e' in pixels of disparity. J(i) is how far from u_C the side
  // pixel i lands in the center row, so e <= 0.5 takes the side pixel that lands nearest;
  // the default adds 0.05 for depth images in whole millimetres (a disparity from a rounded
  // depth is off by up to f b / (2 z^2), 0.03 px at 1.3 m on the paper rig).
  // e' bounds the rise of J beside the minimum: about 1 on a surface, the size of the
  // disparity jump at a depth edge. On the paper rig (f = 570 px, b = 0.2 m) one pixel of
  // disparity is z^2 / (f b) = 15 mm of depth at 1.3 m, so 3.5 px is about 52 mm there.
  double max_e_px = 0.55;
  double max_e_prime_px = 3.5;
  // kPaper, the paper's own form: J in millimetres of depth (eq. 4/5 as printed) against
  // these thresholds, used instead of the pixel ones when max_e_mm > 0. The paper's values
  // (20 mm, 60 mm) fit its rig and working depth only; one pixel of disparity is
  // z^2 / (f b) of depth, so a millimetre threshold is strict far away and lax up close.
  double max_e_mm = 0.0;
  double max_e_prime_mm = 60.0;
  // kZeroCrossing: neighbouring side pixels further apart in disparity are a depth edge.
  double max_step_px = 1.0;
  // kZeroCrossing: a surface's last side pixel before a depth edge or a hole also covers
  // the center pixels within this many pixels of where it lands (no pair brackets them).
  double edge_reach_px = 0.25;
  // The side depths made ready for the search (side_depth.h): smoothed on their
  // surfaces (the bilateral filter's range sigma in multiples of the depth's measured
  // noise), gaps between two
  // ends on one surface up to close_gap_px long closed, and gaps between the camera's
  // arm and a surface up to shadow_fill_px long filled; 0 turns each off.
  double smooth_depth = 5.0;
  int close_gap_px = 8;
  int shadow_fill_px = 16;
};

// Where a center arm pixel's cover comes from: the classes of the paper's Fig. 11(b).
enum class CoverClass : std::uint8_t {
  kNotArm = 0,
  kOwnSide = 1,        // green: found by its own half's camera
  kLeftFromRight = 2,  // red: a left-half pixel found by the right camera
  kRightFromLeft = 3,  // blue: a right-half pixel found by the left camera
  kPast = 4,           // yellow: deficient, filled from the background memory (or the past image)
  // magenta: the arm model covers the pixel, but the center's depth shows a surface in
  // front of the arm; the live pixel is kept (half_dr.h, foreground_margin_mm).
  kForeground = 5,
  // orange: deficient, filled from the memory with content older than its limit
  // (background_memory.h, max_age_s); otherwise as kPast.
  kStale = 6,
};
// kPast or kStale: filled from what was seen before, not recovered this frame.
inline bool IsFilled(CoverClass c) { return c == CoverClass::kPast || c == CoverClass::kStale; }
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<CoverClass>, 7> kCoverClassNames{{
    {CoverClass::kNotArm, "not_arm"},
    {CoverClass::kOwnSide, "green_own_side"},
    {CoverClass::kLeftFromRight, "red_left_half_from_right"},
    {CoverClass::kRightFromLeft, "blue_right_half_from_left"},
    {CoverClass::kPast, "yellow_past_image"},
    {CoverClass::kForeground, "magenta_foreground_kept"},
    {CoverClass::kStale, "orange_stale_memory"},
}};
const char* ToString(CoverClass c);

// One side camera's images; empty images mean the camera is missing.
struct SideImages {
  cv::Mat color_bgr;  // CV_8UC3
  cv::Mat depth_mm;   // CV_16UC1
  cv::Mat arm_mask;   // CV_8UC1
  double baseline_m = 0.2;  // distance from the center camera along the rows
  bool present() const { return !color_bgr.empty(); }
};

struct HiddenAreaInput {
  cv::Mat center_arm_mask;     // CV_8UC1
  cv::Mat center_arm_depth_m;  // CV_32FC1, 0 outside the arm; may be empty
  cv::Mat center_depth_mm;     // CV_16UC1, the center view; stands in for the arm's depth
                               // where center_arm_depth_m has none (given masks); may be empty
  // The box that holds every arm pixel of center_arm_mask (ArmArea::box); found from the
  // mask when empty. The work is done in its rows and columns only.
  cv::Rect center_arm_box;
  double focal_px = 570.0;     // fx of the rig (the same for all three cameras)
  SideImages left;
  SideImages right;
  // A rig served rectified (rectification.h): each side is searched in its rectified
  // pair and what is found is taken back to the center's pixels; focal_px and the
  // baselines then come from the pairs, and the side images keep their cameras' sizes.
  // Null, or a plan served as it is, searches the images as they are.
  const RigRectification* rectification = nullptr;
};

// Per center pixel. Pixels that are not arm pixels are left zero.
//
// The images are reused from call to call when they have the size: only `box` (the last
// call's) and the new arm box are cleared, so that the time follows the arm's size, not
// the image's. Whoever writes into them outside `box` must clear `box` (an empty box with
// images: everything is cleared).
struct HiddenArea {
  cv::Mat cover_class;  // CV_8UC1, CoverClass (kPast for arm pixels nobody found)
  cv::Mat cover_bgr;    // CV_8UC3, the recovered background color (0 where not found)
  cv::Mat source;       // CV_8UC1, 1 left camera, 2 right camera, 0 none
  cv::Mat match_u;      // CV_32FC1, the side column of the match (sub-pixel in kZeroCrossing)
  cv::Mat depth_m;      // CV_32FC1, the recovered depth b f / disparity, 0 where not found
  cv::Rect box;         // every image is zero outside it
};

// Throws InputError when the images do not fit together (sizes, types).
void EstimateHiddenArea(const HiddenAreaInput& input, const HiddenAreaParams& params, HiddenArea* out);

}  // namespace halfdr
