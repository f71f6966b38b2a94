#include "halfdr/method/hidden_area.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <array>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "halfdr/geometry/camera.h"
#include "halfdr/common/error.h"
#include "halfdr/common/rounding.h"
#include "halfdr/method/side_depth.h"
#include "landing_scan.h"
#include "side_search.h"

namespace halfdr {

namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

// One side camera's best match for every center pixel of a row.
struct RowMatches {
  std::vector<float> disparity;  // px; 0 = none
  std::vector<float> match_u;
  std::vector<cv::Vec3b> color;
  std::vector<float> landing;  // the paper mode's (landing_scan.h)
  void Reset(int width, int first, int last) {
    disparity.resize(static_cast<std::size_t>(width));
    match_u.resize(static_cast<std::size_t>(width));
    color.resize(static_cast<std::size_t>(width));
    std::fill(disparity.begin() + first, disparity.begin() + last + 1, 0.0f);
  }
};

// What a row needs of one side camera. sign: +1 for the left camera (u_side = u_C + D),
// -1 for the right (u_side = u_C - D).
struct SideRow {
  const cv::Vec3b* color = nullptr;
  const std::uint16_t* depth_mm = nullptr;
  const std::uint8_t* arm = nullptr;
  double fb_mm_px = 0;  // f b in millimetre-pixels: disparity = fb / z_mm
  int sign = 1;
  bool Valid(int i) const { return depth_mm[i] != kNoDepth && arm[i] == 0; }
};

// The rows of the center arm: its mask, and the arm's disparity per pixel for the side
// camera's baseline (the background must have less).
struct CenterArm {
  const std::uint8_t* mask = nullptr;
  const float* arm_depth_m = nullptr;
  const std::uint16_t* measured_depth_mm = nullptr;  // may be null
  double ArmDepthMm(int u) const {
    if (arm_depth_m != nullptr && arm_depth_m[u] > 0) return 1e3 * arm_depth_m[u];
    if (measured_depth_mm != nullptr && measured_depth_mm[u] != kNoDepth) return measured_depth_mm[u];
    return 0.0;  // unknown: no limit
  }
};

// 1 / z for every depth in millimetres: disparities are f b / z for every side pixel of
// every searched row, and a table read is cheaper than a division.
const std::vector<float>& InverseDepthTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536, 0.0f);
    for (std::size_t z = 1; z < t.size(); ++z) t[z] = 1.0f / static_cast<float>(z);
    return t;
  }();
  return table;
}

// The span of a row's arm pixels, and the largest disparity of the arm in it (for the
// side camera's baseline): side pixels farther out cannot land on the arm.
struct ArmSpan {
  int first = 0;
  int last = -1;
  double max_disparity = 0;
};

// The disparity of the far limit (0 for none): matches must have more.
double FarDisparity(const SideRow& side, const HiddenAreaParams& params) {
  return params.max_depth_m > 0 ? side.fb_mm_px / (1e3 * params.max_depth_m) : 0.0;
}

// Whether side pixels i and i + 1 (disparities d0, d1) lie on one surface: their step is
// within max_step_px, or it is one of a steep plane's equal steps. On a plane the disparity
// is linear along a rectified row, so a plane seen at a grazing angle steps by the same
// amount from pixel to pixel, while a depth edge is one step between two surfaces' own
// (docs/method.md#zero-crossing-mode): a larger step is a surface where the step before
// or after it equals it within a quarter of max_step_px.
bool OneSurface(const SideRow& side, int width, int i, double d0, double d1, double max_step_px) {
  const double step = d1 - d0;
  if (std::abs(step) <= max_step_px) return true;
  const std::vector<float>& inverse = InverseDepthTable();
  const float fb = static_cast<float>(side.fb_mm_px);  // as the search's own disparities
  const double agree = 0.25 * max_step_px;
  const auto disparity = [&](int k) -> double { return fb * inverse[side.depth_mm[k]]; };
  return (i > 0 && side.Valid(i - 1) && std::abs(d0 - disparity(i - 1) - step) <= agree) ||
         (i + 2 < width && side.Valid(i + 2) && std::abs(disparity(i + 2) - d1 - step) <= agree);
}

