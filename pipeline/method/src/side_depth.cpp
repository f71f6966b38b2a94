#include "halfdr/method/side_depth.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/depth_table.h"
#include "halfdr/common/error.h"

namespace halfdr {
namespace {

// How many pixels beyond a surface end the line across a shadow is fitted to.
constexpr int kSlopePixels = 12;
// The shadow's pixels next to the arm mask that stay without depth: their footprint mixes
// the arm's silhouette and the background, and a match there lands on center pixels whose
// background the arm hides from that camera by a fraction of a pixel.
constexpr int kArmEdgePixels = 1;
// The smoothing window: 5 x 5, spatial sigma 2 px.
constexpr int kSmoothDiameter = 2 * kSideDepthReach + 1;
constexpr double kSmoothSpaceSigma = 2.0;

std::uint16_t DepthOf(double disparity, double fb_mm_px) {
  const double z = std::round(fb_mm_px / disparity);
  return z >= 1 && z <= 65535 ? static_cast<std::uint16_t>(z) : std::uint16_t{0};
}

struct Row {
  std::uint16_t* depth;
  const std::uint8_t* arm;  // null: no arm
  int width;
  double fb;
  bool Arm(int i) const { return arm != nullptr && arm[i] != 0; }
  bool Surface(int i) const { return i >= 0 && i < width && depth[i] != 0 && !Arm(i); }
  double Disparity(int i) const { return fb / depth[i]; }
};

// The disparity slope per pixel toward the gap of the surface that ends at `end`: a least-
// squares line through the end and the kSlopePixels beyond it (direction `away`, +1 or
// -1); false when they are not one surface.
bool SurfaceSlope(const Row& row, int end, int away, double max_step_px, double* slope) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int previous = end;
  for (int k = 0; k <= kSlopePixels; ++k) {
    const int i = end + away * k;
    if (!row.Surface(i) || std::abs(row.Disparity(i) - row.Disparity(previous)) > max_step_px) return false;
    previous = i;
    const double x = -k;  // toward the gap is +
    const double y = row.Disparity(i);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = kSlopePixels + 1;
  *slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return true;
}

// The depth's noise in px of disparity: the robust sigma of the second differences along
// the rows on one surface (each step within max_step_px), read on every kNoiseRowStride-th
// row. A second difference of independent noise has 6 times its variance; a plane's is 0.
constexpr int kNoiseRowStride = 4;
// The thread's buffer of second differences. Not inlined: the compiler would otherwise
// look the thread-local up again for every element pushed.
[[gnu::noinline]] std::vector<float>& SecondDifferences() {
  thread_local std::vector<float> buffer;
  return buffer;
}

double DisparityNoise(const cv::Mat& disparity, double max_step_px) {
  std::vector<float>& second = SecondDifferences();
  const int rows = (disparity.rows + kNoiseRowStride - 1) / kNoiseRowStride;
  second.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(std::max(disparity.cols, 0)));
  float* out = second.data();
  std::size_t n = 0;
  for (int v = 0; v < disparity.rows; v += kNoiseRowStride) {
    const float* d = disparity.ptr<float>(v);
    for (int u = 1; u + 1 < disparity.cols; ++u) {
      if (d[u - 1] == 0 || d[u] == 0 || d[u + 1] == 0) continue;
      if (std::abs(d[u] - d[u - 1]) > max_step_px || std::abs(d[u + 1] - d[u]) > max_step_px) continue;
      out[n++] = std::abs(d[u - 1] - 2 * d[u] + d[u + 1]);
    }
  }
  if (n == 0) return 0.0;
  const auto middle = second.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(second.begin(), middle, second.begin() + static_cast<std::ptrdiff_t>(n));
  return 1.4826 * *middle / std::sqrt(6.0);
}

// Whether one of the four 16-bit lanes of x is zero.
bool HasZeroLane(std::uint64_t x) {
  constexpr std::uint64_t kLow = 0x0001000100010001ull;
  constexpr std::uint64_t kHigh = 0x8000800080008000ull;
  return ((x - kLow) & ~x & kHigh) != 0;
}

void Smooth(const cv::Mat& depth_mm, double fb_mm_px, double noise_sigmas, double max_step_px, cv::Mat* out) {
  thread_local cv::Mat disparity, smooth;
  disparity.create(depth_mm.size(), CV_32FC1);
  // float(fb / z) per depth in mm.
  const float* table =
      DepthTable(fb_mm_px, [](double fb, std::uint16_t z) { return static_cast<float>(fb / static_cast<double>(z)); });
  const auto convert_row = [&](int v) {
    const auto* z = depth_mm.ptr<std::uint16_t>(v);
    auto* d = disparity.ptr<float>(v);
    for (int u = 0; u < depth_mm.cols; ++u) d[u] = table[z[u]];
  };
  // The noise reads every kNoiseRowStride-th row; the others are needed only to smooth.
  for (int v = 0; v < depth_mm.rows; v += kNoiseRowStride) convert_row(v);
  const double range_sigma_px = noise_sigmas * DisparityNoise(disparity, max_step_px);
  if (!(range_sigma_px > 0)) {
    depth_mm.copyTo(*out);
    return;
  }
  for (int v = 0; v < depth_mm.rows; ++v) {
    if (v % kNoiseRowStride != 0) convert_row(v);
  }
  // Without noise (a perfect sensor, depth rounded to whole millimetres), nothing to do.
  // A pixel without depth (0) is tens of pixels of disparity from any surface: its weight
  // in a neighbour's mean is nil, and it is set back to 0 below.
  cv::bilateralFilter(disparity, smooth, kSmoothDiameter, range_sigma_px, kSmoothSpaceSigma, cv::BORDER_REPLICATE);
  for (int v = 0; v < depth_mm.rows; ++v) {
    const auto* d = smooth.ptr<float>(v);
    const auto* z0 = depth_mm.ptr<std::uint16_t>(v);
    auto* z = out->ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_mm.cols; ++u) z[u] = z0[u] == 0 ? std::uint16_t{0} : DepthOf(d[u], fb_mm_px);
  }
}

}  // namespace

