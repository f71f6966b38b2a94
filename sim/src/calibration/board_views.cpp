// Calibration image sets from the simulator (board_views.h).

#include "halfdr/sim/calibration/board_views.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "halfdr/common/error.h"
#include "halfdr/common/random.h"

namespace halfdr::sim {

namespace {

constexpr int kSamples = 4;  // per pixel and direction
constexpr double kDark = 0.12, kLight = 0.86;  // the squares' linear reflectances
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// sRGB encoding of a linear reflectance.
std::uint8_t Srgb(double linear) {
  const double c = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::clamp(c * 255.0 + 0.5, 0.0, 255.0));
}

// The board's outline and corners in its own frame (metres): outer squares from -square
// to inner_cols * square, a white border of one square beyond.
struct BoardShape {
  double x0, x1, y0, y1;  // the checkered area
  double bx0, bx1, by0, by1;  // with the border
};

BoardShape Shape(const Checkerboard& board) {
  const double s = board.square_m;
  BoardShape shape{-s, board.inner_cols * s, -s, board.inner_rows * s, 0, 0, 0, 0};
  shape.bx0 = shape.x0 - s;
  shape.bx1 = shape.x1 + s;
  shape.by0 = shape.y0 - s;
  shape.by1 = shape.y1 + s;
  return shape;
}

}  // namespace

cv::Mat CheckerboardPicture(const Checkerboard& board, int texels_per_square) {
  HALFDR_CHECK(texels_per_square > 0);
  const int cols = board.inner_cols + 3;  // squares across, the border included
  const int rows = board.inner_rows + 3;
  cv::Mat picture(rows * texels_per_square, cols * texels_per_square, CV_8UC3, cv::Scalar::all(Srgb(kLight)));
  const cv::Scalar dark = cv::Scalar::all(Srgb(kDark));
  // The checkered area is squares 1 to cols - 2; its first square (the outer corner of
  // the top-left inner corner) is dark, as BoardRenderer draws it.
  for (int r = 1; r < rows - 1; ++r) {
    for (int c = 1; c < cols - 1; ++c) {
      if ((r + c) % 2 == 0) {
        picture(cv::Rect(c * texels_per_square, r * texels_per_square, texels_per_square, texels_per_square)).setTo(dark);
      }
    }
  }
  return picture;
}

BoardRenderer::BoardRenderer(const PinholeCamera& camera) : camera_(camera) {
  CameraIntrinsics fine = camera.intrinsics();
  fine.width *= kSamples;
  fine.height *= kSamples;
  fine.fx *= kSamples;
  fine.fy *= kSamples;
  // Pixel (u, v) spans [u - 0.5, u + 0.5]; its samples sit at the centers of a 4 x 4 grid.
  fine.cx = (fine.cx + 0.5) * kSamples - 0.5;
  fine.cy = (fine.cy + 0.5) * kSamples - 0.5;
  rays_ = PinholeCamera(fine, camera.X_WC()).ImageRays();
}

cv::Mat BoardRenderer::Render(const Checkerboard& board, const Eigen::Isometry3d& X_WBoard) const {
  const BoardShape shape = Shape(board);
  const Eigen::Isometry3d X_BoardC = X_WBoard.inverse() * camera_.X_WC();
  const Eigen::Vector3d o = X_BoardC.translation();
  const Eigen::Matrix3d R = X_BoardC.linear();
  const double dark = kDark, light = kLight, backdrop = 0.25;
  cv::Mat out(camera_.height(), camera_.width(), CV_8UC3);
  tbb::parallel_for(0, camera_.height(), [&](int v) {
    for (int u = 0; u < camera_.width(); ++u) {
      double sum = 0;
      for (int sv = 0; sv < kSamples; ++sv) {
        const auto* row = rays_.ptr<cv::Vec2f>(v * kSamples + sv);
        for (int su = 0; su < kSamples; ++su) {
          const cv::Vec2f r = row[u * kSamples + su];
          const Eigen::Vector3d d = R * Eigen::Vector3d(r[0], r[1], 1.0);
          double value = backdrop;
          // The board's plane z = 0, seen from its face side (z < 0).
          if (o.z() < 0 && d.z() > 1e-12) {
            const double t = -o.z() / d.z();
            const double x = o.x() + t * d.x();
            const double y = o.y() + t * d.y();
            if (x >= shape.bx0 && x < shape.bx1 && y >= shape.by0 && y < shape.by1) {
              value = light;
              if (x >= shape.x0 && x < shape.x1 && y >= shape.y0 && y < shape.y1) {
                const long i = static_cast<long>(std::floor(x / board.square_m));
                const long j = static_cast<long>(std::floor(y / board.square_m));
                value = ((i + j) % 2 == 0) ? dark : light;
              }
            }
          }
          sum += value;
        }
      }
      const std::uint8_t g = Srgb(sum / (kSamples * kSamples));
      out.at<cv::Vec3b>(v, u) = cv::Vec3b(g, g, g);
    }
  });
  return out;
}

