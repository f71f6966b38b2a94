#include "halfdr/method/hidden_area.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "halfdr/common/error.h"
#include "halfdr/method/half_dr.h"
#include "test_support.h"

namespace halfdr {
namespace {

// Hand-built triplets without a renderer: a parallel rig (left at x = -b, right at x = +b
// in the center optical frame, all looking along z), a background and an occluder (the
// "arm"), each camera's images computed by intersecting its pixel rays with them.
constexpr int kWidth = 320;
constexpr int kHeight = 4;  // every row is the same
constexpr double kFocal = 500.0;
constexpr double kCx = (kWidth - 1) / 2.0;
constexpr double kBaseline = 0.2;

struct Surface {
  double z;       // depth of the piece at x0
  double x0, x1;  // its extent in x
  double dz_dx = 0;  // its slope: 0 for a fronto-parallel piece
};

// The background texture: smooth stripes, so that interpolation has something to do.
cv::Vec3b Texture(double x) {
  return cv::Vec3b(static_cast<std::uint8_t>(128 + 100 * std::sin(37 * x)),
                   static_cast<std::uint8_t>(128 + 90 * std::cos(23 * x)),
                   static_cast<std::uint8_t>(128 + 80 * std::sin(11 * x + 1)));
}

struct Layout {
  Surface arm;
  std::vector<Surface> background;  // pieces; with side faces joining their ends (steps)
  // The side cameras' baselines: the left at x = -left_b, the right at x = +right_b.
  double left_b = kBaseline;
  double right_b = kBaseline;

  // The first hit of the ray through pixel u of a camera at x = camera_x: depth and x.
  std::optional<std::pair<double, double>> Hit(double camera_x, double u, bool with_arm) const {
    const double slope = (u - kCx) / kFocal;  // x = camera_x + slope z
    std::optional<std::pair<double, double>> best;
    auto consider = [&](const Surface& s) {
      // z = s.z + dz_dx (x - x0) on the piece, x = camera_x + slope z on the ray.
      const double z = (s.z + s.dz_dx * (camera_x - s.x0)) / (1 - s.dz_dx * slope);
      const double x = camera_x + slope * z;
      if (z > 0 && x >= s.x0 && x < s.x1 && (!best || z < best->first)) best = std::make_pair(z, x);
    };
    if (with_arm) consider(arm);
    for (const Surface& s : background) consider(s);
    // Side faces of steps: the plane x = x1 of a piece, between its depth and the next one's.
    for (std::size_t k = 0; k + 1 < background.size(); ++k) {
      const double x_face = background[k].x1;
      if (slope == 0) continue;
      const double z = (x_face - camera_x) / slope;
      const double z_lo = std::min(background[k].z, background[k + 1].z);
      const double z_hi = std::max(background[k].z, background[k + 1].z);
      if (z > z_lo && z < z_hi && (!best || z < best->first)) best = std::make_pair(z, x_face);
    }
    return best;
  }

  // Whether the segment from a camera to the background point (x, z) is unobstructed.
  bool Sees(double camera_x, double x, double z) const {
    const double u = kCx + kFocal * (x - camera_x) / z;
    const auto hit = Hit(camera_x, u, true);
    return hit && std::abs(hit->first - z) < 1e-6;
  }

  RgbdView View(double camera_x, bool with_arm) const {
    RgbdView view;
    view.color_bgr = cv::Mat::zeros(kHeight, kWidth, CV_8UC3);
    view.depth_mm = cv::Mat::zeros(kHeight, kWidth, CV_16UC1);
    view.arm_mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
    for (int u = 0; u < kWidth; ++u) {
      const auto hit = Hit(camera_x, u, with_arm);
      if (!hit) continue;
      const bool is_arm = with_arm && hit->first == arm.z && hit->second >= arm.x0 && hit->second < arm.x1;
      for (int v = 0; v < kHeight; ++v) {
        view.depth_mm.at<std::uint16_t>(v, u) = DepthMToMm(hit->first);
        view.color_bgr.at<cv::Vec3b>(v, u) = is_arm ? cv::Vec3b(200, 40, 40) : Texture(hit->second);
        view.arm_mask.at<std::uint8_t>(v, u) = is_arm ? 255 : 0;
      }
    }
    return view;
  }