SideDepthCounts PrepareSideDepth(const cv::Mat& depth_mm, const cv::Mat& arm_mask, double fb_mm_px,
                                 const SideDepthParams& params, const cv::Range& rows, cv::Mat* out) {
  HALFDR_CHECK(out != nullptr && out->data != depth_mm.data && depth_mm.type() == CV_16UC1 && fb_mm_px > 0);
  HALFDR_CHECK(arm_mask.empty() || (arm_mask.type() == CV_8UC1 && arm_mask.size() == depth_mm.size()));
  depth_mm.copyTo(*out);
  SideDepthCounts counts;
  const cv::Range band = rows == cv::Range::all() ? cv::Range(0, depth_mm.rows)
                                                  : cv::Range(std::max(0, rows.start), std::min(depth_mm.rows, rows.end));
  if (!params.enabled() || band.empty()) return counts;
  if (params.smooth > 0) {
    // The band and the window's reach beyond it, so that its edge rows see their neighbours.
    const int reach = kSideDepthReach;
    const cv::Range with_reach(std::max(0, band.start - reach), std::min(depth_mm.rows, band.end + reach));
    thread_local cv::Mat smoothed;
    smoothed.create(with_reach.size(), depth_mm.cols, CV_16UC1);
    Smooth(depth_mm.rowRange(with_reach), fb_mm_px, params.smooth, params.max_step_px, &smoothed);
    smoothed.rowRange(band.start - with_reach.start, band.end - with_reach.start).copyTo(out->rowRange(band));
  }
  const int w = depth_mm.cols;
  for (int v = band.start; v < band.end; ++v) {
    // A run of zeros is closed whole or not at all; its ends are pixels with depth.
    const Row row{out->ptr<std::uint16_t>(v), arm_mask.empty() ? nullptr : arm_mask.ptr<std::uint8_t>(v), w, fb_mm_px};
    for (int i = 0; i < w;) {
      // Four pixels at a time while none of them is without depth.
      std::uint64_t four = 0;
      while (i + 4 <= w && (std::memcpy(&four, row.depth + i, sizeof four), !HasZeroLane(four))) i += 4;
      if (i >= w) break;
      if (row.depth[i] != 0 || row.Arm(i)) {
        ++i;
        continue;
      }
      const int a = i;
      while (i < w && row.depth[i] == 0 && !row.Arm(i)) ++i;
      const int n = i - a;
      const int before = a - 1;
      const int after = i;
      if (row.Surface(before) && row.Surface(after)) {
        const double d0 = row.Disparity(before);
        const double d1 = row.Disparity(after);
        if (n > params.gap_px || std::abs(d1 - d0) > params.max_step_px) continue;
        for (int k = 1; k <= n; ++k) row.depth[before + k] = DepthOf(d0 + (d1 - d0) * k / (n + 1), fb_mm_px);
        counts.gap_pixels += n;
        continue;
      }
      if (n > params.shadow_px) continue;
      // Beside the arm: the arm on one end, a surface on the other.
      int end = -1;
      int toward = 0;  // from the surface end into the gap
      if (before >= 0 && row.Arm(before) && row.Surface(after)) {
        end = after;
        toward = -1;
      } else if (after < w && row.Arm(after) && row.Surface(before)) {
        end = before;
        toward = 1;
      } else {
        continue;
      }
      double slope = 0;
      if (!SurfaceSlope(row, end, -toward, params.max_step_px, &slope)) continue;
      const double d_end = row.Disparity(end);
      for (int k = 1; k <= n - kArmEdgePixels; ++k) {
        const double d = d_end + slope * k;
        if (!(d > 0)) break;
        row.depth[end + toward * k] = DepthOf(d, fb_mm_px);
        ++counts.shadow_pixels;
      }
    }
  }
  return counts;
}

}  // namespace halfdr
