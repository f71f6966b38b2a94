// Serving a rig as it is or rectified (rectification.h; docs/method.md#calibrated-rigs).

#include "halfdr/geometry/rectification.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <type_traits>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "halfdr/geometry/pose.h"

namespace halfdr {

namespace {

constexpr double kMaxViewAngleDeg = 60.0;
constexpr double kMaxSize = 2.0;  // rectified size over the center image's, per direction

// The smallest pinhole image, with the real camera's focal lengths, that holds every ray
// added (as x/z, y/z), with a pixel to spare on each side. Its principal point keeps the
// real one's fraction of a pixel, so that where nothing turns, pixels fall on pixels.
struct Footprint {
  double lo_u = std::numeric_limits<double>::infinity();
  double lo_v = lo_u;
  double hi_u = -lo_u;
  double hi_v = -lo_u;
  void Add(const CameraIntrinsics& real, double x, double y) {
    lo_u = std::min(lo_u, real.fx * x);
    hi_u = std::max(hi_u, real.fx * x);
    lo_v = std::min(lo_v, real.fy * y);
    hi_v = std::max(hi_v, real.fy * y);
  }
  CameraIntrinsics Intrinsics(const CameraIntrinsics& real) const {
    CameraIntrinsics k;
    k.fx = real.fx;
    k.fy = real.fy;
    k.width = static_cast<int>(std::ceil(hi_u - lo_u)) + 3;
    k.height = static_cast<int>(std::ceil(hi_v - lo_v)) + 3;
    k.cx = real.cx + std::ceil(-lo_u - real.cx) + 1;
    k.cy = real.cy + std::ceil(-lo_v - real.cy) + 1;
    k.width = static_cast<int>(std::ceil(k.cx + hi_u)) + 2;
    k.height = static_cast<int>(std::ceil(k.cy + hi_v)) + 2;
    return k;
  }
};

bool TooLarge(const CameraIntrinsics& k, const CameraIntrinsics& real) {
  return k.width > kMaxSize * real.width || k.height > kMaxSize * real.height;
}

// The pixels on the border of an image, in order.
template <typename F>
void ForEachBorderPixel(const CameraIntrinsics& k, F&& f) {
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      if (v == 0 || v == k.height - 1 || u == 0 || u == k.width - 1) f(u, v);
    }
  }
}

double RotationAngleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * kDegPerRad; }

// The map from the rectified camera (intrinsics k) into the real camera K, whose frame
// holds the rectified axes as the columns of R_KR.
RectifyingMap MakeMap(const CameraIntrinsics& k, const Eigen::Matrix3d& R_KR, const PinholeCamera& real) {
  RectifyingMap map;
  map.map_x.create(k.height, k.width, CV_32FC1);
  map.map_y.create(k.height, k.width, CV_32FC1);
  map.depth_scale.create(k.height, k.width, CV_32FC1);
  for (int v = 0; v < k.height; ++v) {
    auto* mx = map.map_x.ptr<float>(v);
    auto* my = map.map_y.ptr<float>(v);
    auto* scale = map.depth_scale.ptr<float>(v);
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d r_K = R_KR * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      if (!(r_K.z() > 1e-6)) {
        mx[u] = my[u] = -1e6f;
        scale[u] = 0.0f;
        continue;
      }
      const Eigen::Vector2d uv = real.ImagePointFromCamera(r_K);
      mx[u] = static_cast<float>(uv.x());
      my[u] = static_cast<float>(uv.y());
      scale[u] = static_cast<float>(1.0 / r_K.z());
    }
  }
  map.source_width = real.width();
  map.source_height = real.height();
  map.depth_taps.resize(static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height));
  const int w = real.width();
  const int h = real.height();
  for (int v = 0; v < k.height; ++v) {
    const auto* mx = map.map_x.ptr<float>(v);
    const auto* my = map.map_y.ptr<float>(v);
    for (int u = 0; u < k.width; ++u) {
      RectifyingMap::DepthTap& tap = map.depth_taps[static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) + static_cast<std::size_t>(u)];
      const double x = mx[u];
      const double y = my[u];
      if (!(x >= -0.5 && x < w - 0.5 && y >= -0.5 && y < h - 0.5)) continue;
      // x, y > -0.5: adding a half and truncating rounds to nearest; adding one and
      // truncating, less one, is the floor.
      const int un = std::min(static_cast<int>(x + 0.5), w - 1);
      const int vn = std::min(static_cast<int>(y + 0.5), h - 1);
      tap.nearest = vn * w + un;
      const int u0 = static_cast<int>(x + 1.0) - 1;
      const int v0 = static_cast<int>(y + 1.0) - 1;
      if (u0 >= 0 && v0 >= 0 && u0 + 1 < w && v0 + 1 < h) {
        tap.block = v0 * w + u0;
        tap.a = static_cast<float>(x - u0);
        tap.c = static_cast<float>(y - v0);
      }
    }
  }
  cv::convertMaps(map.map_x, map.map_y, map.fixed_xy, map.fixed_fraction, CV_16SC2, false);
  cv::Mat unused;
  cv::convertMaps(map.map_x, map.map_y, map.nearest_xy, unused, CV_16SC2, true);
  return map;
}

