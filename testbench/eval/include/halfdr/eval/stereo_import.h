#pragma once

// A two-view stereo benchmark pair with true disparities as a one-sided halfdr dataset
// with truth (docs/method.md#imported-stereo-pairs; docs/your_data.md, "Your own data"):
//
//   center  the right view, with an arm painted in: a given mask, or a synthetic arm
//           (a jointed band from an image border ending in a gripper) drawn from a seed.
//           Inside the arm the color is the arm's, the depth the arm's: a flat arm
//           arm_disparity_margin_px nearer (in disparity) than the nearest background it
//           covers.
//   left    the left view as it is, its depth z = f b / d from its disparity map (unknown
//           disparity: no return), no arm in it.
//   truth   the right view itself as the arm-free center color, its depth from its own
//           disparity map, and the true classes by reprojection into the left view
//           (reprojection.h): a center arm pixel is class a when the left view sees it,
//           class c when the scene hides it there, no_background where its disparity is
//           unknown.
//
// The Middlebury layout: rectified views (a point's column in the right view is its column
// in the left view minus its disparity), 8-bit disparity maps in units of 1 / scale pixel,
// 0 unknown.

#include <cstdint>
#include <filesystem>
#include <string>

namespace halfdr {

struct StereoImportOptions {
  std::filesystem::path left_image;
  std::filesystem::path right_image;
  std::filesystem::path left_disparity;
  std::filesystem::path right_disparity;
  double disparity_scale = 4.0;  // stored value / scale = disparity in pixels
  double focal_px = 1000.0;
  double baseline_mm = 100.0;
  std::filesystem::path arm_mask;  // an 8-bit mask of the right view's size; empty: synthetic
  std::uint64_t seed = 1;          // of the synthetic arm
  double arm_disparity_margin_px = 8.0;
  double truth_tolerance_px = 1.0;  // of the true classes' reprojection
  bool past_image = false;  // also write the arm-free right view as the past image
  std::string name;         // the dataset's scene name; empty: the right image's file name
  std::filesystem::path out;
  bool overwrite = false;
};

struct StereoImportReport {
  int width = 0;
  int height = 0;
  std::int64_t arm_pixels = 0;
  std::int64_t left_sees = 0;      // class a
  std::int64_t hidden = 0;         // class c
  std::int64_t unknown = 0;        // no true disparity
  double arm_disparity_px = 0;
};

// Every input is checked before anything is written. Throws InputError naming the file or
// option, the value and what was expected.
StereoImportReport ImportStereoPair(const StereoImportOptions& options);

}  // namespace halfdr
