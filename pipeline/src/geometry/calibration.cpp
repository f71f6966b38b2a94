// Calibrating a rig from checkerboard images (calibration.h; docs/method.md#calibration).

#include "halfdr/geometry/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"

namespace halfdr {

namespace fs = std::filesystem;

namespace {

constexpr int kMinViews = 4;            // calibrateCamera with five distortion coefficients
constexpr double kFrontalDeg = 10.0;    // views all nearer frontal than this: f is poorly determined
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

std::vector<cv::Point3f> BoardPoints(const Checkerboard& board) {
  std::vector<cv::Point3f> points;
  for (int r = 0; r < board.inner_rows; ++r) {
    for (int c = 0; c < board.inner_cols; ++c) {
      points.emplace_back(static_cast<float>(c * board.square_m), static_cast<float>(r * board.square_m), 0.0f);
    }
  }
  return points;
}

// The board's corners in one image, or none.
struct Found {
  bool found = false;
  std::vector<cv::Point2f> corners;
};

Eigen::Isometry3d PoseFromRvecTvec(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d R_e;
  Eigen::Vector3d t_e;
  cv::cv2eigen(R, R_e);
  cv::cv2eigen(tvec, t_e);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_e;
  X.translation() = t_e;
  return X;
}

}  // namespace

std::vector<std::string> Checkerboard::Problems() const {
  std::vector<std::string> problems;
  if (inner_cols < 3 || inner_rows < 3) {
    problems.push_back("board: " + std::to_string(inner_cols) + "x" + std::to_string(inner_rows) +
                       " inner corners; expected at least 3x3");
  }
  if (inner_cols == inner_rows) {
    problems.push_back("board: " + std::to_string(inner_cols) + "x" + std::to_string(inner_rows) +
                       " inner corners; a square board's orientation is ambiguous, expected different counts");
  }
  if (!(square_m > 0 && std::isfinite(square_m))) problems.push_back("board: square of " + FormatNumber(square_m) + " m; expected a positive size");
  return problems;
}

void ParseBoardSize(const std::string& text, Checkerboard* board) {
  int cols = 0, rows = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) != 3 || (x != 'x' && x != 'X')) {
    throw InputError("--board \"" + text + "\": expected the inner corners as COLSxROWS, such as 9x6");
  }
  board->inner_cols = cols;
  board->inner_rows = rows;
}

std::vector<fs::path> FindCalibrationViews(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": no such directory (expected one subdirectory per view)");
  std::vector<fs::path> views;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (!entry.is_directory()) continue;
    for (CameraRole role : kCameraRoles) {
      if (fs::is_regular_file(entry.path() / (std::string(ToString(role)) + ".png"))) {
        views.push_back(entry.path());
        break;
      }
    }
  }
  std::sort(views.begin(), views.end());
  if (views.empty()) {
    throw InputError(dir.string() + ": no views (expected subdirectories holding left.png, center.png, right.png)");
  }
  return views;
}

std::string CalibrationReport::ToString() const {
  std::string text;
  for (CameraRole role : kCameraRoles) {
    if (!rig.has(role)) continue;
    const CameraIntrinsics& k = rig.camera(role).intrinsics();
    text += std::string(halfdr::ToString(role)) + ": " + std::to_string(views_used[role]) + " views, RMS " +
            FormatFixed(rms_px[role], 3) + " px; fx " + FormatFixed(k.fx, 2) + " fy " + FormatFixed(k.fy, 2) + " cx " + FormatFixed(k.cx, 2) +
            " cy " + FormatFixed(k.cy, 2) + "; k1 " + FormatFixed(k.distortion.size() > 0 ? k.distortion[0] : 0, 4) + " k2 " +
            FormatFixed(k.distortion.size() > 1 ? k.distortion[1] : 0, 4) + "\n";
  }
  for (int s = 0; s < 2; ++s) {
    if (pair_views[s] == 0) continue;
    text += std::string(s == 0 ? "left" : "right") + "-center pair: " + std::to_string(pair_views[s]) + " views, RMS " +
            FormatFixed(pair_rms_px[s], 3) + " px\n";
  }
  text += "world pose: " + world_from + "\n";
  for (const std::string& line : skipped) text += "skipped: " + line + "\n";
  for (const std::string& line : warnings) text += "warning: " + line + "\n";
  return text;
}

