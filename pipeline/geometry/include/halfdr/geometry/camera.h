#pragma once

// Pinhole cameras and the conventions of halfdr, written once here and referred to
// everywhere else.
//
// Frames (Drake monogram notation: X_AB is the pose of frame B in frame A, p_AQ the
// position of point Q in A, R_AB a rotation; X_AC = X_AB * X_BC):
//   W  world, REP-103: x forward, y left, z up, metres. In the shipped scenes W is the
//      robot's base frame on the floor.
//   B  a sensor's body frame, REP-103 as well: x along the optical axis, y left, z up.
//      Rig files give this pose, because "pitched down 30 degrees" reads naturally there.
//   C  a camera's optical frame: x right, y down, z forward (along the optical axis).
//      X_BC is fixed (OpticalInBody()). The pipeline works in C.
//   Link frames come from the URDF (see robot_model.h).
//
// Pixels: (u, v) with u along the row (right), v down the column; (0, 0) is the center of
// the first pixel, so an image W pixels wide spans u in [-0.5, W - 0.5]. K is in pixels.
//
// Images:
//   color  8-bit, 3 channels. OpenCV images are BGR (cv::Mat CV_8UC3); OpenNI2 delivers
//          RGB888. Names and types say which.
//   depth  z in the camera frame (not range along the ray), millimetres, uint16
//          (CV_16UC1), 0 = no return (kNoDepth). As float metres the name says depth_m.
//
// Distortion coefficients are carried in OpenCV order (k1, k2, p1, p2[, k3[, k4, k5, k6]])
// (Brown-Conrady, with OpenCV's rational extension). Project and Unproject are the ideal
// pinhole model P = K [R | t], with [R | t] = X_CW; ProjectToImage and ImageRays are the
// camera's real image, lens included (docs/method.md#calibrated-rigs).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace cv {
class Mat;
}

namespace halfdr {

inline constexpr std::uint16_t kNoDepth = 0;

inline double DepthMmToM(std::uint16_t depth_mm) { return depth_mm * 1e-3; }
// Rounds to the nearest millimetre; depths outside (0, 65.535 m] become kNoDepth. Half up,
// which for positive depths is std::round without its library call (it runs for every pixel
// of every rendered image, so it is inline).
inline std::uint16_t DepthMToMm(double depth_m) {
  const double shifted_mm = depth_m * 1e3 + 0.5;
  if (!(shifted_mm >= 1.0 && shifted_mm < 65536.0)) return kNoDepth;
  return static_cast<std::uint16_t>(shifted_mm);
}

// R_BC: the optical frame C in the sensor body frame B (x fwd, y left, z up).
const Eigen::Matrix3d& OpticalInBody();

struct CameraIntrinsics {
  int width = 0;   // pixels
  int height = 0;  // pixels
  double fx = 0;   // pixels
  double fy = 0;   // pixels
  double cx = 0;   // pixels, u of the principal point
  double cy = 0;   // pixels, v of the principal point
  // OpenCV order; empty or all zero means none.
  std::vector<double> distortion;

  Eigen::Matrix3d K() const;
  // Whether any distortion coefficient is non-zero.
  bool distorted() const;
  // Problems with these values ("width (-13) should be positive"), none when valid.
  std::vector<std::string> Problems() const;
};

// A calibrated pinhole camera: intrinsics plus the pose X_WC of its optical frame.
class PinholeCamera {
 public:
  PinholeCamera() = default;
  // Throws InputError when the intrinsics are not valid.
  PinholeCamera(CameraIntrinsics intrinsics, const Eigen::Isometry3d& X_WC);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }
  const Eigen::Isometry3d& X_WC() const { return X_WC_; }
  const Eigen::Isometry3d& X_CW() const { return X_CW_; }
  Eigen::Vector3d p_WCo() const { return X_WC_.translation(); }  // optical center in W

  // P = K [R | t], the 3x4 matrix of eq. (1): m ~ P w for homogeneous world points w.
  Eigen::Matrix<double, 3, 4> ProjectionMatrix() const;

  // Pixel of a point given in the camera frame; z must be positive.
  Eigen::Vector2d ProjectFromCamera(const Eigen::Vector3d& p_CQ) const;
  // Pixel of a world point and its depth z in metres (negative when behind the camera).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_WQ, double* depth_m = nullptr) const;
  // The point at depth z (metres, along the optical axis) seen at pixel (u, v).
  Eigen::Vector3d UnprojectToCamera(const Eigen::Vector2d& uv, double depth_m) const;
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv, double depth_m) const;
  // Unit direction in W of the ray through pixel (u, v).
  Eigen::Vector3d RayDirection(const Eigen::Vector2d& uv) const;

  // The pixel of the real image (lens distortion applied) where a point given in the
  // camera frame appears; z must be positive. The same as ProjectFromCamera without
  // distortion.
  Eigen::Vector2d ImagePointFromCamera(const Eigen::Vector3d& p_CQ) const;
  // The same for a world point, with its depth z in metres.
  Eigen::Vector2d ProjectToImage(const Eigen::Vector3d& p_WQ, double* depth_m = nullptr) const;
  // The ray through a point (u, v) of the real image, as (x/z, y/z) in the camera frame.
  Eigen::Vector2d ImageRay(const Eigen::Vector2d& uv) const;
  // For every pixel of the real image, the ray through its center as (x/z, y/z) in the
  // camera frame (CV_32FC2, height x width): the lens model inverted to 1e-9 px.
  cv::Mat ImageRays() const;

  // True when (u, v) lies on the image, pixel centers from 0 to width-1 / height-1 with
  // half a pixel of border.
  bool Contains(const Eigen::Vector2d& uv) const;

  // Removes lens distortion from a real image (bilinear, same size and K). A no-op copy
  // when the camera has no distortion.
  void UndistortImage(const cv::Mat& distorted, cv::Mat* undistorted) const;

 private:
  CameraIntrinsics intrinsics_;
  bool distorted_ = false;  // intrinsics_.distorted(), kept: ImagePointFromCamera runs per pixel
  Eigen::Isometry3d X_WC_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_CW_ = Eigen::Isometry3d::Identity();  // kept: Project runs per pixel
};

}  // namespace halfdr