std::vector<Eigen::Isometry3d> CalibrationBoardPoses(const Rig& rig, const Checkerboard& board,
                                                     const BoardPoseOptions& options) {
  const BoardShape shape = Shape(board);
  const PinholeCamera& center = rig.center();
  const double cx = 0.5 * (shape.x0 + shape.x1);
  const double cy = 0.5 * (shape.y0 + shape.y1);
  const std::vector<Eigen::Vector3d> outline = {{shape.bx0, shape.by0, 0}, {shape.bx1, shape.by0, 0},
                                                {shape.bx0, shape.by1, 0}, {shape.bx1, shape.by1, 0}};
  std::vector<Eigen::Isometry3d> poses;
  Random random(options.seed, 0x63616c6962ULL);
  for (int view = 0; view < options.views; ++view) {
    bool placed = false;
    for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
      // Every other view shows the board whole to all three cameras (the pairs need them):
      // its center in the middle of the center image. The others to the center camera, a
      // side camera too where it can (the image corners need them): its center over cell
      // view / 2 % 9 of a 3 x 3 grid of the center image.
      const bool all = view % 2 == 0;
      const int cell = view / 2 % 9;
      const double fu = all ? random.Uniform(0.3, 0.7) : (cell % 3 + random.Uniform(0.15, 0.85)) / 3.0;
      const double fv = all ? random.Uniform(0.3, 0.7) : (cell / 3 + random.Uniform(0.15, 0.85)) / 3.0;
      const double depth = random.Uniform(options.min_depth_m, options.max_depth_m);
      const Eigen::Vector2d ray = center.ImageRay({fu * center.width() - 0.5, fv * center.height() - 0.5});
      const Eigen::Vector3d p_C = depth * Eigen::Vector3d(ray.x(), ray.y(), 1.0);
      // Facing the camera: the board's z (into the board) along the view ray, then tilted.
      const Eigen::Vector3d z = p_C.normalized();
      const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
      Eigen::Matrix3d R_CBoard;
      R_CBoard << x, z.cross(x), z;
      const double axis_angle = random.Uniform(0.0, 2 * 3.14159265358979323846);
      const double tilt = random.Uniform(0.0, options.max_tilt_deg) * kDegToRad;
      const double turn = random.Uniform(-20.0, 20.0) * kDegToRad;
      const Eigen::Vector3d tilt_axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
      R_CBoard = R_CBoard * Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix() *
                 Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      Eigen::Isometry3d X_CBoard = Eigen::Isometry3d::Identity();
      X_CBoard.linear() = R_CBoard;
      X_CBoard.translation() = p_C - R_CBoard * Eigen::Vector3d(cx, cy, 0.0);
      const Eigen::Isometry3d X_WBoard = center.X_WC() * X_CBoard;
      placed = true;
      for (CameraRole role : kCameraRoles) {
        if (!rig.has(role) || (!all && role != CameraRole::kCenter)) continue;
        const PinholeCamera& camera = rig.camera(role);
        const double m = options.margin_px;
        for (const Eigen::Vector3d& corner : outline) {
          double z_c = 0;
          const Eigen::Vector2d uv = camera.ProjectToImage(X_WBoard * corner, &z_c);
          if (!(z_c > 0.1 && uv.x() >= m && uv.y() >= m && uv.x() <= camera.width() - 1 - m &&
                uv.y() <= camera.height() - 1 - m)) {
            placed = false;
          }
        }
        // Seen from the face side.
        if ((X_WBoard.inverse() * camera.p_WCo()).z() >= 0) placed = false;
      }
      if (placed) poses.push_back(X_WBoard);
    }
    if (!placed) {
      throw InputError("calibrate render: no pose of the board (" + std::to_string(board.inner_cols) + "x" +
                       std::to_string(board.inner_rows) + " corners, " + std::to_string(board.square_m * 1e3) +
                       " mm squares) is seen whole by all the rig's cameras at " + std::to_string(options.min_depth_m) +
                       " to " + std::to_string(options.max_depth_m) + " m; use a smaller board");
    }
  }
  return poses;
}

}  // namespace halfdr::sim