CalibrationReport CalibrateRig(const std::vector<fs::path>& views, const CalibrationOptions& options) {
  ProblemList board_problems;
  for (std::string& problem : options.board.Problems()) board_problems.Add(std::move(problem));
  board_problems.ThrowIfAny();
  if (options.keep_world_from && !options.world_view.empty()) {
    throw InputError("calibrate: give the world pose one way: a rig to keep it from, or a world view with the board's pose");
  }
  CalibrationReport report;
  const cv::Size pattern(options.board.inner_cols, options.board.inner_rows);
  const std::vector<cv::Point3f> board_points = BoardPoints(options.board);

  // Corners per view and camera; the image size per camera (all of one size).
  std::vector<PerCamera<Found>> found(views.size());
  PerCamera<cv::Size> size;
  PerCamera<fs::path> size_from;
  for (std::size_t i = 0; i < views.size(); ++i) {
    for (CameraRole role : kCameraRoles) {
      const fs::path file = views[i] / (std::string(ToString(role)) + ".png");
      if (!fs::is_regular_file(file)) continue;
      const cv::Mat gray = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
      if (gray.empty()) throw InputError(file.string() + ": cannot read the image (expected a PNG)");
      if (size[role].empty()) {
        size[role] = gray.size();
        size_from[role] = file;
      } else if (gray.size() != size[role]) {
        throw InputError(file.string() + ": " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) + " pixels, but " +
                         size_from[role].string() + " is " + std::to_string(size[role].width) + "x" +
                         std::to_string(size[role].height) + "; one camera's images must have one size");
      }
      Found& f = found[i][role];
      f.found = cv::findChessboardCornersSB(gray, pattern, f.corners, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_ACCURACY);
      // A board with an even and an odd count of corners may be found from either end; the
      // corner nearest the image's top left comes first, so that the cameras of one view
      // agree on which corner is which.
      if (f.found && f.corners.front().x + f.corners.front().y > f.corners.back().x + f.corners.back().y) {
        std::reverse(f.corners.begin(), f.corners.end());
      }
      // Refined on the image's gradients, over a window of 0.4 of the nearest corners'
      // spacing (most of a square, never a neighbouring corner).
      if (f.found) {
        double spacing = 1e9;
        for (std::size_t c = 0; c + 1 < f.corners.size(); ++c) {
          if ((c + 1) % static_cast<std::size_t>(pattern.width) == 0) continue;
          spacing = std::min(spacing, static_cast<double>(cv::norm(f.corners[c + 1] - f.corners[c])));
        }
        const int half = std::clamp(static_cast<int>(0.4 * spacing), 2, 10);
        cv::cornerSubPix(gray, f.corners, {half, half}, {-1, -1},
                         cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-4));
      }
      if (!f.found) {
        report.skipped.push_back(file.string() + ": the " + std::to_string(pattern.width) + "x" +
                                 std::to_string(pattern.height) + " board was not found");
      }
    }
  }
  if (size.center().empty()) throw InputError("calibrate: no center.png in any view; the center camera is needed");

  // Intrinsics per camera.
  PerCamera<CameraIntrinsics> intrinsics;
  PerCamera<cv::Mat> K, D;
  PerCamera<bool> present = PerCamera<bool>::Filled(false);
  PerCamera<std::vector<Eigen::Isometry3d>> X_CBoard;  // per used view
  PerCamera<std::vector<std::size_t>> used;
  for (CameraRole role : kCameraRoles) {
    if (size[role].empty()) continue;
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> image;
    for (std::size_t i = 0; i < views.size(); ++i) {
      if (!found[i][role].found) continue;
      object.push_back(board_points);
      image.push_back(found[i][role].corners);
      used[role].push_back(i);
    }
    const int n = static_cast<int>(image.size());
    if (n < kMinViews) {
      throw InputError("calibrate: the " + std::string(ToString(role)) + " camera found the board in " + std::to_string(n) +
                       " views; calibration needs at least " + std::to_string(kMinViews) + " (" +
                       std::to_string(kMinViews - n) + " more)");
    }
    std::vector<cv::Mat> rvecs, tvecs;
    K[role] = cv::Mat::eye(3, 3, CV_64F);
    D[role] = cv::Mat::zeros(5, 1, CV_64F);
    report.rms_px[role] = cv::calibrateCamera(object, image, size[role], K[role], D[role], rvecs, tvecs, 0,
                                              cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
    report.views_used[role] = n;
    present[role] = true;
    double most_tilted_deg = 0;
    for (int v = 0; v < n; ++v) {
      X_CBoard[role].push_back(PoseFromRvecTvec(rvecs[static_cast<std::size_t>(v)], tvecs[static_cast<std::size_t>(v)]));
      const double tilt = std::acos(std::clamp(std::abs(X_CBoard[role].back().linear()(2, 2)), 0.0, 1.0)) * kDegPerRad;
      most_tilted_deg = std::max(most_tilted_deg, tilt);
    }
    if (most_tilted_deg < kFrontalDeg) {
      report.warnings.push_back(std::string(ToString(role)) + " camera: every view of the board is within " +
                                FormatFixed(kFrontalDeg, 0) + " degrees of facing it (at most " + FormatFixed(most_tilted_deg, 1) +
                                "); the focal length is poorly determined: tilt the board up to 45 degrees");
    }
    CameraIntrinsics& k = intrinsics[role];
    k.width = size[role].width;
    k.height = size[role].height;
    k.fx = K[role].at<double>(0, 0);
    k.fy = K[role].at<double>(1, 1);
    k.cx = K[role].at<double>(0, 2);
    k.cy = K[role].at<double>(1, 2);
    k.distortion.assign(D[role].begin<double>(), D[role].end<double>());
  }

  // The side cameras relative to the center: x_S = R x_C + T.
  PerCamera<Eigen::Isometry3d> X_CcK = PerCamera<Eigen::Isometry3d>::Filled(Eigen::Isometry3d::Identity());
  for (CameraRole role : kSideRoles) {
    if (!present[role]) continue;
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> center_points, side_points;
    for (std::size_t i = 0; i < views.size(); ++i) {
      if (!found[i].center().found || !found[i][role].found) continue;
      object.push_back(board_points);
      center_points.push_back(found[i].center().corners);
      side_points.push_back(found[i][role].corners);
    }
    const int n = static_cast<int>(object.size());
    const int s = role == CameraRole::kLeft ? 0 : 1;
    if (n < 1) {
      throw InputError("calibrate: no view shows the board to both the center and the " + std::string(ToString(role)) +
                       " camera; at least 1 is needed");
    }
    cv::Mat R, T, E, F;
    report.pair_rms_px[s] = cv::stereoCalibrate(object, center_points, side_points, K.center(), D.center(), K[role], D[role],
                                                size.center(), R, T, E, F, cv::CALIB_FIX_INTRINSIC,
                                                cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
    report.pair_views[s] = n;
    cv::Mat rvec;
    cv::Rodrigues(R, rvec);
    X_CcK[role] = PoseFromRvecTvec(rvec, T).inverse();  // [R | T] is X_SC
  }

  // The world pose of the center camera.
  Eigen::Isometry3d X_WCc = Eigen::Isometry3d::Identity();
  if (options.keep_world_from) {
    X_WCc = options.keep_world_from->center().X_WC();
    report.world_from = "kept from the given rig's center camera";
  } else if (!options.world_view.empty()) {
    const auto it = std::find_if(views.begin(), views.end(), [&](const fs::path& p) { return p.filename() == options.world_view; });
    if (it == views.end()) throw InputError("calibrate: no view named \"" + options.world_view + "\" (the world view)");
    const std::size_t i = static_cast<std::size_t>(it - views.begin());
    if (!found[i].center().found) {
      throw InputError("calibrate: the world view \"" + options.world_view + "\": the center camera does not see the board");
    }
    cv::Mat rvec, tvec;
    cv::solvePnP(board_points, found[i].center().corners, K.center(), D.center(), rvec, tvec);
    X_WCc = options.X_WBoard * PoseFromRvecTvec(rvec, tvec).inverse();
    report.world_from = "the board in view \"" + options.world_view + "\" at its given pose";
  } else {
    report.world_from = "none given: the center camera's optical frame is the world (give --keep-world RIG or --world-view)";
  }
  PerCamera<Eigen::Isometry3d> X_WB = PerCamera<Eigen::Isometry3d>::Filled(Eigen::Isometry3d::Identity());
  for (CameraRole role : kCameraRoles) {
    Eigen::Isometry3d X_WC = X_WCc * X_CcK[role];
    X_WB[role] = X_WC;
    X_WB[role].linear() = X_WC.linear() * OpticalInBody().transpose();
    if (!present[role]) intrinsics[role] = intrinsics.center();
  }
  Rig rig(intrinsics, X_WB);
  for (CameraRole role : kSideRoles) {
    if (!present[role]) rig = rig.WithoutSide(role);
  }
  report.rig = rig;
  return report;
}

}  // namespace halfdr