  HiddenAreaInput Input() const {
    HiddenAreaInput input;
    const RgbdView center = View(0, true);
    input.center_arm_mask = center.arm_mask;
    input.center_arm_depth_m = cv::Mat::zeros(kHeight, kWidth, CV_32FC1);
    input.center_arm_depth_m.setTo(static_cast<float>(arm.z), center.arm_mask);
    input.focal_px = kFocal;
    const RgbdView left = View(-left_b, true);
    const RgbdView right = View(right_b, true);
    input.left = {left.color_bgr, left.depth_mm, left.arm_mask, left_b};
    input.right = {right.color_bgr, right.depth_mm, right.arm_mask, right_b};
    return input;
  }
};

// The wall at 1.5 m behind a 0.12 m wide occluder at 1.0 m.
Layout WallBehindBar() { return Layout{{1.0, -0.06, 0.06}, {{1.5, -10, 10}}}; }

struct Expectation {
  int arm_pixels = 0;
  int left_sees = 0, right_sees = 0, neither = 0;
};

// Checks every center arm pixel against the layout: found where a camera sees the
// background, with its depth and color; left to the past image where none does.
Expectation CheckAgainstLayout(const Layout& layout, const HiddenArea& out, double depth_tolerance_m,
                               int color_tolerance, int* boundary_misses) {
  Expectation e;
  for (int u = 0; u < kWidth; ++u) {
    if (out.cover_class.at<std::uint8_t>(0, u) == 0) continue;
    ++e.arm_pixels;
    const auto background = layout.Hit(0, u, false);
    EXPECT_TRUE(background.has_value());
    const double z = background->first;
    const double x = background->second;
    const bool left = layout.Sees(-layout.left_b, x, z);
    const bool right = layout.Sees(layout.right_b, x, z);
    e.left_sees += left;
    e.right_sees += right;
    e.neither += !left && !right;
    const auto cls = static_cast<CoverClass>(out.cover_class.at<std::uint8_t>(0, u));
    const bool found = cls != CoverClass::kPast;
    // A background point on the side face of a step is seen edge-on by every camera, a
    // pixel or less wide: like a boundary pixel, it may go either way.
    const bool on_side_face = std::none_of(layout.background.begin(), layout.background.end(),
                                           [&](const Surface& s) { return std::abs(s.z + s.dz_dx * (x - s.x0) - z) < 1e-9; });
    if (on_side_face) {
      ++*boundary_misses;
      continue;
    }
    if (found != (left || right)) {
      // A pixel whose background point is within a pixel of an occlusion boundary may go
      // either way; the caller bounds how many do.
      ++*boundary_misses;
      continue;
    }
    if (!found) continue;
    EXPECT_NEAR(out.depth_m.at<float>(0, u), z, depth_tolerance_m) << "u " << u;
    const cv::Vec3b expected = Texture(x);
    const cv::Vec3b got = out.cover_bgr.at<cv::Vec3b>(0, u);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], expected[k], color_tolerance) << "u " << u << " channel " << k;
  }
  return e;
}

TEST(HiddenAreaTest, ZeroCrossingRecoversTheWallBehindABar) {
  const Layout layout = WallBehindBar();
  HiddenArea out;
  EstimateHiddenArea(layout.Input(), HiddenAreaParams{}, &out);
  int misses = 0;
  // Sub-pixel matches: depth within the millimetre rounding of the depth images (the
  // disparity of 1 mm at 1.5 m is 0.045 px); colors within a couple of levels of the
  // texture interpolated linearly between neighbouring pixels.
  const Expectation e = CheckAgainstLayout(layout, out, 0.003, 3, &misses);
  EXPECT_EQ(e.arm_pixels, 60);  // 0.12 m at 1 m: 60 px at f = 500
  EXPECT_GT(e.left_sees, 20);
  EXPECT_GT(e.right_sees, 20);
  EXPECT_LE(misses, 2);
  // Left half from the left camera (green), right half from the right camera (green).
  EXPECT_EQ(out.source.at<std::uint8_t>(0, 130), 1);
  EXPECT_EQ(out.source.at<std::uint8_t>(0, 189), 2);
}

TEST(HiddenAreaTest, PaperModeRecoversTheWallBehindABar) {
  const Layout layout = WallBehindBar();
  HiddenAreaParams params;
  params.mode = HiddenAreaMode::kPaper;
  HiddenArea out;
  EstimateHiddenArea(layout.Input(), params, &out);
  int misses = 0;
  // Whole-pixel disparities: the depth is within half a pixel of disparity, z^2 / (2 f b)
  // = 11 mm at 1.5 m; the color is the side pixel's, up to the texture's change over half a
  // pixel (its steepest channel changes by 100 * 37 * 1.5 / 500 = 11 levels per pixel).
  const Expectation e = CheckAgainstLayout(layout, out, 0.012, 7, &misses);
  EXPECT_EQ(e.arm_pixels, 60);
  EXPECT_LE(misses, 2);
}

