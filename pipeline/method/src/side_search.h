#pragma once

// The hidden-area search's pieces shared by the search on the images as they are
// (hidden_area.cpp) and the search in rectified pairs (rectified_search.cpp). Private to
// the pipeline.

#include <vector>

#include <opencv2/core.hpp>

#include "halfdr/method/hidden_area.h"

namespace halfdr {

// The center camera's arm in the grid searched: the images as they are, or rectified.
struct CenterGrid {
  cv::Mat mask;               // CV_8UC1
  cv::Mat arm_depth_m;        // CV_32FC1; may be empty
  cv::Mat measured_depth_mm;  // CV_16UC1; may be empty
};

// A row's arm pixels: their span, and the nearest arm depth among them (0 when some arm
// pixel has no depth: then nothing limits the disparity).
struct RowArm {
  int first = 0;
  int last = -1;
  double nearest_arm_mm = 0;
  bool unknown_arm_depth = false;
};

// The arm's span per row of the grid; all its arm pixels lie in `region` (empty: anywhere).
std::vector<RowArm> RowArms(const CenterGrid& grid, const cv::Rect& region = {});

// One side camera's matches for every arm pixel of a grid (rows are written over the
// row's arm span only).
struct SideMatches {
  cv::Mat disparity;  // CV_32FC1, px; 0 = none
  cv::Mat match_u;    // CV_32FC1
  cv::Mat color;      // CV_8UC3
};

// Searches one side camera's rows for the grid's arm pixels (eqs. 2-6, in the mode
// params names); sign +1 for the left camera, -1 for the right.
void MatchSide(const CenterGrid& grid, const std::vector<RowArm>& rows, const SideImages& images, double focal_px,
               int sign, const HiddenAreaParams& params, SideMatches* out);

// One side's matches in the center's own pixels, ready for the halves.
struct SideCover {
  bool present = false;
  SideMatches matches;  // disparity > 0 where found
  cv::Mat depth_m;      // CV_32FC1; empty: depth = fb_m_px / disparity
  double fb_m_px = 0;
};

// A side camera searched in its rectified pair with the center, and what it found taken
// back to the center's own pixels (rectified_search.cpp).
void MatchRectified(const HiddenAreaInput& input, const SideImages& images, const SideRectification& pair, int sign,
                    const HiddenAreaParams& params, SideCover* out);

}  // namespace halfdr
