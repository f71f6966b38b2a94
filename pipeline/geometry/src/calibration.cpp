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
#include "halfdr/common/images.h"
#include "halfdr/geometry/pose.h"
#include "lens_fit.h"

namespace halfdr {

namespace fs = std::filesystem;

namespace {

using lens_fit::BoardPoints;
using lens_fit::FitLens;
using lens_fit::kCalibrationSolver;
using lens_fit::kMinViews;
using lens_fit::LensFit;
using lens_fit::SetIntrinsics;

constexpr double kFrontalDeg = 10.0;    // views all nearer frontal than this: f is poorly determined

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

// One image of one view, and what was found in it.
struct Image {
  std::size_t view;
  CameraRole role;
  std::filesystem::path file;
  cv::Size size;
  std::string error;  // why the image could not be read (ReadImage's message), else empty
};

void FindCorners(cv::Size pattern, Image* image, std::vector<PerCamera<Found>>* found) {
  cv::Mat gray;
  try {
    gray = ReadImage(image->file, cv::IMREAD_GRAYSCALE, "a view of the board (PNG)");
  } catch (const InputError& e) {
    image->error = e.what();  // thrown, in view order, once every view is read
    return;
  }
  image->size = gray.size();
  Found& f = (*found)[image->view][image->role];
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
  for (const std::string& line : lens_notes) text += "lens: " + line + "\n";
  for (const std::string& line : skipped) text += "skipped: " + line + "\n";
  for (const std::string& line : warnings) text += "warning: " + line + "\n";
  return text;
}

RigErrors CompareRigs(const Rig& estimate, const Rig& truth) {
  RigErrors errors;
  for (CameraRole role : kCameraRoles) {
    if (estimate.has(role) != truth.has(role)) {
      throw InputError(std::string("comparing rigs: the ") + ToString(role) + " camera is in one rig but not the other");
    }
    errors.present[role] = truth.has(role);
    if (!truth.has(role)) continue;
    const CameraIntrinsics& e = estimate.camera(role).intrinsics();
    const CameraIntrinsics& t = truth.camera(role).intrinsics();
    errors.focal_rel[role] = std::max(std::abs(e.fx - t.fx) / t.fx, std::abs(e.fy - t.fy) / t.fy);
    errors.principal_px[role] = std::hypot(e.cx - t.cx, e.cy - t.cy);
  }
  for (CameraRole role : kSideRoles) {
    if (!truth.has(role)) continue;
    const int s = role == CameraRole::kLeft ? 0 : 1;
    const Eigen::Isometry3d X_CS_e = estimate.center().X_WC().inverse() * estimate.camera(role).X_WC();
    const Eigen::Isometry3d X_CS_t = truth.center().X_WC().inverse() * truth.camera(role).X_WC();
    errors.rotation_deg[s] = Eigen::AngleAxisd(X_CS_e.linear() * X_CS_t.linear().transpose()).angle() * kDegPerRad;
    errors.translation_mm[s] = (X_CS_e.translation() - X_CS_t.translation()).norm() * 1e3;
  }
  const Eigen::Isometry3d& X_WC_e = estimate.center().X_WC();
  const Eigen::Isometry3d& X_WC_t = truth.center().X_WC();
  errors.world_rotation_deg = Eigen::AngleAxisd(X_WC_e.linear() * X_WC_t.linear().transpose()).angle() * kDegPerRad;
  errors.world_translation_mm = (X_WC_e.translation() - X_WC_t.translation()).norm() * 1e3;
  return errors;
}

std::string RigErrors::ToString() const {
  std::string text;
  for (CameraRole role : kCameraRoles) {
    if (!present[role]) continue;
    text += std::string(halfdr::ToString(role)) + ": focal length off by " + FormatFixed(focal_rel[role] * 100, 3) +
            " %, principal point by " + FormatFixed(principal_px[role], 2) + " px\n";
  }
  for (int s = 0; s < 2; ++s) {
    if (!present[kSideRoles[static_cast<std::size_t>(s)]]) continue;
    text += std::string(s == 0 ? "left" : "right") + " against the center: rotation off by " + FormatFixed(rotation_deg[s], 3) +
            " deg, translation by " + FormatFixed(translation_mm[s], 2) + " mm\n";
  }
  text += "center in the world: rotation off by " + FormatFixed(world_rotation_deg, 3) + " deg, translation by " +
          FormatFixed(world_translation_mm, 2) + " mm\n";
  return text;
}

namespace {

// What CalibrateRig has found so far, stage by stage.
struct Fit {
  std::vector<PerCamera<Found>> found;  // per view
  PerCamera<cv::Size> size;             // empty: no images of that camera
  PerCamera<cv::Mat> K, D;
  PerCamera<bool> present = PerCamera<bool>::Filled(false);
  PerCamera<int> lens_flags{};
  PerCamera<CameraIntrinsics> intrinsics;
  PerCamera<Eigen::Isometry3d> X_CcK = PerCamera<Eigen::Isometry3d>::Filled(Eigen::Isometry3d::Identity());
};

// The corners per view and camera, the images in parallel; then, in view order, the image
// size per camera (all of one size) and the images skipped.
void FindAllCorners(const std::vector<fs::path>& views, const cv::Size& pattern, Fit* fit, CalibrationReport* report) {
  std::vector<Image> images;
  for (std::size_t i = 0; i < views.size(); ++i) {
    for (CameraRole role : kCameraRoles) {
      const fs::path file = views[i] / (std::string(ToString(role)) + ".png");
      if (fs::is_regular_file(file)) images.push_back({i, role, file, {}, {}});
    }
  }
  std::vector<PerCamera<Found>>& found = fit->found;
  found.assign(views.size(), PerCamera<Found>{});
  cv::parallel_for_(cv::Range(0, static_cast<int>(images.size())), [&](const cv::Range& range) {
    for (int n = range.start; n < range.end; ++n) FindCorners(pattern, &images[static_cast<std::size_t>(n)], &found);
  });
  PerCamera<cv::Size>& size = fit->size;
  PerCamera<fs::path> size_from;
  for (const Image& image : images) {
    if (!image.error.empty()) throw InputError(image.error);
    if (size[image.role].empty()) {
      size[image.role] = image.size;
      size_from[image.role] = image.file;
    } else if (image.size != size[image.role]) {
      throw InputError(image.file.string() + ": " + std::to_string(image.size.width) + "x" + std::to_string(image.size.height) +
                       " pixels, but " + size_from[image.role].string() + " is " + std::to_string(size[image.role].width) + "x" +
                       std::to_string(size[image.role].height) + "; one camera's images must have one size");
    }
    if (!found[image.view][image.role].found) {
      report->skipped.push_back(image.file.string() + ": the " + std::to_string(pattern.width) + "x" +
                                std::to_string(pattern.height) + " board was not found");
    }
  }
  if (size.center().empty()) throw InputError("calibrate: no center.png in any view; the center camera is needed");
}

// Each camera's intrinsics and lens from its own views, the cameras in parallel.
void FitIntrinsics(const std::vector<cv::Point3f>& board_points, Fit* fit, CalibrationReport* report) {
  PerCamera<std::vector<std::vector<cv::Point3f>>> object;
  PerCamera<std::vector<std::vector<cv::Point2f>>> image;
  std::vector<CameraRole> roles;  // the cameras with images
  for (CameraRole role : kCameraRoles) {
    if (fit->size[role].empty()) continue;
    for (std::size_t i = 0; i < fit->found.size(); ++i) {
      if (!fit->found[i][role].found) continue;
      object[role].push_back(board_points);
      image[role].push_back(fit->found[i][role].corners);
    }
    const int n = static_cast<int>(image[role].size());
    if (n < kMinViews) {
      throw InputError("calibrate: the " + std::string(ToString(role)) + " camera found the board in " + std::to_string(n) +
                       " views; calibration needs at least " + std::to_string(kMinViews) + " (" +
                       std::to_string(kMinViews - n) + " more)");
    }
    roles.push_back(role);
  }
  PerCamera<LensFit> fits;
  PerCamera<std::vector<cv::Mat>> rvecs, tvecs;
  cv::parallel_for_(cv::Range(0, static_cast<int>(roles.size())), [&](const cv::Range& range) {
    for (int r = range.start; r < range.end; ++r) {
      const CameraRole role = roles[static_cast<std::size_t>(r)];
      fits[role] = FitLens(object[role], image[role], fit->size[role], &fit->K[role], &fit->D[role], &rvecs[role], &tvecs[role]);
    }
  });
  for (CameraRole role : roles) {
    const int n = static_cast<int>(image[role].size());
    const LensFit& lens = fits[role];
    report->rms_px[role] = lens.rms_px;
    fit->lens_flags[role] = lens.flags;
    if (!lens.fixed.empty()) {
      report->lens_notes.push_back(std::string(ToString(role)) + " camera: " + lens.fixed +
                                   " set to zero (within twice their standard deviation of it)");
    }
    report->views_used[role] = n;
    fit->present[role] = true;
    double most_tilted_deg = 0;
    for (int v = 0; v < n; ++v) {
      const Eigen::Isometry3d X_CBoard =
          PoseFromRvecTvec(rvecs[role][static_cast<std::size_t>(v)], tvecs[role][static_cast<std::size_t>(v)]);
      const double tilt = std::acos(std::clamp(std::abs(X_CBoard.linear()(2, 2)), 0.0, 1.0)) * kDegPerRad;
      most_tilted_deg = std::max(most_tilted_deg, tilt);
    }
    if (most_tilted_deg < kFrontalDeg) {
      report->warnings.push_back(std::string(ToString(role)) + " camera: every view of the board is within " +
                                 FormatFixed(kFrontalDeg, 0) + " degrees of facing it (at most " + FormatFixed(most_tilted_deg, 1) +
                                 "); the focal length is poorly determined: tilt the board up to 45 degrees");
    }
    fit->intrinsics[role].width = fit->size[role].width;
    fit->intrinsics[role].height = fit->size[role].height;
  }
}

// The side cameras relative to the center: x_S = R x_C + T. Each pair is first fitted
// with both cameras' intrinsics free (from their own fits): a principal point that one
// camera's fit leaves a fraction of a pixel off trades against the relative rotation,
// and only the pair's common views tell them apart. The center's intrinsics are then
// the mean of its pairs' (the whole center image serves both), and each pair's pose is
// fitted again with all intrinsics held (docs/method.md#calibration).
void FitPairs(const std::vector<cv::Point3f>& board_points, Fit* fit, CalibrationReport* report) {
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-9);
  struct Pair {
    std::vector<std::vector<cv::Point3f>> object;
    std::vector<std::vector<cv::Point2f>> center_points, side_points;
  };
  PerCamera<cv::Mat>& K = fit->K;
  PerCamera<cv::Mat>& D = fit->D;
  PerCamera<Pair> pairs;
  PerCamera<cv::Mat> center_K, center_D;  // the center's intrinsics as each pair fits them
  for (CameraRole role : kSideRoles) {
    if (!fit->present[role]) continue;
    Pair& pair = pairs[role];
    for (const PerCamera<Found>& view : fit->found) {
      if (!view.center().found || !view[role].found) continue;
      pair.object.push_back(board_points);
      pair.center_points.push_back(view.center().corners);
      pair.side_points.push_back(view[role].corners);
    }
    if (pair.object.empty()) {
      throw InputError("calibrate: no view shows the board to both the center and the " + std::string(ToString(role)) +
                       " camera; at least 1 is needed");
    }
    center_K[role] = K.center().clone();
    center_D[role] = D.center().clone();
    cv::Mat R, T, E, F;
    // A coefficient stays zero where both cameras' own fits set it so.
    const int flags = cv::CALIB_USE_INTRINSIC_GUESS | kCalibrationSolver | (fit->lens_flags.center() & fit->lens_flags[role]);
    cv::stereoCalibrate(pair.object, pair.center_points, pair.side_points, center_K[role], center_D[role], K[role], D[role],
                        fit->size.center(), R, T, E, F, flags, criteria);
  }
  int pair_count = 0;
  cv::Mat mean_K = cv::Mat::zeros(3, 3, CV_64F), mean_D = cv::Mat::zeros(5, 1, CV_64F);
  for (CameraRole role : kSideRoles) {
    if (center_K[role].empty()) continue;
    mean_K += center_K[role];
    mean_D += center_D[role];
    ++pair_count;
  }
  if (pair_count > 0) {
    K.center() = mean_K / pair_count;
    D.center() = mean_D / pair_count;
  }
  for (CameraRole role : kSideRoles) {
    if (!fit->present[role]) continue;
    const Pair& pair = pairs[role];
    const int s = role == CameraRole::kLeft ? 0 : 1;
    cv::Mat R, T, E, F;
    report->pair_rms_px[s] = cv::stereoCalibrate(pair.object, pair.center_points, pair.side_points, K.center(), D.center(),
                                                 K[role], D[role], fit->size.center(), R, T, E, F,
                                                 cv::CALIB_FIX_INTRINSIC | kCalibrationSolver, criteria);
    report->pair_views[s] = static_cast<int>(pair.object.size());
    cv::Mat rvec;
    cv::Rodrigues(R, rvec);
    fit->X_CcK[role] = PoseFromRvecTvec(rvec, T).inverse();  // [R | T] is X_SC
  }
}

// The world pose of the center camera, as the options ask for it.
Eigen::Isometry3d CenterInWorld(const std::vector<fs::path>& views, const std::vector<cv::Point3f>& board_points,
                                const CalibrationOptions& options, const Fit& fit, CalibrationReport* report) {
  if (options.keep_world_from) {
    report->world_from = "kept from the given rig's center camera";
    return options.keep_world_from->center().X_WC();
  }
  if (options.world_view.empty()) {
    report->world_from = "none given: the center camera's optical frame is the world (give --keep-world RIG or --world-view)";
    return Eigen::Isometry3d::Identity();
  }
  const auto it = std::find_if(views.begin(), views.end(), [&](const fs::path& p) { return p.filename() == options.world_view; });
  if (it == views.end()) throw InputError("calibrate: no view named \"" + options.world_view + "\" (the world view)");
  const std::size_t i = static_cast<std::size_t>(it - views.begin());
  if (!fit.found[i].center().found) {
    throw InputError("calibrate: the world view \"" + options.world_view + "\": the center camera does not see the board");
  }
  cv::Mat rvec, tvec;
  cv::solvePnP(board_points, fit.found[i].center().corners, fit.K.center(), fit.D.center(), rvec, tvec);
  report->world_from = "the board in view \"" + options.world_view + "\" at its given pose";
  return options.X_WBoard * PoseFromRvecTvec(rvec, tvec).inverse();
}

}  // namespace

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
  Fit fit;
  FindAllCorners(views, pattern, &fit, &report);
  FitIntrinsics(board_points, &fit, &report);
  FitPairs(board_points, &fit, &report);
  for (CameraRole role : kCameraRoles) {
    if (fit.present[role]) SetIntrinsics(fit.K[role], fit.D[role], &fit.intrinsics[role]);
  }
  const Eigen::Isometry3d X_WCc = CenterInWorld(views, board_points, options, fit, &report);
  PerCamera<Eigen::Isometry3d> X_WC;
  for (CameraRole role : kCameraRoles) X_WC[role] = X_WCc * fit.X_CcK[role];
  report.rig = Rig::FromOptical(fit.intrinsics, X_WC, fit.present);
  return report;
}

}  // namespace halfdr