// A rig whose side cameras stand at different distances from the center (0.12 m left,
// 0.3 m right): each side's disparities are its own baseline's, in both modes. Taking one
// side's baseline for both puts the other side's wall 2.5 times too near or too far.
TEST(HiddenAreaTest, UnequalBaselinesEachSideMatchesWithItsOwn) {
  Layout layout = WallBehindBar();
  layout.left_b = 0.12;
  layout.right_b = 0.3;
  for (const HiddenAreaMode mode : {HiddenAreaMode::kZeroCrossing, HiddenAreaMode::kPaper}) {
    SCOPED_TRACE(ToString(mode));
    HiddenAreaParams params;
    params.mode = mode;
    HiddenArea out;
    EstimateHiddenArea(layout.Input(), params, &out);
    int misses = 0;
    // As in the equal rigs' tests; the paper mode's half pixel of disparity is
    // z^2 / (2 f b) = 19 mm at 1.5 m with the shorter baseline.
    const Expectation e = CheckAgainstLayout(layout, out, mode == HiddenAreaMode::kPaper ? 0.019 : 0.003,
                                             mode == HiddenAreaMode::kPaper ? 7 : 3, &misses);
    EXPECT_EQ(e.arm_pixels, 60);
    EXPECT_GT(e.left_sees, 10);
    EXPECT_GT(e.right_sees, 10);
    EXPECT_LE(misses, 3);
    EXPECT_GT(cv::countNonZero(out.source.row(0) == 1), 10);  // from the left camera
    EXPECT_GT(cv::countNonZero(out.source.row(0) == 2), 10);  // from the right
  }
}

// The number of center arm pixels found (not left to the past image).
int Found(const HiddenArea& out) {
  int found = 0;
  for (int u = 0; u < kWidth; ++u) {
    const auto cls = static_cast<CoverClass>(out.cover_class.at<std::uint8_t>(0, u));
    found += cls != CoverClass::kNotArm && cls != CoverClass::kPast;
  }
  return found;
}

// With `bound` at `takes_all` the wall behind the bar is found (all but the 2 pixels next to
// the bar's edges may be left), at `takes_none` not a pixel of it.
void ExpectTheBoundSplitsTheWall(const Layout& layout, HiddenAreaParams params, double HiddenAreaParams::*bound,
                                 double takes_all, double takes_none) {
  HiddenArea out;
  params.*bound = takes_all;
  EstimateHiddenArea(layout.Input(), params, &out);
  EXPECT_GE(Found(out), 58) << "at " << takes_all;
  params.*bound = takes_none;
  EstimateHiddenArea(layout.Input(), params, &out);
  EXPECT_EQ(Found(out), 0) << "at " << takes_none;
}

TEST(HiddenAreaTest, TheFarLimitLeavesSurfacesBeyondItUnsearched) {
  const Layout layout = WallBehindBar();  // the wall at 1.5 m
  for (const HiddenAreaMode mode : {HiddenAreaMode::kZeroCrossing, HiddenAreaMode::kPaper}) {
    SCOPED_TRACE(ToString(mode));
    HiddenAreaParams params;
    params.mode = mode;
    ExpectTheBoundSplitsTheWall(layout, params, &HiddenAreaParams::max_depth_m, 1.6, 1.4);
  }
}

// The paper's own thresholds in millimetres of depth. Here one pixel of disparity is
// z^2 / (f b) = 22.5 mm of depth at 1.5 m, and the wall's disparity, f b / z = 66.67 px,
// puts the nearest side pixel a third of a pixel from every center pixel: e = 7.5 mm
// everywhere. So e <= 20 mm (the paper's) and 8 mm take every pixel, 7 mm none.
TEST(HiddenAreaTest, PaperModeInMillimetresBoundsEInDepth) {
  const Layout layout = WallBehindBar();
  HiddenAreaParams params;
  params.mode = HiddenAreaMode::kPaper;
  params.max_e_mm = 20;
  params.max_e_prime_mm = 60;
  HiddenArea out;
  EstimateHiddenArea(layout.Input(), params, &out);
  int misses = 0;
  const Expectation e = CheckAgainstLayout(layout, out, 0.012, 7, &misses);
  EXPECT_EQ(e.arm_pixels, 60);
  EXPECT_LE(misses, 2);
  ExpectTheBoundSplitsTheWall(layout, params, &HiddenAreaParams::max_e_mm, 8, 7);
}

