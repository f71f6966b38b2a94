#pragma once

// Textures for the simulator's Lambertian materials, and the brick-wall picture the
// paper's board carries.
//
// A Texture holds an 8-bit BGR image (OpenCV's order) and a mip pyramid of it. Texture
// coordinates: u along the image rows (0 at the left edge of the first column, 1 at the
// right edge of the last), v down the columns (0 at the top edge); outside [0, 1] they
// are clamped. Sampled colors are linear floats in [0, 1], in BGR order.

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <memory>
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
  // Inline: the renderer samples a texture for every pixel of a textured surface.
  Eigen::Vector3f Sample(float u, float v, float footprint_texels = 1.0f) const;

  // The mip levels as one buffer of BGR floats, each level's rows contiguous (cols * 3
  // floats per row), for samplers that index every level from one base.
  static constexpr std::size_t kMaxLevels = 32;
  struct MipTable {
    const float* texels = nullptr;
    int count = 0;
    std::array<int, kMaxLevels> offset{}, cols{}, rows{};  // offset in floats
  };
  const MipTable& mip_table() const { return table_; }

 private:
  // The bilinear sample of one mip level at (u, v) in [0, 1], BGR.
  static Eigen::Vector3f Bilinear(const cv::Mat& level, float u, float v);

  std::vector<cv::Mat> levels_;               // views of pool_
  std::shared_ptr<const std::vector<float>> pool_;
  MipTable table_;  // CV_32FC3, BGR in [0, 1]; level k is 2^k times smaller
};

// The brick wall of the paper's board, generated reproducibly: running bond of bricks in
// varied reds and browns with mortar joints, per-brick shading and fine grain. Same size
// and seed, same pixels. Returns CV_8UC3 BGR.
inline Eigen::Vector3f Texture::Bilinear(const cv::Mat& level, float u, float v) {
  const int cols = level.cols;
  const int rows = level.rows;
  // Texel i's center is at u = (i + 0.5) / cols, so x is in [-0.5, cols - 0.5] and
  // truncating x + 1 (which is positive) gives floor(x) + 1 without a libm call.
  const float x = u * static_cast<float>(cols) - 0.5f;
  const float y = v * static_cast<float>(rows) - 0.5f;
  const int x0 = static_cast<int>(x + 1.0f) - 1;
  const int y0 = static_cast<int>(y + 1.0f) - 1;
  const float fx = x - static_cast<float>(x0);
  const float fy = y - static_cast<float>(y0);
  const int xa = 3 * std::max(x0, 0);
  const int xb = 3 * std::min(x0 + 1, cols - 1);
  const float* row_a = level.ptr<float>(std::max(y0, 0));
  const float* row_b = level.ptr<float>(std::min(y0 + 1, rows - 1));
  const float w00 = (1.0f - fx) * (1.0f - fy);
  const float w01 = fx * (1.0f - fy);
  const float w10 = (1.0f - fx) * fy;
  const float w11 = fx * fy;
  const auto blend = [&](int c) {
    return w00 * row_a[xa + c] + w01 * row_a[xb + c] + w10 * row_b[xa + c] + w11 * row_b[xb + c];
  };
  return {blend(0), blend(1), blend(2)};
}

inline Eigen::Vector3f Texture::Sample(float u, float v, float footprint_texels) const {
  if (levels_.empty()) return Eigen::Vector3f::Zero();
  // Clamped to [0, 1]; NaN compares false, so it lands on 0 instead of outside the image.
  u = u > 0.0f ? (u < 1.0f ? u : 1.0f) : 0.0f;
  v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
  // Written so that NaN takes the full-size branch.
  if (!(footprint_texels > 1.0f)) return Bilinear(levels_[0], u, v);
  // log2 of the footprint from its float bits, several times cheaper than std::log2: the
  // exponent is the finer level (an integer, so the level's address is known early), and
  // a cubic fitted to log2 of the mantissa, within 0.001 and exact at powers of two, is the
  // weight of the coarser one. The footprint is above 1, so it is a normal positive float.
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(footprint_texels);
  const int fine = static_cast<int>(bits >> 23) - 127;
  const int coarsest = static_cast<int>(levels_.size()) - 1;
  if (fine >= coarsest) return Bilinear(levels_[coarsest], u, v);  // infinity too
  const float m = std::bit_cast<float>((bits & 0x007FFFFFu) | 0x3F800000u) - 1.0f;
  const float t = m * (1.423f + m * (-0.582f + m * 0.159f));
  const Eigen::Vector3f a = Bilinear(levels_[fine], u, v);
  if (t <= 0.0f) return a;
  const Eigen::Vector3f b = Bilinear(levels_[fine + 1], u, v);
  return {a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y()), a.z() + t * (b.z() - a.z())};
}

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