void ZeroCrossingRow(const CenterArm& center, const SideRow& side, int width, const HiddenAreaParams& params,
                     const ArmSpan& span, RowMatches* out) {
  const double far_disparity = FarDisparity(side, params);
  const std::vector<float>& inverse = InverseDepthTable();
  // Left camera: u_C = i - D, so i runs from the span's first pixel to its last plus the
  // largest disparity; right camera: u_C = i + D, the mirror.
  const int reach = static_cast<int>(std::ceil(span.max_disparity)) + 1;
  const int i_first = std::max(0, side.sign > 0 ? span.first : span.first - reach);
  const int i_end = std::min(width - 1, side.sign > 0 ? span.last + reach : span.last);
  const float fb = static_cast<float>(side.fb_mm_px);
  // A match for center pixel u at disparity d, unless the arm or a nearer fit rules it out.
  const auto offer = [&](int u, double d, double match, const cv::Vec3b& color) {
    if (center.mask[u] == 0) return;
    const double arm_mm = center.ArmDepthMm(u);
    if (arm_mm > 0 && d >= side.fb_mm_px / arm_mm) return;  // not behind the arm
    if (d <= far_disparity) return;
    if (d <= out->disparity[u]) return;  // a nearer surface already fits
    out->disparity[u] = static_cast<float>(d);
    out->match_u[u] = static_cast<float>(match);
    out->color[u] = color;
  };
  // The center pixels within `reach` of where side pixel i lands, which a surface's last
  // pixel before a depth edge or a hole takes (no pair brackets them).
  const auto offer_end = [&](int i, double d) {
    const double c = i - side.sign * d;
    const int first = std::max(span.first, CeilToInt(c - params.edge_reach_px));
    const int last = std::min(span.last, FloorToInt(c + params.edge_reach_px));
    for (int u = first; u <= last; ++u) offer(u, d, i, side.color[i]);
  };
  bool previous_pair = false;  // whether (i - 1, i) was one surface
  for (int i = i_first; i <= i_end; ++i) {
    if (!side.Valid(i)) {
      previous_pair = false;
      continue;
    }
    const double d0 = fb * inverse[side.depth_mm[i]];
    const double d1 = i < i_end ? fb * inverse[side.depth_mm[i + 1]] : 0.0;
    const bool pair = i < i_end && side.Valid(i + 1) && OneSurface(side, width, i, d0, d1, params.max_step_px);
    if (params.edge_reach_px > 0 && (!pair || !previous_pair)) offer_end(i, d0);
    previous_pair = pair;
    if (!pair) continue;  // a depth edge, not one surface
    // Where the two side pixels land in the center row.
    const double c0 = i - side.sign * d0;
    const double c1 = i + 1 - side.sign * d1;
    const int first = std::max(span.first, CeilToInt(std::min(c0, c1)));
    const int last = std::min(span.last, FloorToInt(std::max(c0, c1)));
    for (int u = first; u <= last; ++u) {
      const double t = c1 == c0 ? 0.0 : (u - c0) / (c1 - c0);
      const cv::Vec3b& a = side.color[i];
      const cv::Vec3b& b = side.color[i + 1];
      const float tf = static_cast<float>(t);
      offer(u, d0 + t * (d1 - d0), i + t,
            cv::Vec3b(static_cast<std::uint8_t>(a[0] + tf * (b[0] - a[0]) + 0.5f),
                      static_cast<std::uint8_t>(a[1] + tf * (b[1] - a[1]) + 0.5f),
                      static_cast<std::uint8_t>(a[2] + tf * (b[2] - a[2]) + 0.5f)));
    }
  }
}

