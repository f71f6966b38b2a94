#include "halfdr/geometry/camera.h"

#include <cmath>
#include <tuple>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/limits.h"

namespace halfdr {

const Eigen::Matrix3d& OpticalInBody() {
  // Columns are the optical axes expressed in the body frame: x_C = -y_B (right),
  // y_C = -z_B (down), z_C = x_B (forward).
  static const Eigen::Matrix3d R_BC = (Eigen::Matrix3d() << 0, 0, 1,  //
                                       -1, 0, 0,                      //
                                       0, -1, 0)
                                          .finished();
  return R_BC;
}

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return K;
}

bool CameraIntrinsics::distorted() const {
  for (double k : distortion) {
    if (k != 0.0) return true;
  }
  return false;
}

std::vector<std::string> CameraIntrinsics::Problems() const {
  std::vector<std::string> problems;
  for (const auto& [name, side] : {std::pair<const char*, int>{"width", width}, {"height", height}}) {
    if (side <= 0 || side > limits::kMaxImageSide) {
      problems.push_back(std::string(name) + " (" + std::to_string(side) + ") should be a whole number of pixels in [1, " +
                         std::to_string(limits::kMaxImageSide) + "]");
    }
  }
  if (!(std::isfinite(fx) && fx > 0)) problems.push_back("fx (" + FormatNumber(fx) + ") should be a positive number of pixels");
  if (!(std::isfinite(fy) && fy > 0)) problems.push_back("fy (" + FormatNumber(fy) + ") should be a positive number of pixels");
  // A principal point may lie off the image (a shifted lens), but not farther than the
  // image's own size beyond it: a value beyond that is a unit or a typing error.
  for (const auto& [name, c, side] : {std::tuple<const char*, double, int>{"cx", cx, width}, {"cy", cy, height}}) {
    if (!std::isfinite(c)) {
      problems.push_back(std::string(name) + " (" + FormatNumber(c) + ") should be a finite number of pixels");
    } else if (side > 0 && side <= limits::kMaxImageSide && !(c >= -side && c <= 2.0 * side)) {
      problems.push_back(std::string(name) + " (" + FormatNumber(c) + ") should be a number of pixels in [" +
                         std::to_string(-side) + ", " + std::to_string(2 * side) +
                         "] (at most the image's own " + (std::string(name) == "cx" ? "width" : "height") + " beyond its edges)");
    }
  }
  const std::size_t n = distortion.size();
  if (!(n == 0 || n == 4 || n == 5 || n == 8)) {
    problems.push_back("distortion has " + std::to_string(n) +
                       " coefficients; expected 0, 4, 5 or 8 in OpenCV order "
                       "(k1, k2, p1, p2[, k3[, k4, k5, k6]])");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(distortion[i]) && std::abs(distortion[i]) <= limits::kMaxDistortion)) {
      problems.push_back("distortion[" + std::to_string(i) + "] (" + FormatNumber(distortion[i]) +
                         ") should be a number in [-" + FormatNumber(limits::kMaxDistortion) + ", " +
                         FormatNumber(limits::kMaxDistortion) + "]");
    }
  }
  return problems;
}

PinholeCamera::PinholeCamera(CameraIntrinsics intrinsics, const Eigen::Isometry3d& X_WC)
    : intrinsics_(std::move(intrinsics)), X_WC_(X_WC), X_CW_(X_WC.inverse()) {
  ProblemList problems;
  for (std::string& problem : intrinsics_.Problems()) problems.Add(std::move(problem));
  problems.ThrowIfAny();
  distorted_ = intrinsics_.distorted();
}

Eigen::Matrix<double, 3, 4> PinholeCamera::ProjectionMatrix() const {
  Eigen::Matrix<double, 3, 4> Rt;
  Rt.leftCols<3>() = X_CW_.linear();
  Rt.col(3) = X_CW_.translation();
  return intrinsics_.K() * Rt;
}

Eigen::Vector2d PinholeCamera::ProjectFromCamera(const Eigen::Vector3d& p_CQ) const {
  return {intrinsics_.fx * p_CQ.x() / p_CQ.z() + intrinsics_.cx,
          intrinsics_.fy * p_CQ.y() / p_CQ.z() + intrinsics_.cy};
}

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p_WQ, double* depth_m) const {
  const Eigen::Vector3d p_CQ = X_CW_ * p_WQ;
  if (depth_m != nullptr) *depth_m = p_CQ.z();
  return ProjectFromCamera(p_CQ);
}

Eigen::Vector3d PinholeCamera::UnprojectToCamera(const Eigen::Vector2d& uv, double depth_m) const {
  return {(uv.x() - intrinsics_.cx) / intrinsics_.fx * depth_m,
          (uv.y() - intrinsics_.cy) / intrinsics_.fy * depth_m, depth_m};
}

Eigen::Vector3d PinholeCamera::Unproject(const Eigen::Vector2d& uv, double depth_m) const {
  return X_WC_ * UnprojectToCamera(uv, depth_m);
}

Eigen::Vector3d PinholeCamera::RayDirection(const Eigen::Vector2d& uv) const {
  return (X_WC_.linear() * UnprojectToCamera(uv, 1.0)).normalized();
}

