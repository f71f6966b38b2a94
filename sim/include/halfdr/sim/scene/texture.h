#pragma once

// Textures for the simulator's Lambertian materials, and the brick-wall picture the
// paper's board carries.
//
// A Texture holds an 8-bit BGR image (OpenCV's order) and a mip pyramid of it. Texture
// coordinates: u along the image rows (0 at the left edge of the first column, 1 at the
// right edge of the last), v down the columns (0 at the top edge); outside [0, 1] they
// are clamped. Sampled colors are linear floats in [0, 1], in BGR order.

#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace halfdr::sim {

class Texture {
 public:
  Texture() = default;
  // bgr: CV_8UC3. Throws InputError for an empty image or another type.
  explicit Texture(const cv::Mat& bgr);
  // Reads an image file (PNG, JPEG, ...). Throws InputError naming the file when it cannot
  // be read.
  static Texture Load(const std::filesystem::path& path);

  int width() const { return levels_.empty() ? 0 : levels_[0].cols; }
  int height() const { return levels_.empty() ? 0 : levels_[0].rows; }
  const cv::Mat& image() const { return levels_[0]; }

  // Color at (u, v), trilinear: bilinear within the two mip levels that bracket the
  // footprint, which is the size of the sampled area in texels of the full-size image
  // (1 or less samples the full-size image bilinearly).
  Eigen::Vector3f Sample(float u, float v, float footprint_texels = 1.0f) const;

 private:
  std::vector<cv::Mat> levels_;  // CV_32FC3, BGR in [0, 1]; level k is 2^k times smaller
};

// The brick wall of the paper's board, generated reproducibly: running bond of bricks in
// varied reds and browns with mortar joints, per-brick shading and fine grain. Same size
// and seed, same pixels. Returns CV_8UC3 BGR.
struct BrickWallSpec {
  int width_px = 1000;
  int height_px = 800;
  double brick_length_px = 110;  // a brick's length along the rows, mortar included
  double course_height_px = 40;  // one course (brick height plus mortar)
  double mortar_px = 6;
  std::uint64_t seed = 1;
};
cv::Mat GenerateBrickWall(const BrickWallSpec& spec);

}  // namespace halfdr::sim