void PaperRow(const CenterArm& center, const SideRow& side, int width, const HiddenAreaParams& params,
              FirstLandingFn first_landing, RowMatches* out) {
  const double far_disparity = FarDisparity(side, params);
  const std::vector<float>& inverse = InverseDepthTable();
  const float fb = static_cast<float>(side.fb_mm_px);
  const bool in_mm = params.max_e_mm > 0;
  const double max_e = in_mm ? params.max_e_mm : params.max_e_px;
  const double max_e_prime = in_mm ? params.max_e_prime_mm : params.max_e_prime_px;
  // In pixels, where each side pixel lands in the center row (landing_scan.h), in the order
  // the search visits them: k = w - 1 - i on the left (i falls as delta does), k = i on the right.
  std::vector<float>& landing = out->landing;
  if (!in_mm) {
    landing.assign(static_cast<std::size_t>(width + kLandingPad), kNoLanding);
    for (int i = 0; i < width; ++i) {
      if (!side.Valid(i)) continue;
      const double d = fb * inverse[side.depth_mm[i]];
      landing[static_cast<std::size_t>(side.sign > 0 ? width - 1 - i : i)] = static_cast<float>(i - side.sign * d);
    }
  }
  // The search judges each candidate by its exact J below; the scan, in floats, only skips
  // those far from fitting (a float's rounding here is below 1e-4 px).
  const float scan_bound = static_cast<float>(max_e + 1e-3);
  for (int u = 0; u < width; ++u) {
    if (center.mask[u] == 0) continue;
    const double arm_mm = center.ArmDepthMm(u);
    const double arm_disparity = arm_mm > 0 ? side.fb_mm_px / arm_mm : width;
    // Candidate disparities strictly between the far limit and the arm.
    const int lo = FloorToInt(far_disparity) + 1;
    const int hi = CeilToInt(arm_disparity) - 1;
    const auto J = [&](int delta) -> double {
      const int i = u + side.sign * delta;
      if (delta < lo || delta > hi || i < 0 || i >= width || !side.Valid(i)) return kInfinity;
      if (in_mm) return std::abs(side.depth_mm[i] - side.fb_mm_px / delta);  // eq. 4 / eq. 5, mm
      return std::abs(static_cast<double>(fb * inverse[side.depth_mm[i]]) - delta);  // the same in px of disparity
    };
    // The nearest surface that fits: scanning from the arm's disparity down, the first J
    // below the threshold, then down to the local minimum of J on that surface (its
    // neighbours fit too, a pixel of disparity off). None fits: the pixel is dead.
    int best = -1;
    if (in_mm) {
      for (int delta = hi; delta >= lo && best < 0; --delta) {
        if (J(delta) <= max_e) best = delta;
      }
    } else if (hi >= lo) {
      const auto k_of = [&](int i) { return side.sign > 0 ? width - 1 - i : i; };
      const int k_end = std::min(width - 1, k_of(u + side.sign * lo));
      for (int k = std::max(0, k_of(u + side.sign * hi)); k <= k_end; ++k) {
        k = first_landing(landing.data(), k, k_end, static_cast<float>(u), scan_bound);
        if (k < 0) break;
        const int delta = side.sign * (k_of(k) - u);  // k_of is its own inverse
        if (J(delta) <= max_e) {
          best = delta;
          break;
        }
      }
    }
    if (best < 0) continue;
    double best_j = J(best);
    while (best - 1 >= lo && J(best - 1) < best_j) best_j = J(--best);
    // Eq. 6: how sharply J rises around the minimum, from the measured neighbours.
    const double before = J(best - 1);
    const double after = J(best + 1);
    double e_prime = -kInfinity;
    if (std::isfinite(before)) e_prime = std::max(e_prime, before - best_j);
    if (std::isfinite(after)) e_prime = std::max(e_prime, after - best_j);
    if (!(std::isfinite(e_prime) && e_prime < max_e_prime)) continue;
    const int i = u + side.sign * best;
    // The background point is the side pixel's own: its measured depth, not the whole-pixel
    // candidate's (they differ by up to e, which may be more than half a pixel).
    out->disparity[u] = fb * inverse[side.depth_mm[i]];
    out->match_u[u] = static_cast<float>(i);
    out->color[u] = side.color[i];
  }
}

void CheckSide(const SideImages& side, const char* name, const cv::Size& size, bool rectified, ProblemList* problems) {
  if (!side.present()) return;
  const std::string prefix = std::string(name) + " camera: ";
  if (side.color_bgr.type() != CV_8UC3) problems->Add(prefix + "color image should be 8-bit BGR (CV_8UC3)");
  if (side.depth_mm.type() != CV_16UC1) problems->Add(prefix + "depth image should be 16-bit millimetres (CV_16UC1)");
  if (!side.arm_mask.empty() && side.arm_mask.type() != CV_8UC1) {
    problems->Add(prefix + "arm mask should be 8-bit (CV_8UC1)");
  }
  for (const cv::Mat* image : {&side.color_bgr, &side.depth_mm, &side.arm_mask}) {
    if (!image->empty() && image->size() != (rectified ? side.color_bgr.size() : size)) {
      problems->Add(prefix + "image of " + std::to_string(image->cols) + "x" + std::to_string(image->rows) +
                    " pixels; the " + (rectified ? std::string("color image's") : std::string("center camera's")) + " are " +
                    std::to_string(rectified ? side.color_bgr.cols : size.width) + "x" +
                    std::to_string(rectified ? side.color_bgr.rows : size.height));
    }
  }
  if (!(side.baseline_m > 0)) problems->Add(prefix + "baseline (" + FormatNumber(side.baseline_m) + " m) should be positive");
}

