#pragma once

// Calibrating a three-sensor rig from checkerboard images (docs/method.md#calibration):
// per camera its intrinsics (K and k1 k2 p1 p2 k3, OpenCV's calibrateCamera), the left and
// right cameras' poses relative to the center (stereoCalibrate with the intrinsics fixed),
// and the rig's pose in the world from a rig file whose center pose is kept, or from one
// view of the board at a known pose in the world.
//
// Image sets are directories, one per view of the board, each holding left.png,
// center.png and right.png (a camera's image may be missing from a view).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "halfdr/geometry/rig.h"

namespace halfdr {

// A checkerboard: its inner corners (where four squares meet) and the side of a square.
// Its frame: origin at the first inner corner, x along a row of corners, y along a column,
// z into the board (right-handed; the board's face looks along -z).
struct Checkerboard {
  int inner_cols = 9;
  int inner_rows = 6;
  double square_m = 0.04;
  // Problems with these values, none when valid.
  std::vector<std::string> Problems() const;
};

// Reads "COLSxROWS" (inner corners, e.g. 9x6); throws InputError naming the text otherwise.
void ParseBoardSize(const std::string& text, Checkerboard* board);

struct CalibrationOptions {
  Checkerboard board;
  // The world pose: the center camera's pose kept from this rig...
  std::optional<Rig> keep_world_from;
  // ... or the board's pose in the world (X_WBoard) in the view named world_view.
  std::string world_view;
  Eigen::Isometry3d X_WBoard = Eigen::Isometry3d::Identity();
};

struct CalibrationReport {
  Rig rig;
  PerCamera<double> rms_px{};       // reprojection RMS per camera (calibrateCamera)
  PerCamera<int> views_used{};      // views in which the board was found, per camera
  std::array<double, 2> pair_rms_px{};  // left-center and right-center (stereoCalibrate)
  std::array<int, 2> pair_views{};
  std::string world_from;               // how the world pose was found, for the output
  std::vector<std::string> lens_notes;  // lens coefficients set to zero, per camera
  std::vector<std::string> skipped;     // "view_003/right.png: the board was not found"
  std::vector<std::string> warnings;
  std::string ToString() const;         // several lines
};

// One camera's lens fitted to its views of the board: CalibrateRig's step after finding
// the corners, for inner corners found by other means. All five coefficients (k1 k2 p1 p2 k3) are
// fitted first; then, highest order first (k3, p1 with p2, k2, k1), one within twice its
// standard deviation of zero is set to zero and the rest fitted again, until the first
// significant one (docs/method.md#calibration).
struct LensCalibration {
  CameraIntrinsics intrinsics;  // K and the five coefficients, the zeroed ones exactly 0
  double rms_px = 0;            // reprojection RMS
  std::string zeroed;           // the coefficients set to zero, in that order ("k3, p1 p2"), or empty
};

// corners_px[view] holds the board's inner corners in that view's image, row by row from
// the board's origin (the order of the board frame's x, then y). Throws InputError for an
// invalid board, fewer than 4 views, or a view without every corner.
LensCalibration CalibrateLens(const Checkerboard& board, const std::vector<std::vector<Eigen::Vector2d>>& corners_px,
                              int width, int height);

// The views under a directory: its subdirectories that hold at least one of left.png,
// center.png, right.png, in name order. Throws InputError when there are none.
std::vector<std::filesystem::path> FindCalibrationViews(const std::filesystem::path& dir);

// How far a calibrated rig is from the true one: per camera the focal lengths' relative
// error and the principal point's distance, per side camera the rotation and translation
// relative to the center against the true ones (the gates of docs/method.md#calibration),
// and the center's pose in the world.
struct RigErrors {
  PerCamera<bool> present = PerCamera<bool>::Filled(false);
  PerCamera<double> focal_rel{};     // max(|fx - fx*|/fx*, |fy - fy*|/fy*)
  PerCamera<double> principal_px{};  // |(cx, cy) - (cx*, cy*)|
  std::array<double, 2> rotation_deg{};   // angle of R_CS * R_CS*^T, left and right
  std::array<double, 2> translation_mm{};  // |p_CS - p_CS*| in the center's optical frame
  double world_rotation_deg = 0;    // the center's pose in the world: angle of R_WC R_WC*^T
  double world_translation_mm = 0;  // |p_WC - p_WC*|
  std::string ToString() const;
};
// Throws InputError when the two rigs do not have the same cameras.
RigErrors CompareRigs(const Rig& estimate, const Rig& truth);

// Calibrates the rig. Throws InputError: images of one camera of different sizes (naming
// two), fewer views with the board than calibration needs (saying how many more), a world
// view that is missing or where the center camera does not see the board.
CalibrationReport CalibrateRig(const std::vector<std::filesystem::path>& views, const CalibrationOptions& options);

}  // namespace halfdr
