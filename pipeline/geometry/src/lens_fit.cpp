// One camera's lens model fitted to a board's corners (lens_fit.h; docs/method.md#calibration).

#include "lens_fit.h"

#include <array>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include "halfdr/common/error.h"

namespace halfdr {
namespace lens_fit {

std::vector<cv::Point3f> BoardPoints(const Checkerboard& board) {
  std::vector<cv::Point3f> points;
  for (int r = 0; r < board.inner_rows; ++r) {
    for (int c = 0; c < board.inner_cols; ++c) {
      points.emplace_back(static_cast<float>(c * board.square_m), static_cast<float>(r * board.square_m), 0.0f);
    }
  }
  return points;
}

LensFit FitLens(const std::vector<std::vector<cv::Point3f>>& object, const std::vector<std::vector<cv::Point2f>>& image,
                cv::Size size, cv::Mat* K, cv::Mat* D, std::vector<cv::Mat>* rvecs, std::vector<cv::Mat>* tvecs) {
  struct Term {
    const char* name;
    int flag;
    std::array<int, 2> coefficients;  // in D (k1 k2 p1 p2 k3); the second -1 when one
    std::array<int, 2> deviations;    // in the deviations (fx fy cx cy k1 k2 p1 p2 k3)
  };
  static constexpr std::array<Term, 4> kTerms = {{{"k3", cv::CALIB_FIX_K3, {4, -1}, {8, -1}},
                                                  {"p1 p2", cv::CALIB_ZERO_TANGENT_DIST, {2, 3}, {6, 7}},
                                                  {"k2", cv::CALIB_FIX_K2, {1, -1}, {5, -1}},
                                                  {"k1", cv::CALIB_FIX_K1, {0, -1}, {4, -1}}}};
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-9);
  LensFit fit;
  int& flags = fit.flags;
  *K = cv::Mat::eye(3, 3, CV_64F);
  *D = cv::Mat::zeros(5, 1, CV_64F);
  for (std::size_t step = 0; step <= kTerms.size(); ++step) {
    cv::Mat deviations, extrinsic_deviations, per_view;
    // The first fit starts from OpenCV's own initial guess; each later one from the fit
    // before it with the zeroed coefficients at zero (warm start: the same minimum, found
    // in a few iterations instead of from the start).
    const int warm = step > 0 ? cv::CALIB_USE_INTRINSIC_GUESS : 0;
    fit.rms_px = cv::calibrateCamera(object, image, size, *K, *D, *rvecs, *tvecs, deviations, extrinsic_deviations, per_view,
                                     flags | warm | kCalibrationSolver, criteria);
    if (step == kTerms.size()) break;
    const Term& term = kTerms[step];
    bool insignificant = true;
    for (int i = 0; i < 2; ++i) {
      if (term.coefficients[i] < 0) continue;
      insignificant = insignificant && std::abs(D->at<double>(term.coefficients[i])) <= 2.0 * deviations.at<double>(term.deviations[i]);
    }
    if (!insignificant) break;  // the lower orders stay
    flags |= term.flag;
    for (int c : term.coefficients) {
      if (c >= 0) D->at<double>(c) = 0.0;
    }
    fit.fixed += (fit.fixed.empty() ? "" : ", ") + std::string(term.name);
  }
  return fit;
}

void SetIntrinsics(const cv::Mat& K, const cv::Mat& D, CameraIntrinsics* k) {
  k->fx = K.at<double>(0, 0);
  k->fy = K.at<double>(1, 1);
  k->cx = K.at<double>(0, 2);
  k->cy = K.at<double>(1, 2);
  k->distortion.assign(D.begin<double>(), D.end<double>());
}

}  // namespace lens_fit

LensCalibration CalibrateLens(const Checkerboard& board, const std::vector<std::vector<Eigen::Vector2d>>& corners_px,
                              int width, int height) {
  ProblemList problems;
  for (std::string& problem : board.Problems()) problems.Add(std::move(problem));
  const std::size_t corners = static_cast<std::size_t>(board.inner_cols) * static_cast<std::size_t>(board.inner_rows);
  if (corners_px.size() < static_cast<std::size_t>(lens_fit::kMinViews)) {
    problems.Add("calibrate lens: " + std::to_string(corners_px.size()) + " views; calibration needs at least " +
                 std::to_string(lens_fit::kMinViews));
  }
  for (std::size_t i = 0; i < corners_px.size(); ++i) {
    if (corners_px[i].size() == corners) continue;
    problems.Add("calibrate lens: view " + std::to_string(i) + " has " + std::to_string(corners_px[i].size()) +
                 " corners; the " + std::to_string(board.inner_cols) + "x" + std::to_string(board.inner_rows) + " board has " +
                 std::to_string(corners));
  }
  problems.ThrowIfAny();
  const std::vector<std::vector<cv::Point3f>> object(corners_px.size(), lens_fit::BoardPoints(board));
  std::vector<std::vector<cv::Point2f>> image;
  for (const std::vector<Eigen::Vector2d>& view : corners_px) {
    std::vector<cv::Point2f>& points = image.emplace_back();
    for (const Eigen::Vector2d& p : view) points.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  }
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  const lens_fit::LensFit fit = lens_fit::FitLens(object, image, cv::Size(width, height), &K, &D, &rvecs, &tvecs);
  LensCalibration out;
  out.intrinsics.width = width;
  out.intrinsics.height = height;
  lens_fit::SetIntrinsics(K, D, &out.intrinsics);
  out.rms_px = fit.rms_px;
  out.zeroed = fit.fixed;
  return out;
}

}  // namespace halfdr