CenterArm GridRow(const CenterGrid& grid, int v) {
  CenterArm row;
  row.mask = grid.mask.ptr<std::uint8_t>(v);
  row.arm_depth_m = grid.arm_depth_m.empty() ? nullptr : grid.arm_depth_m.ptr<float>(v);
  row.measured_depth_mm = grid.measured_depth_mm.empty() ? nullptr : grid.measured_depth_mm.ptr<std::uint16_t>(v);
  return row;
}

}  // namespace

std::vector<RowArm> RowArms(const CenterGrid& grid, const cv::Rect& region) {
  std::vector<RowArm> rows(static_cast<std::size_t>(grid.mask.rows));
  const int w = grid.mask.cols;
  const cv::Rect r = region.empty() ? cv::Rect(0, 0, w, grid.mask.rows) : region & cv::Rect(0, 0, w, grid.mask.rows);
  for (int v = r.y; v < r.y + r.height; ++v) {
    const CenterArm center = GridRow(grid, v);
    RowArm& row = rows[static_cast<std::size_t>(v)];
    row.first = w;
    for (int u = r.x; u < r.x + r.width; ++u) {
      if (center.mask[u] == 0) continue;
      row.first = std::min(row.first, u);
      row.last = u;
      const double arm_mm = center.ArmDepthMm(u);
      if (arm_mm <= 0) {
        row.unknown_arm_depth = true;
      } else if (row.nearest_arm_mm == 0 || arm_mm < row.nearest_arm_mm) {
        row.nearest_arm_mm = arm_mm;
      }
    }
  }
  return rows;
}

void MatchSide(const CenterGrid& grid, const std::vector<RowArm>& rows, const SideImages& images, double focal_px,
               int sign, const HiddenAreaParams& params, SideMatches* out) {
  const int w = grid.mask.cols;
  out->disparity.create(grid.mask.size(), CV_32FC1);
  out->match_u.create(grid.mask.size(), CV_32FC1);
  out->color.create(grid.mask.size(), CV_8UC3);
  const std::vector<std::uint8_t> no_arm(images.arm_mask.empty() ? static_cast<std::size_t>(w) : 0, 0);
  RowMatches matches;
  const FirstLandingFn first_landing = ChooseFirstLanding();
  for (int v = 0; v < grid.mask.rows; ++v) {
    const RowArm& row = rows[static_cast<std::size_t>(v)];
    if (row.last < 0) continue;
    ArmSpan span{row.first, row.last, 0.0};
    // Without the arm's depth somewhere in the row, any disparity up to the image width.
    span.max_disparity = row.unknown_arm_depth || row.nearest_arm_mm <= 0
                             ? w
                             : focal_px * images.baseline_m * 1e3 / row.nearest_arm_mm;
    matches.Reset(w, span.first, span.last);
    const CenterArm center = GridRow(grid, v);
    SideRow side;
    side.color = images.color_bgr.ptr<cv::Vec3b>(v);
    side.depth_mm = images.depth_mm.ptr<std::uint16_t>(v);
    side.arm = images.arm_mask.empty() ? no_arm.data() : images.arm_mask.ptr<std::uint8_t>(v);
    side.fb_mm_px = focal_px * images.baseline_m * 1e3;
    side.sign = sign;
    // No default: a new mode that is not dispatched here is a compile error (-Wswitch).
    switch (params.mode) {
      case HiddenAreaMode::kPaper:
        PaperRow(center, side, w, params, first_landing, &matches);
        break;
      case HiddenAreaMode::kZeroCrossing:
        ZeroCrossingRow(center, side, w, params, span, &matches);
        break;
    }
    const auto first = static_cast<std::size_t>(span.first);
    const auto end = static_cast<std::size_t>(span.last) + 1;
    std::copy(matches.disparity.begin() + first, matches.disparity.begin() + end, out->disparity.ptr<float>(v) + first);
    std::copy(matches.match_u.begin() + first, matches.match_u.begin() + end, out->match_u.ptr<float>(v) + first);
    std::copy(matches.color.begin() + first, matches.color.begin() + end, out->color.ptr<cv::Vec3b>(v) + first);
  }
}