// The rectified pair's rotation in the center camera's frame, R_CR: x along the baseline
// (from the left camera toward the right one), z the mean of the two optical axes made
// square to it. Throws InputError naming `who` for a side camera no rectification serves.
Eigen::Matrix3d RectifiedRotation(const Eigen::Isometry3d& X_CS, CameraRole role, const std::string& who) {
  const Eigen::Vector3d t = X_CS.translation();
  const double b = t.norm();
  if (!(b > 1e-6)) throw InputError("rig: " + who + " sits where the center camera is; a side camera needs a baseline");
  // x_R points from the left camera toward the right one.
  const Eigen::Vector3d x = (role == CameraRole::kLeft ? -t : t) / b;
  const double across = std::hypot(x.x(), x.y());
  if (std::abs(x.z()) > across) {
    throw InputError("rig: " + who + " is " + FormatFixed(std::abs(t.z()) * 1e3, 1) + " mm " +
                     (t.z() > 0 ? "in front of" : "behind") + " the center camera and only " +
                     FormatFixed(across * b * 1e3, 1) +
                     " mm beside it; rectification needs a baseline mostly across the view (the epipole would lie "
                     "near the image)");
  }
  const Eigen::Vector3d z_mean = (Eigen::Vector3d::UnitZ() + X_CS.linear().col(2)).normalized();
  Eigen::Vector3d z = z_mean - z_mean.dot(x) * x;
  if (!(z.norm() > 1e-6)) throw InputError("rig: " + who + " looks along its baseline; no rectification can serve it");
  z.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_CR;
  R_CR << x, y, z;
  return R_CR;
}