Eigen::Vector2d PinholeCamera::ImagePointFromCamera(const Eigen::Vector3d& p_CQ) const {
  if (!distorted_) return ProjectFromCamera(p_CQ);
  // OpenCV's model (calib3d, "Detailed description"), in its coefficient order.
  const std::vector<double>& d = intrinsics_.distortion;
  const auto k = [&](std::size_t i) { return i < d.size() ? d[i] : 0.0; };
  const double x = p_CQ.x() / p_CQ.z();
  const double y = p_CQ.y() / p_CQ.z();
  const double r2 = x * x + y * y;
  const double radial = (1 + r2 * (k(0) + r2 * (k(1) + r2 * k(4)))) / (1 + r2 * (k(5) + r2 * (k(6) + r2 * k(7))));
  const double xd = x * radial + 2 * k(2) * x * y + k(3) * (r2 + 2 * x * x);
  const double yd = y * radial + k(2) * (r2 + 2 * y * y) + 2 * k(3) * x * y;
  return {intrinsics_.fx * xd + intrinsics_.cx, intrinsics_.fy * yd + intrinsics_.cy};
}

Eigen::Vector2d PinholeCamera::ProjectToImage(const Eigen::Vector3d& p_WQ, double* depth_m) const {
  const Eigen::Vector3d p_CQ = X_CW_ * p_WQ;
  if (depth_m != nullptr) *depth_m = p_CQ.z();
  return ImagePointFromCamera(p_CQ);
}

namespace {

// The lens model inverted for points of the real image (N x 1, CV_64FC2) to rays (x/z, y/z).
cv::Mat UndistortToRays(const CameraIntrinsics& k, const cv::Mat& pixels) {
  cv::Mat K;
  cv::eigen2cv(k.K(), K);
  const cv::Mat D(k.distortion, /*copyData=*/true);
  cv::Mat rays;
  cv::undistortPoints(pixels, rays, K, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  return rays;
}

}  // namespace

Eigen::Vector2d PinholeCamera::ImageRay(const Eigen::Vector2d& uv) const {
  if (!intrinsics_.distorted()) {
    return {(uv.x() - intrinsics_.cx) / intrinsics_.fx, (uv.y() - intrinsics_.cy) / intrinsics_.fy};
  }
  cv::Mat pixel(1, 1, CV_64FC2);
  pixel.at<cv::Vec2d>(0) = cv::Vec2d(uv.x(), uv.y());
  const cv::Vec2d r = UndistortToRays(intrinsics_, pixel).at<cv::Vec2d>(0);
  return {r[0], r[1]};
}

cv::Mat PinholeCamera::ImageRays() const {
  const int w = intrinsics_.width;
  const int h = intrinsics_.height;
  cv::Mat pixels(h * w, 1, CV_64FC2);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) pixels.at<cv::Vec2d>(v * w + u) = cv::Vec2d(u, v);
  }
  cv::Mat rays;
  if (intrinsics_.distorted()) {
    rays = UndistortToRays(intrinsics_, pixels);
  } else {
    rays.create(h * w, 1, CV_64FC2);
    for (int i = 0; i < h * w; ++i) {
      const cv::Vec2d p = pixels.at<cv::Vec2d>(i);
      rays.at<cv::Vec2d>(i) = {(p[0] - intrinsics_.cx) / intrinsics_.fx, (p[1] - intrinsics_.cy) / intrinsics_.fy};
    }
  }
  cv::Mat out;
  rays.reshape(2, h).convertTo(out, CV_32FC2);
  return out;
}

bool PinholeCamera::Contains(const Eigen::Vector2d& uv) const {
  return uv.x() >= -0.5 && uv.x() < intrinsics_.width - 0.5 && uv.y() >= -0.5 &&
         uv.y() < intrinsics_.height - 0.5;
}

void PinholeCamera::UndistortImage(const cv::Mat& distorted, cv::Mat* undistorted) const {
  HALFDR_CHECK(undistorted != nullptr);
  if (distorted.cols != intrinsics_.width || distorted.rows != intrinsics_.height) {
    throw InputError("image of " + std::to_string(distorted.cols) + "x" +
                     std::to_string(distorted.rows) + " pixels given to a camera of " +
                     std::to_string(intrinsics_.width) + "x" +
                     std::to_string(intrinsics_.height));
  }
  bool any = false;
  for (double k : intrinsics_.distortion) any = any || k != 0.0;
  if (!any) {
    distorted.copyTo(*undistorted);
    return;
  }
  cv::Mat K;
  cv::eigen2cv(intrinsics_.K(), K);
  const cv::Mat D(intrinsics_.distortion, /*copyData=*/true);
  // Depth must not be blended across edges, so 16-bit images are resampled nearest.
  const int interpolation = distorted.depth() == CV_16U ? cv::INTER_NEAREST : cv::INTER_LINEAR;
  cv::Mat map1, map2;
  cv::initUndistortRectifyMap(K, D, cv::Mat(), K, distorted.size(), CV_32FC1, map1, map2);
  cv::remap(distorted, *undistorted, map1, map2, interpolation, cv::BORDER_CONSTANT);
}

}  // namespace halfdr