namespace {

// Makes out's images of the size, zero outside `box` (which becomes out->box): allocated
// and cleared whole when they are not there, else cleared in the last box and the new one.
void ClearOutside(cv::Size size, const cv::Rect& box, HiddenArea* out) {
  std::array<cv::Mat*, 5> images = {&out->cover_class, &out->cover_bgr, &out->source, &out->match_u, &out->depth_m};
  constexpr std::array<int, 5> kTypes = {CV_8UC1, CV_8UC3, CV_8UC1, CV_32FC1, CV_32FC1};
  bool reused = !out->box.empty();
  for (std::size_t i = 0; i < images.size(); ++i) {
    reused = reused && images[i]->size() == size && images[i]->type() == kTypes[i];
  }
  const cv::Rect clear = reused ? (out->box | box) & cv::Rect(0, 0, size.width, size.height) : cv::Rect(0, 0, size.width, size.height);
  for (std::size_t i = 0; i < images.size(); ++i) {
    images[i]->create(size, kTypes[i]);
    (*images[i])(clear).setTo(0);
  }
  out->box = box;
}

// Splits each run of arm pixels in halves; each half prefers its own side's camera.
void CombineHalves(const cv::Mat& mask_image, const cv::Rect& box, const std::array<SideCover, 2>& sides, HiddenArea* out) {
  const int w = box.x + box.width;
  for (int v = box.y; v < box.y + box.height; ++v) {
    const std::uint8_t* mask = mask_image.ptr<std::uint8_t>(v);
    auto* cover_class = out->cover_class.ptr<std::uint8_t>(v);
    auto* cover = out->cover_bgr.ptr<cv::Vec3b>(v);
    auto* source = out->source.ptr<std::uint8_t>(v);
    auto* match_u = out->match_u.ptr<float>(v);
    auto* depth = out->depth_m.ptr<float>(v);
    std::array<const float*, 2> disparity{}, side_match_u{}, side_depth{};
    std::array<const cv::Vec3b*, 2> side_color{};
    for (int k = 0; k < 2; ++k) {
      if (!sides[k].present) continue;
      disparity[k] = sides[k].matches.disparity.ptr<float>(v);
      side_match_u[k] = sides[k].matches.match_u.ptr<float>(v);
      side_color[k] = sides[k].matches.color.ptr<cv::Vec3b>(v);
      if (!sides[k].depth_m.empty()) side_depth[k] = sides[k].depth_m.ptr<float>(v);
    }
    const auto found = [&](int k, int u) { return disparity[k] != nullptr && disparity[k][u] > 0; };
    for (int a = box.x; a < w;) {
      if (mask[a] == 0) {
        ++a;
        continue;
      }
      int b = a;
      while (b + 1 < w && mask[b + 1] != 0) ++b;
      const int middle = (a + b) / 2;
      for (int u = a; u <= b; ++u) {
        const int own = u <= middle ? 0 : 1;
        const int other = 1 - own;
        int used = -1;
        CoverClass cls = CoverClass::kPast;
        if (found(own, u)) {
          used = own;
          cls = CoverClass::kOwnSide;
        } else if (found(other, u)) {
          used = other;
          cls = own == 0 ? CoverClass::kLeftFromRight : CoverClass::kRightFromLeft;
        }
        cover_class[u] = static_cast<std::uint8_t>(cls);
        if (used < 0) continue;
        cover[u] = side_color[used][u];
        source[u] = static_cast<std::uint8_t>(used + 1);
        match_u[u] = side_match_u[used][u];
        depth[u] = side_depth[used] == nullptr ? static_cast<float>(sides[used].fb_m_px / disparity[used][u])
                                               : side_depth[used][u];
      }
      a = b + 1;
    }
  }
}

}  // namespace

