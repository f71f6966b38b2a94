#pragma once

// The parts of a calibration shared by the lens fit of one camera (CalibrateLens) and the
// rig's (CalibrateRig): the board's corners and OpenCV's fit of one camera's lens
// (docs/method.md#calibration).

#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "halfdr/geometry/calibration.h"

namespace halfdr::lens_fit {

constexpr int kMinViews = 4;            // calibrateCamera with five distortion coefficients

// Each Levenberg-Marquardt step of calibrateCamera and stereoCalibrate solves the damped
// normal equations (18 + 6 x views unknowns for one camera) by LU rather than OpenCV's
// default SVD: damped, they are symmetric positive definite, so LU finds the same step,
// and the SVD of a 738 x 738 matrix per step was most of a 120-view calibration's time.
constexpr int kCalibrationSolver = cv::CALIB_USE_LU;

// The board's inner corners in its own frame, row by row (metres, z = 0).
std::vector<cv::Point3f> BoardPoints(const Checkerboard& board);

// The lens model fitted to one camera's views. All five coefficients are fitted first;
// then, highest order first (k3, p1 with p2, k2, k1), a coefficient that is not
// significant (within twice its standard deviation of zero) is set to zero and the rest
// fitted again. An insignificant coefficient only trades against the principal point and
// the others, and costs the relative rotations their accuracy
// (docs/method.md#calibration).
struct LensFit {
  double rms_px = 0;
  int flags = 0;      // the calib3d flags that hold the zeroed coefficients
  std::string fixed;  // such as "k3, p1 p2", or empty
};

LensFit FitLens(const std::vector<std::vector<cv::Point3f>>& object, const std::vector<std::vector<cv::Point2f>>& image,
                cv::Size size, cv::Mat* K, cv::Mat* D, std::vector<cv::Mat>* rvecs, std::vector<cv::Mat>* tvecs);

// K and D as the camera's intrinsics (the size is left as it is).
void SetIntrinsics(const cv::Mat& K, const cv::Mat& D, CameraIntrinsics* k);

}  // namespace halfdr::lens_fit