SideRectification RectifySide(const Rig& rig, CameraRole role) {
  const PinholeCamera& center = rig.center();
  const PinholeCamera& side = rig.camera(role);
  const std::string who = std::string("the ") + ToString(role) + " camera";
  const Eigen::Isometry3d X_CS = center.X_CW() * side.X_WC();
  const Eigen::Matrix3d R_CR = RectifiedRotation(X_CS, role, who);
  const double b = X_CS.translation().norm();
  const Eigen::Matrix3d R_SR = X_CS.linear().transpose() * R_CR;

  SideRectification out;
  out.present = true;
  out.baseline_m = b;
  out.center_rotation_deg = RotationAngleDeg(R_CR);
  out.side_rotation_deg = RotationAngleDeg(R_SR);
  const double off_axis_deg = std::acos(std::clamp(R_SR(2, 2), -1.0, 1.0)) * kDegPerRad;
  const double center_off_axis_deg = std::acos(std::clamp(R_CR(2, 2), -1.0, 1.0)) * kDegPerRad;
  if (off_axis_deg > kMaxViewAngleDeg || center_off_axis_deg > kMaxViewAngleDeg) {
    const double between_deg = std::acos(std::clamp(X_CS.linear()(2, 2), -1.0, 1.0)) * kDegPerRad;
    throw InputError("rig: " + who + " looks " + FormatFixed(between_deg, 1) +
                     " degrees away from the center camera's view: a rectified pair would turn one of them by " +
                     FormatFixed(std::max(off_axis_deg, center_off_axis_deg), 1) + " degrees (at most " +
                     FormatFixed(kMaxViewAngleDeg, 1) + " serve)");
  }

  // The rectified image: the center's focal lengths, just large enough for the whole
  // center image (its border, lens included).
  const CameraIntrinsics& kc = center.intrinsics();
  const cv::Mat rays = center.ImageRays();
  Footprint footprint;
  const Eigen::Matrix3d R_RC = R_CR.transpose();
  const auto to_rectified = [&](int u, int v) {
    const cv::Vec2f r = rays.at<cv::Vec2f>(v, u);
    const Eigen::Vector3d r_R = R_RC * Eigen::Vector3d(r[0], r[1], 1.0);
    return r_R;
  };
  ForEachBorderPixel(kc, [&](int u, int v) {
    const Eigen::Vector3d r_R = to_rectified(u, v);
    if (!(r_R.z() > 0.1)) throw InputError("rig: " + who + ": the center camera's view cannot be rectified with it");
    footprint.Add(kc, r_R.x() / r_R.z(), r_R.y() / r_R.z());
  });
  const CameraIntrinsics k = footprint.Intrinsics(kc);
  if (TooLarge(k, kc)) {
    throw InputError("rig: " + who + ": the rectified center image would be " + std::to_string(k.width) + "x" +
                     std::to_string(k.height) + " pixels for a " + std::to_string(kc.width) + "x" +
                     std::to_string(kc.height) + " center camera (at most twice its size); the cameras are turned too far apart");
  }
  Eigen::Isometry3d X_WRc = center.X_WC();
  X_WRc.linear() = center.X_WC().linear() * R_CR;
  Eigen::Isometry3d X_WRs = X_WRc;
  X_WRs.translation() = side.p_WCo();
  out.real_center = center;
  out.real_side = side;
  out.center = PinholeCamera(k, X_WRc);
  out.side = PinholeCamera(k, X_WRs);
  out.center_map = MakeMap(k, R_CR, center);
  out.side_map = MakeMap(k, R_SR, side);
  out.center_to_rectified.create(kc.height, kc.width, CV_32FC2);
  for (int v = 0; v < kc.height; ++v) {
    auto* q = out.center_to_rectified.ptr<cv::Vec2f>(v);
    for (int u = 0; u < kc.width; ++u) {
      const Eigen::Vector3d r_R = to_rectified(u, v);
      q[u] = cv::Vec2f(static_cast<float>(k.fx * r_R.x() / r_R.z() + k.cx),
                       static_cast<float>(k.fy * r_R.y() / r_R.z() + k.cy));
    }
  }
  return out;
}

}  // namespace

const char* ToString(RigService service) { return NameOf(kRigServiceNames, service); }

std::string RigRectification::Describe() const {
  std::string text = std::string(ToString(service));
  if (service == RigService::kAsIs) return text + " (a parallel-view rig without lens distortion)";
  text += ": each side camera is resampled with the center into a parallel-view pair, because";
  for (const std::string& reason : reasons) text += "\n  - " + reason;
  for (const SideRectification* s : {&left, &right}) {
    if (!s->present) continue;
    text += "\n  " + std::string(s == &left ? "left" : "right") + " pair: " + std::to_string(s->center.width()) + "x" +
            std::to_string(s->center.height()) + " px, baseline " + FormatFixed(s->baseline_m * 1e3, 1) +
            " mm, center turned " + FormatFixed(s->center_rotation_deg, 2) + " deg, side turned " +
            FormatFixed(s->side_rotation_deg, 2) + " deg";
  }
  return text;
}

RigRectification PlanRectification(const Rig& rig, const ParallelViewTolerance& tolerance) {
  RigRectification out;
  const ParallelViewReport report = rig.ParallelView(tolerance);
  out.reasons = report.deviations;
  for (CameraRole role : kCameraRoles) {
    if (rig.has(role) && rig.camera(role).intrinsics().distorted()) {
      out.reasons.push_back(std::string(ToString(role)) + " camera: lens distortion");
    }
  }
  if (out.reasons.empty() && std::getenv("HALFDR_FORCE_RECTIFY") == nullptr) return out;
  out.service = RigService::kRectified;
  for (CameraRole role : kSideRoles) {
    if (!rig.has(role)) continue;
    (role == CameraRole::kLeft ? out.left : out.right) = RectifySide(rig, role);
  }
  return out;
}

