#pragma once

// Pictures for people from halfdr's data images: depth, labels, cover classes, true
// classes, the fill's age and a cover's error, each with its key (a legend of the
// palette's swatches, or a color bar with its scale) drawn beside it. `halfdr view`, the
// eval report and the README's figures are made with these (docs/method.md, "Pictures").

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "halfdr/display/palette.h"

namespace halfdr {

// What a map's colors mean: swatches (a legend), a color bar, or both.
struct ColorKey {
  std::string title;              // above the key: "depth (mm)"
  std::vector<Swatch> swatches;   // a legend; below the bar when there is one
  int colormap = -1;              // cv::COLORMAP_*; -1: no bar
  double lo = 0;                  // the bar's bottom and top values
  double hi = 1;
  std::string hi_note;            // after the top value: "and more"
};

struct ColoredMap {
  cv::Mat bgr;  // CV_8UC3, the size of the input
  ColorKey key;
};

// 16-bit depth in millimetres (0 = no return, black) in the turbo color map from lo_mm to
// hi_mm; lo_mm >= hi_mm: the range of the image's depths, widened to round values.
ColoredMap ColorizeDepth(const cv::Mat& depth_mm, double lo_mm = 0, double hi_mm = 0);

// 16-bit labels (0 nothing, black): a fixed color per value; the legend names the values
// present (from `names` where known; at most 12 lines).
ColoredMap ColorizeLabels(const cv::Mat& label, const std::map<std::uint16_t, std::string>& names = {});

// 8-bit cover-class codes (CoverClass) or true-class codes (OcclusionClass) in the
// palette's colors, over `background_bgr` dimmed to a third (empty: black).
ColoredMap ColorizeCoverClasses(const cv::Mat& codes, const cv::Mat& background_bgr = {});
ColoredMap ColorizeTruthClasses(const cv::Mat& codes, const cv::Mat& background_bgr = {});

// The age of every filled pixel's content in seconds (HalfDrResult::age_s: negative where
// nothing was filled, black; +infinity for the past image's own pixels, drawn as the
// oldest) in the viridis color map from 0 to full_scale_s and older.
ColoredMap ColorizeAge(const cv::Mat& age_s, double full_scale_s = 5.0);
// `run`'s 16-bit age image (0 nothing filled, 1 + milliseconds, 65535 the past image or
// older than 65.5 s) as seconds in the form above.
cv::Mat AgeSecondsFromImage(const cv::Mat& age_image);

// |a - b| averaged over the channels, inside the mask (empty: everywhere; black outside), in
// the inferno color map from 0 to full_scale levels and more.
ColoredMap ColorizeError(const cv::Mat& a_bgr, const cv::Mat& b_bgr, const cv::Mat& mask = {}, double full_scale = 64);

// The map with its key drawn in a white strip on its right.
cv::Mat WithKey(const ColoredMap& map);

// Pictures side by side on a white sheet, each with its caption above it.
cv::Mat SideBySide(const std::vector<std::pair<std::string, cv::Mat>>& pictures);

}  // namespace halfdr