void EstimateHiddenArea(const HiddenAreaInput& input, const HiddenAreaParams& params, HiddenArea* out) {
  HALFDR_CHECK(out != nullptr);
  const cv::Size size = input.center_arm_mask.size();
  ProblemList problems;
  if (input.center_arm_mask.type() != CV_8UC1) problems.Add("center arm mask should be 8-bit (CV_8UC1)");
  if (!input.center_arm_depth_m.empty() &&
      (input.center_arm_depth_m.type() != CV_32FC1 || input.center_arm_depth_m.size() != size)) {
    problems.Add("center arm depth should be CV_32FC1 metres of the mask's size");
  }
  if (!input.center_depth_mm.empty() && (input.center_depth_mm.type() != CV_16UC1 || input.center_depth_mm.size() != size)) {
    problems.Add("center depth should be CV_16UC1 millimetres of the mask's size");
  }
  if (!(input.focal_px > 0)) problems.Add("focal length (" + FormatNumber(input.focal_px) + " px) should be positive");
  const bool rectified = input.rectification != nullptr && input.rectification->service == RigService::kRectified;
  CheckSide(input.left, "left", size, rectified, &problems);
  CheckSide(input.right, "right", size, rectified, &problems);
  problems.ThrowIfAny();

  const cv::Rect image(0, 0, size.width, size.height);
  const cv::Rect box = (input.center_arm_box.empty() ? cv::boundingRect(input.center_arm_mask) : input.center_arm_box) & image;
  ClearOutside(size, box, out);

  // The side depths made ready for the search (side_depth.h), kept from frame to frame.
  std::array<const SideImages*, 2> sides = {&input.left, &input.right};
  thread_local std::array<SideImages, 2> prepared;
  const SideDepthParams side_depth{params.smooth_depth, params.close_gap_px, params.shadow_fill_px, params.max_step_px};
  if (side_depth.enabled()) {
    // As they are, a side's rows are the center's: only the arm's rows are searched.
    cv::Range rows = cv::Range::all();
    if (!rectified) rows = cv::Range(box.y, box.y + box.height);
    for (int k = 0; k < 2; ++k) {
      if (!sides[k]->present()) continue;
      // In the side image as it is, with its own f b to the center.
      const SideRectification* pair = !rectified ? nullptr : k == 0 ? &input.rectification->left : &input.rectification->right;
      const double fb_mm_px = pair != nullptr ? pair->real_side.intrinsics().fx * pair->baseline_m * 1e3
                                              : input.focal_px * sides[k]->baseline_m * 1e3;
      cv::Mat kept = prepared[k].depth_mm;  // its buffer
      prepared[k] = *sides[k];
      const cv::Mat& depth = sides[k]->depth_mm;
      if (rows == cv::Range::all() || depth.size() != size) {
        PrepareSideDepth(depth, sides[k]->arm_mask, fb_mm_px, side_depth, rows, &kept);
      } else {
        // Only the arm's rows are searched: they, and the smoothing's reach around them,
        // are all that is prepared; the buffer's other rows are not read.
        kept.create(depth.size(), CV_16UC1);
        const cv::Range reach(std::max(0, rows.start - kSideDepthReach), std::min(depth.rows, rows.end + kSideDepthReach));
        cv::Mat band = kept.rowRange(reach);
        PrepareSideDepth(depth.rowRange(reach), sides[k]->arm_mask.empty() ? cv::Mat() : sides[k]->arm_mask.rowRange(reach),
                         fb_mm_px, side_depth, cv::Range(rows.start - reach.start, rows.end - reach.start), &band);
      }
      prepared[k].depth_mm = kept;
      sides[k] = &prepared[k];
    }
  }
  // Rectified, the covers are full images; kept from frame to frame (see rectified_search.cpp).
  thread_local std::array<SideCover, 2> rectified_covers;
  std::array<SideCover, 2> as_is_covers;
  std::array<SideCover, 2>& covers = rectified ? rectified_covers : as_is_covers;
  for (SideCover& cover : covers) cover.present = false;
  if (rectified) {
    for (int k = 0; k < 2; ++k) {
      if (!sides[k]->present()) continue;
      const SideRectification& pair = k == 0 ? input.rectification->left : input.rectification->right;
      HALFDR_CHECK(pair.present);
      MatchRectified(input, *sides[k], pair, k == 0 ? 1 : -1, params, &covers[k]);
    }
  } else {
    const CenterGrid grid{input.center_arm_mask, input.center_arm_depth_m, input.center_depth_mm};
    const std::vector<RowArm> rows = RowArms(grid, box);
    for (int k = 0; k < 2; ++k) {
      if (!sides[k]->present()) continue;
      covers[k].present = true;
      covers[k].fb_m_px = input.focal_px * sides[k]->baseline_m;
      MatchSide(grid, rows, *sides[k], input.focal_px, k == 0 ? 1 : -1, params, &covers[k].matches);
    }
  }
  CombineHalves(input.center_arm_mask, box, covers, out);
}

}  // namespace halfdr
