#pragma once

// Calibration image sets from the simulator (docs/method.md#calibration): a checkerboard
// (halfdr/geometry/calibration.h) alone in front of the rig, at varied poses, as each
// camera sees it through its lens.

#include <cstdint>
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "halfdr/geometry/calibration.h"
#include "halfdr/geometry/rig.h"

namespace halfdr::sim {

// What a camera sees of the board at X_WBoard over a gray backdrop: squares of reflectance
// 0.12 and 0.86 with a white border of one square around the outer squares; 4 x 4 rays per
// pixel through the lens (the edges anti-aliased, as a real lens blurs them). 8-bit BGR.
class BoardRenderer {
 public:
  explicit BoardRenderer(const PinholeCamera& camera);
  cv::Mat Render(const Checkerboard& board, const Eigen::Isometry3d& X_WBoard) const;

 private:
  PinholeCamera camera_;
  cv::Mat rays_;  // CV_32FC2 at 4x the resolution: (x/z, y/z) of each sample's ray
};

// The board as a picture, for a textured scene body (docs/formats.md, "Scene file"): its
// squares (reflectance 0.12 and 0.86, as BoardRenderer draws them) and the white border,
// texels_per_square to a square's side, 8-bit sRGB BGR. The picture spans the board's
// outline: x from -2 to inner_cols + 1 squares and y from -2 to inner_rows + 1 squares
// in the board's frame (halfdr/geometry/calibration.h).
cv::Mat CheckerboardPicture(const Checkerboard& board, int texels_per_square = 32);

struct BoardPoseOptions {
  int views = 20;
  std::uint64_t seed = 1;
  double max_tilt_deg = 45;
  double min_depth_m = 0.9;  // of the board's center from the center camera
  double max_depth_m = 1.6;
  double margin_px = 12;     // every board corner at least this far inside every camera's image
};

// Board poses for a calibration set, tilted up to max_tilt_deg about a random axis in the
// board's plane and turned about its normal by up to 20 degrees: every other view shows the
// board whole to all three cameras (for the pairs), the others to the center camera at
// least, the board's center over a 3 x 3 grid of the center image (its corners covered; a
// side camera that sees only part of the board skips that view).
// Seeded: the same options give the same poses. Throws InputError when the rig's cameras
// have no common view wide enough for the board.
std::vector<Eigen::Isometry3d> CalibrationBoardPoses(const Rig& rig, const Checkerboard& board,
                                                     const BoardPoseOptions& options);

}  // namespace halfdr::sim