TEST(HiddenAreaTest, AConcaveStepLeavesAKnownBandToThePastImage) {
  // The background steps forward from 1.6 m (x < 0.02) to 1.2 m (x >= 0.02) right behind
  // a bar at 1.0 m: the deep corner beside the step is seen by neither camera.
  const Layout layout{{1.0, -0.05, 0.07}, {{1.6, -10, 0.02}, {1.2, 0.02, 10}}};
  for (HiddenAreaMode mode : {HiddenAreaMode::kZeroCrossing, HiddenAreaMode::kPaper}) {
    HiddenAreaParams params;
    params.mode = mode;
    HiddenArea out;
    EstimateHiddenArea(layout.Input(), params, &out);
    int misses = 0;
    const Expectation e =
        CheckAgainstLayout(layout, out, mode == HiddenAreaMode::kPaper ? 0.013 : 0.003, mode == HiddenAreaMode::kPaper ? 9 : 3, &misses);
    EXPECT_GT(e.neither, 5) << ToString(mode);  // the band exists
    EXPECT_LE(misses, 3) << ToString(mode);
    int past = 0;
    for (int u = 0; u < kWidth; ++u) past += out.cover_class.at<std::uint8_t>(0, u) == static_cast<int>(CoverClass::kPast);
    EXPECT_NEAR(past, e.neither, 3) << ToString(mode);
  }
}

TEST(HiddenAreaTest, TheDeadAreaThresholdsSeparateFitsFromMisfits) {
  // Paper mode: with e below its threshold the wall is found; a threshold far below the
  // whole-pixel rounding (J of a true match is up to half a pixel of disparity) leaves the
  // pixels dead, on both sides of the bar's depth edge.
  const Layout layout = WallBehindBar();
  HiddenAreaParams strict;
  strict.mode = HiddenAreaMode::kPaper;
  strict.max_e_px = 0.02;
  HiddenArea out;
  EstimateHiddenArea(layout.Input(), strict, &out);
  int found = 0;
  for (int u = 0; u < kWidth; ++u) {
    const int cls = out.cover_class.at<std::uint8_t>(0, u);
    found += cls != 0 && cls != static_cast<int>(CoverClass::kPast);
  }
  EXPECT_LT(found, 15);  // only pixels where the line meets a wall pixel within 0.02 px
  // e' bounds how steeply J may rise around the minimum: a tiny bound kills every match.
  HiddenAreaParams steep;
  steep.mode = HiddenAreaMode::kPaper;
  steep.max_e_prime_px = 0.05;
  EstimateHiddenArea(layout.Input(), steep, &out);
  found = 0;
  for (int u = 0; u < kWidth; ++u) {
    const int cls = out.cover_class.at<std::uint8_t>(0, u);
    found += cls != 0 && cls != static_cast<int>(CoverClass::kPast);
  }
  EXPECT_EQ(found, 0);
  // Zero-crossing mode: neighbours further apart in disparity than max_step_px are a depth
  // edge. On a fronto-parallel wall neighbours have the same disparity, so even a tiny
  // bound keeps every match; on a wall that slopes away, every pair of neighbours differs,
  // and the tiny bound rejects them all.
  const auto count_found = [&](const Layout& scene, const HiddenAreaParams& params) {
    EstimateHiddenArea(scene.Input(), params, &out);
    int n = 0;
    for (int u = 0; u < kWidth; ++u) {
      const int cls = out.cover_class.at<std::uint8_t>(0, u);
      n += cls != 0 && cls != static_cast<int>(CoverClass::kPast);
    }
    return n;
  };
  HiddenAreaParams flat;
  flat.max_step_px = 1e-4;
  flat.edge_reach_px = 0;  // no reach past an edge either
  const int fronto = count_found(WallBehindBar(), flat);
  EXPECT_GT(fronto, 40);
  EXPECT_EQ(fronto, count_found(WallBehindBar(), HiddenAreaParams{}));
  const Layout sloped{{1.0, -0.06, 0.06}, {{1.2, -1, 1, 0.6}}};
  const int sloped_default = count_found(sloped, HiddenAreaParams{});
  const int sloped_strict = count_found(sloped, flat);
  EXPECT_GT(sloped_default, 40);
  EXPECT_LT(sloped_strict, sloped_default / 4) << "default " << sloped_default;
  RecordProperty("sloped_found", std::to_string(sloped_default) + " default, " + std::to_string(sloped_strict) + " strict");
}