namespace {

// The region of interest within the rectified image (all of it when empty).
cv::Rect Within(const RectifyingMap& map, const cv::Rect& roi) {
  const cv::Rect all(0, 0, map.map_x.cols, map.map_x.rows);
  return roi.empty() ? all : roi & all;
}

// Allocates the rectified image; zeroes it all, or with keep_outside only when it is new.
void Prepare(const RectifyingMap& map, int type, const cv::Rect& r, bool keep_outside, cv::Mat* out) {
  const bool fresh = out->size() != map.map_x.size() || out->type() != type;
  out->create(map.map_x.size(), type);
  if ((fresh || !keep_outside) && r.area() < out->rows * out->cols) out->setTo(cv::Scalar::all(0));
}

// Images are resampled bilinearly, masks (CV_8UC1) nearest.
int ImageInterpolation(const cv::Mat& image) { return image.type() == CV_8UC1 ? cv::INTER_NEAREST : cv::INTER_LINEAR; }

// Resamples the rectified pixels of r into `inside` (r's part of the rectified image) with
// OpenCV's remap on the map's fixed-point form.
void RemapRegion(const cv::Mat& image, const RectifyingMap& map, const cv::Rect& r, int interpolation, cv::Mat inside) {
  if (interpolation == cv::INTER_NEAREST) {
    cv::remap(image, inside, map.nearest_xy(r), cv::noArray(), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  } else {
    cv::remap(image, inside, map.fixed_xy(r), map.fixed_fraction(r), interpolation, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  }
}

// A rectified image of image's type, resampled inside r (0 outside, or kept); returns the
// part inside r.
cv::Mat RemapInto(const cv::Mat& image, const RectifyingMap& map, const cv::Rect& r, int interpolation, bool keep_outside,
                  cv::Mat* out) {
  Prepare(map, image.type(), r, keep_outside, out);
  cv::Mat inside = (*out)(r);
  if (!r.empty()) RemapRegion(image, map, r, interpolation, inside);
  return inside;
}

}  // namespace

void RectifyImage(const cv::Mat& image, const RectifyingMap& map, cv::Mat* rectified, const cv::Rect& roi, bool keep_outside) {
  HALFDR_CHECK(rectified != nullptr);
  RemapInto(image, map, Within(map, roi), ImageInterpolation(image), keep_outside, rectified);
}

namespace {

template <typename T>
void RectifyDepthAs(const cv::Mat& depth, const RectifyingMap& map, double fb_mm_px, double max_step_px,
                    double to_mm, const std::vector<RowBand>& bands, const cv::Mat& no_depth_mask, cv::Mat* out) {
  // Two depths lie on one surface when their disparities differ by at most max_step_px:
  // fb / near - fb / far <= max_step, that is fb (far - near) <= max_step near far.
  const double fb = fb_mm_px / to_mm;
  HALFDR_CHECK(depth.cols == map.source_width && depth.rows == map.source_height);
  const cv::Mat source = depth.isContinuous() ? depth : depth.clone();
  const T* z_at = source.ptr<T>(0);
  const int w = source.cols;
  cv::Mat mask_source;
  if (!no_depth_mask.empty()) {
    HALFDR_CHECK(no_depth_mask.type() == CV_8UC1 && no_depth_mask.size() == depth.size());
    mask_source = no_depth_mask.isContinuous() ? no_depth_mask : no_depth_mask.clone();
  }
  const std::uint8_t* no_depth = mask_source.empty() ? nullptr : mask_source.ptr<std::uint8_t>(0);
  for (const RowBand& band : bands) {
    const int v = band.v;
    const RectifyingMap::DepthTap* taps = map.depth_taps.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(map.map_x.cols);
    const auto* scale = map.depth_scale.ptr<float>(v);
    auto* o = out->ptr<T>(v);
    for (int u = band.first; u <= band.last; ++u) {
      const RectifyingMap::DepthTap& tap = taps[u];
      o[u] = T(0);
      if (tap.nearest < 0 || (no_depth != nullptr && no_depth[tap.nearest] != 0)) continue;
      double z = z_at[tap.nearest];
      if (tap.block >= 0) {
        const T* row0 = z_at + tap.block;
        const T* row1 = row0 + w;
        const double z00 = row0[0], z01 = row0[1];
        const double z10 = row1[0], z11 = row1[1];
        if (z00 > 0 && z01 > 0 && z10 > 0 && z11 > 0) {
          const double near = std::min(std::min(z00, z01), std::min(z10, z11));
          const double far = std::max(std::max(z00, z01), std::max(z10, z11));
          if (fb * (far - near) <= max_step_px * near * far) {
            const double a = tap.a;
            const double c = tap.c;
            z = (1 - c) * ((1 - a) * z00 + a * z01) + c * ((1 - a) * z10 + a * z11);
          }
        }
      }
      if (!(z > 0)) continue;
      const double zr = z * scale[u];
      if constexpr (std::is_same_v<T, float>) {
        o[u] = static_cast<float>(zr);
      } else {
        // Rounded half up, no depth beyond 16 bits.
        o[u] = zr + 0.5 < 65536.0 ? static_cast<T>(zr + 0.5) : T(0);
      }
    }
  }
}

}  // namespace

void RectifyDepth(const cv::Mat& depth, const RectifyingMap& map, double fb_mm_px, double max_step_px,
                  cv::Mat* rectified, const cv::Rect& roi, bool keep_outside) {
  HALFDR_CHECK(rectified != nullptr);
  const cv::Rect r = Within(map, roi);
  if (!(max_step_px > 0)) {
    // Nearest: OpenCV's remap, then the depths rescaled (no depth stays no depth).
    cv::Mat out = RemapInto(depth, map, r, cv::INTER_NEAREST, keep_outside, rectified);
    if (r.empty()) return;
    if (depth.type() == CV_32FC1) {
      cv::multiply(out, map.depth_scale(r), out);
    } else {
      cv::Mat scaled;
      out.convertTo(scaled, CV_32F);
      cv::multiply(scaled, map.depth_scale(r), scaled);
      scaled.convertTo(out, CV_16U);  // rounds to the nearest millimetre
    }
    return;
  }
  Prepare(map, depth.type(), r, keep_outside, rectified);
  std::vector<RowBand> bands;
  for (int v = r.y; v < r.y + r.height; ++v) bands.push_back({v, r.x, r.x + r.width - 1});
  RectifyDepthBands(depth, map, fb_mm_px, max_step_px, bands, rectified);
}

namespace {

// The bands clipped to the map's image, empty ones dropped.
std::vector<RowBand> Clipped(const RectifyingMap& map, const std::vector<RowBand>& bands) {
  std::vector<RowBand> out;
  out.reserve(bands.size());
  for (RowBand band : bands) {
    if (band.v < 0 || band.v >= map.map_x.rows) continue;
    band.first = std::max(band.first, 0);
    band.last = std::min(band.last, map.map_x.cols - 1);
    if (band.first <= band.last) out.push_back(band);
  }
  return out;
}

}  // namespace

void RectifyDepthBands(const cv::Mat& depth, const RectifyingMap& map, double fb_mm_px, double max_step_px,
                       const std::vector<RowBand>& bands, cv::Mat* rectified, const cv::Mat& no_depth_mask) {
  HALFDR_CHECK(rectified != nullptr && max_step_px > 0);
  rectified->create(map.map_x.size(), depth.type());
  const std::vector<RowBand> clipped = Clipped(map, bands);
  if (depth.type() == CV_16UC1) {
    RectifyDepthAs<std::uint16_t>(depth, map, fb_mm_px, max_step_px, 1.0, clipped, no_depth_mask, rectified);
  } else {
    HALFDR_CHECK(depth.type() == CV_32FC1);
    RectifyDepthAs<float>(depth, map, fb_mm_px, max_step_px, 1e3, clipped, no_depth_mask, rectified);
  }
}

void RectifyImageBands(const cv::Mat& image, const RectifyingMap& map, const std::vector<RowBand>& bands, cv::Mat* rectified) {
  HALFDR_CHECK(rectified != nullptr);
  rectified->create(map.map_x.size(), image.type());
  for (const RowBand& band : Clipped(map, bands)) {
    const cv::Rect r(band.first, band.v, band.last - band.first + 1, 1);
    RemapRegion(image, map, r, ImageInterpolation(image), (*rectified)(r));
  }
}

}  // namespace halfdr