TEST(HiddenAreaTest, ASteepPlaneIsOneSurfaceWhereItsStepsExceedTheBound) {
  // A wall behind the bar turned almost edge-on (its depth grows 6.5 m per metre across):
  // the side cameras see its disparity fall by 1.1 to 1.6 px from pixel to pixel, more than
  // max_step_px (1), in equal steps, as on every plane (docs/method.md#zero-crossing-mode).
  const Layout steep{{1.0, -0.06, 0.06}, {{1.25, -0.2, 1, 6.5}}};
  const HiddenAreaInput input = steep.Input();
  double smallest = HUGE_VAL, largest = 0;
  for (int u = 0; u + 1 < kWidth; ++u) {
    const int z0 = input.left.depth_mm.at<std::uint16_t>(0, u), z1 = input.left.depth_mm.at<std::uint16_t>(0, u + 1);
    if (z0 == 0 || z1 == 0 || input.left.arm_mask.at<std::uint8_t>(0, u) != 0 || input.left.arm_mask.at<std::uint8_t>(0, u + 1) != 0) continue;
    const double step = std::abs(1e3 * kFocal * kBaseline / z1 - 1e3 * kFocal * kBaseline / z0);
    if (step < 5) smallest = std::min(smallest, step), largest = std::max(largest, step);
  }
  ASSERT_GT(smallest, 1.0);  // every step on the wall exceeds the bound
  ASSERT_LT(largest, 2.0);
  HiddenArea out;
  EstimateHiddenArea(input, HiddenAreaParams{}, &out);
  int misses = 0;
  // The disparity of 1 mm at 2.5 m is 0.016 px: a sub-pixel match is within a few mm.
  const Expectation e = CheckAgainstLayout(steep, out, 0.01, 12, &misses);
  EXPECT_GT(e.left_sees + e.right_sees, 40);
  EXPECT_LE(misses, 3);
  // Without the rule (each step judged alone), none of these pairs is one surface.
  int found = 0;
  for (int u = 0; u < kWidth; ++u) found += out.source.at<std::uint8_t>(0, u) != 0;
  EXPECT_GT(found, 40);
}

TEST(HiddenAreaTest, WithOneSideCameraMissingItsHalfUsesTheOther) {
  const Layout layout = WallBehindBar();
  HiddenAreaInput input = layout.Input();
  input.left = SideImages{};
  HiddenArea out;
  EstimateHiddenArea(input, HiddenAreaParams{}, &out);
  int red = 0, blue = 0;
  for (int u = 0; u < kWidth; ++u) {
    const auto cls = static_cast<CoverClass>(out.cover_class.at<std::uint8_t>(0, u));
    red += cls == CoverClass::kLeftFromRight;
    blue += cls == CoverClass::kRightFromLeft;
    if (cls != CoverClass::kNotArm && cls != CoverClass::kPast) {
      EXPECT_EQ(out.source.at<std::uint8_t>(0, u), 2);
    }
  }
  EXPECT_GT(red, 0);
  EXPECT_EQ(blue, 0);
}

TEST(HiddenAreaTest, FillAndBlend) {
  const Layout layout = WallBehindBar();
  const HiddenAreaInput input = layout.Input();
  HiddenArea out;
  EstimateHiddenArea(input, HiddenAreaParams{}, &out);
  const RgbdView center = layout.View(0, true);
  const cv::Mat past(kHeight, kWidth, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat half_dr;
  FillAndBlend(center.color_bgr, input.center_arm_mask, past, 0.5, &out, &half_dr);
  for (int u = 0; u < kWidth; ++u) {
    const cv::Vec3b c = center.color_bgr.at<cv::Vec3b>(0, u);
    const cv::Vec3b h = half_dr.at<cv::Vec3b>(0, u);
    const auto cls = static_cast<CoverClass>(out.cover_class.at<std::uint8_t>(0, u));
    if (cls == CoverClass::kNotArm) {
      EXPECT_EQ(h, c);
      continue;
    }
    const cv::Vec3b cover = out.cover_bgr.at<cv::Vec3b>(0, u);
    if (cls == CoverClass::kPast) {
      EXPECT_EQ(cover, cv::Vec3b(10, 20, 30));
    }
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(h[k], 0.5 * c[k] + 0.5 * cover[k], 0.5 + 1e-9);
  }
}

TEST(HiddenAreaTest, BadInputIsNamed) {
  const Layout layout = WallBehindBar();
  HiddenAreaInput input = layout.Input();
  input.left.depth_mm = cv::Mat::zeros(kHeight, kWidth + 1, CV_16UC1);
  input.right.color_bgr = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  HiddenArea out;
  try {
    EstimateHiddenArea(input, HiddenAreaParams{}, &out);
    ADD_FAILURE() << "bad images passed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("left camera: image of 321x4 pixels; the center camera's are 320x4"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("right camera: color image should be 8-bit BGR (CV_8UC3)"));
  }
  EXPECT_INPUT_ERROR(ParseHiddenAreaMode("magic"), "mode \"magic\": expected paper or zero-crossing");
}

}  // namespace
}  // namespace halfdr
