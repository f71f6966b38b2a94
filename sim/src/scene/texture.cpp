#include "halfdr/sim/scene/texture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "halfdr/common/random.h"
#include "halfdr/common/error.h"
#include "halfdr/common/images.h"
#include "halfdr/geometry/pose.h"

namespace halfdr::sim {
namespace {

// The floats of a Texture are linear reflectances: the bytes of an image file are sRGB
// encoded (as every PNG or JPEG from a camera or a paint program is), and the renderer
// multiplies the texture by the irradiance, which is only meaningful in linear light. A
// renderer that encodes its linear result back to sRGB bytes shows a surface lit with
// irradiance 1 as the file's bytes; one that writes linear values as bytes darkens
// midtones (sRGB 128 becomes 55).
std::array<float, 256> SrgbToLinearTable() {
  std::array<float, 256> table{};
  for (int i = 0; i < 256; ++i) {
    const double c = i / 255.0;
    table[i] = static_cast<float>(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
  }
  return table;
}

// Smooth noise in [-1, 1] whose features are about cell_px wide: random values on a
// lattice, interpolated with a smoothstep so that no lattice lines show.
class ValueNoise {
 public:
  ValueNoise(Random& random, int width_px, int height_px, double cell_px)
      : cell_px_(cell_px),
        cols_(static_cast<int>(width_px / cell_px) + 3),
        rows_(static_cast<int>(height_px / cell_px) + 3),
        values_(static_cast<std::size_t>(cols_) * rows_) {
    for (double& value : values_) value = random.Uniform(-1.0, 1.0);
  }

  double At(double x_px, double y_px) const {
    const double gx = x_px / cell_px_;
    const double gy = y_px / cell_px_;
    const int ix = std::clamp(static_cast<int>(gx), 0, cols_ - 2);
    const int iy = std::clamp(static_cast<int>(gy), 0, rows_ - 2);
    const double tx = Smooth(gx - ix);
    const double ty = Smooth(gy - iy);
    const double* top = &values_[static_cast<std::size_t>(iy) * cols_ + ix];
    const double* bottom = top + cols_;
    return (1 - ty) * ((1 - tx) * top[0] + tx * top[1]) +
           ty * ((1 - tx) * bottom[0] + tx * bottom[1]);
  }

 private:
  static double Smooth(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3 - 2 * t);
  }

  double cell_px_;
  int cols_;
  int rows_;
  std::vector<double> values_;
};

// Colors are display (sRGB) values in [0, 1], in RGB order until they are written.
struct Rgb {
  double r, g, b;
};

struct Chip {
  double x_px, y_px, radius_px;
};

struct Brick {
  Rgb color;
  // Brick faces, in pixels from the cell's corner (the cell is one brick length by one
  // course, its joints centered on the cell's edges).
  double left_px, right_px, top_px, bottom_px;
  double corner_radius_px;
  double gradient_x, gradient_y;  // relative brightness change per pixel
  double mottling;                // how strongly the clay's mottling shows
  std::vector<Chip> chips;        // broken-off pieces along the edges
};

// Fired-clay colors of common facing bricks, with how often each appears.
struct PaletteEntry {
  Rgb color;
  double weight;
};
constexpr std::array<PaletteEntry, 6> kBrickPalette = {{
    {{0.60, 0.24, 0.17}, 3.0},  // red
    {{0.50, 0.17, 0.13}, 2.0},  // deep red
    {{0.47, 0.27, 0.19}, 2.0},  // brown
    {{0.74, 0.40, 0.22}, 1.5},  // orange
    {{0.68, 0.36, 0.26}, 2.0},  // terracotta
    {{0.38, 0.19, 0.16}, 1.0},  // dark purple-brown (over-fired)
}};
constexpr Rgb kMortar = {0.75, 0.74, 0.71};
constexpr double kEdgeWidthPx = 3.0;  // the rounded, darker rim of a brick face
// The light comes from the upper left (image y points down): faces tilted toward it at
// the brick's rounded edges are lighter, and the joints below and right of a brick lie in
// its shadow.
constexpr double kLightX = -0.6;
constexpr double kLightY = -0.8;
constexpr int kMaxWallSidePx = 16384;

Rgb PickBrickColor(Random& random) {
  double total = 0;
  for (const PaletteEntry& entry : kBrickPalette) total += entry.weight;
  double pick = random.Uniform() * total;
  Rgb color = kBrickPalette.back().color;
  for (const PaletteEntry& entry : kBrickPalette) {
    if (pick < entry.weight) {
      color = entry.color;
      break;
    }
    pick -= entry.weight;
  }
  const double brightness = random.Uniform(0.86, 1.14);
  color.r *= brightness * random.Uniform(0.95, 1.05);
  color.g *= brightness * random.Uniform(0.93, 1.07);
  color.b *= brightness * random.Uniform(0.93, 1.07);
  return color;
}

Brick MakeBrick(Random& random, const BrickWallSpec& spec) {
  Brick brick;
  brick.color = PickBrickColor(random);
  // Joints vary by a pixel or two, as laid by hand, but never close the joint: the face
  // stays at least a pixel inside the cell.
  const double half_joint = spec.mortar_px / 2;
  const double max_out = std::max(0.0, half_joint - 1.5);
  brick.left_px = half_joint + random.Uniform(-std::min(1.0, max_out), 1.5);
  brick.right_px = spec.brick_length_px - half_joint - random.Uniform(-std::min(1.0, max_out), 1.5);
  brick.top_px = half_joint + random.Uniform(-std::min(1.0, max_out), 1.0);
  brick.bottom_px =
      spec.course_height_px - half_joint - random.Uniform(-std::min(1.0, max_out), 1.0);
  brick.corner_radius_px = random.Uniform(1.5, 3.5);
  const double angle = random.Uniform(0, 2 * kPi);
  const double slope = random.Uniform(0.04, 0.16) / spec.brick_length_px;
  brick.gradient_x = slope * std::cos(angle);
  brick.gradient_y = slope * std::sin(angle);
  brick.mottling = random.Uniform(0.6, 1.4);
  // Over-fired or weathered: much darker, but not so dark that the grain disappears.
  if (random.Chance(0.07) && brick.color.r > 0.45) {
    const double darken = random.Uniform(0.6, 0.75);
    brick.color = {brick.color.r * darken, brick.color.g * darken, brick.color.b * darken};
    brick.mottling *= 1.4;
  }
  if (random.Chance(0.18)) {  // a chipped brick: notches along its edges
    const int count = 1 + static_cast<int>(random.Uniform() * 3);
    for (int i = 0; i < count; ++i) {
      const double radius = random.Uniform(2.0, 6.0);
      const double side = random.Uniform();
      Chip chip{};
      if (side < 0.5) {  // on the top or bottom face edge
        chip.x_px = random.Uniform(brick.left_px, brick.right_px);
        chip.y_px = side < 0.25 ? brick.top_px : brick.bottom_px;
      } else {
        chip.x_px = side < 0.75 ? brick.left_px : brick.right_px;
        chip.y_px = random.Uniform(brick.top_px, brick.bottom_px);
      }
      chip.radius_px = radius;
      brick.chips.push_back(chip);
    }
  }
  return brick;
}

// The bricks of a running bond: courses from the top, every other one shifted by half a
// brick, enough bricks per course to cover the width.
class BrickLayout {
 public:
  BrickLayout(Random& random, const BrickWallSpec& spec) : spec_(spec) {
    courses_ = static_cast<int>(std::ceil(spec.height_px / spec.course_height_px)) + 1;
    per_course_ = static_cast<int>(std::ceil(spec.width_px / spec.brick_length_px)) + 2;
    bricks_.reserve(static_cast<std::size_t>(courses_) * per_course_);
    for (int i = 0; i < courses_ * per_course_; ++i) bricks_.push_back(MakeBrick(random, spec));
  }

  // Where a point falls: its brick, the signed distance from the brick's face outline
  // (positive inside the face, negative in the mortar) with the outward normal of the
  // nearest edge, and the signed distance from the nearest chip (negative inside one).
  struct Hit {
    const Brick* brick;
    double depth_px;
    double normal_x, normal_y;
    double chip_px;
    double from_center_x_px, from_center_y_px;
  };

  Hit At(double x_px, double y_px) const {
    const int course =
        std::clamp(static_cast<int>(std::floor(y_px / spec_.course_height_px)), 0, courses_ - 1);
    const double shift = (course % 2 == 1) ? spec_.brick_length_px / 2 : 0.0;
    const int column = std::clamp(
        static_cast<int>(std::floor((x_px + shift) / spec_.brick_length_px)), 0, per_course_ - 1);
    const Brick& brick = bricks_[static_cast<std::size_t>(course) * per_course_ + column];
    const double lx = x_px + shift - column * spec_.brick_length_px;
    const double ly = y_px - course * spec_.course_height_px;

    // Signed distance to a rounded rectangle.
    const double cx = (brick.left_px + brick.right_px) / 2;
    const double cy = (brick.top_px + brick.bottom_px) / 2;
    const double r = brick.corner_radius_px;
    const double qx = std::abs(lx - cx) - ((brick.right_px - brick.left_px) / 2 - r);
    const double qy = std::abs(ly - cy) - ((brick.bottom_px - brick.top_px) / 2 - r);
    const double ox = std::max(qx, 0.0);
    const double oy = std::max(qy, 0.0);
    const double outside = std::sqrt(ox * ox + oy * oy);
    Hit hit{&brick, r - outside - std::min(std::max(qx, qy), 0.0), 0, 0, 1e9, lx - cx, ly - cy};
    if (outside > 0) {
      hit.normal_x = ox / outside;
      hit.normal_y = oy / outside;
    } else if (qx > qy) {
      hit.normal_x = 1;
    } else {
      hit.normal_y = 1;
    }
    if (lx < cx) hit.normal_x = -hit.normal_x;
    if (ly < cy) hit.normal_y = -hit.normal_y;
    for (const Chip& chip : brick.chips) {
      hit.chip_px =
          std::min(hit.chip_px, std::hypot(lx - chip.x_px, ly - chip.y_px) - chip.radius_px);
    }
    return hit;
  }

 private:
  BrickWallSpec spec_;
  int courses_ = 0;
  int per_course_ = 0;
  std::vector<Brick> bricks_;
};

// Small round inclusions in the clay, dark (iron) and light (lime), as coverage in [0, 1]
// per pixel.
struct Speckles {
  Speckles(Random& random, int width_px, int height_px)
      : iron(static_cast<std::size_t>(width_px) * height_px, 0.0),
        lime(static_cast<std::size_t>(width_px) * height_px, 0.0) {
    constexpr double kAreaPerSpeckPx2 = 220;
    const int count =
        static_cast<int>(width_px * static_cast<double>(height_px) / kAreaPerSpeckPx2);
    for (int i = 0; i < count; ++i) {
      const double cx = random.Uniform(0, width_px);
      const double cy = random.Uniform(0, height_px);
      const double radius = random.Uniform(0.5, 1.8);
      std::vector<double>& map = random.Chance(0.7) ? iron : lime;
      const int x_begin = std::max(0, static_cast<int>(cx - radius - 1));
      const int x_end = std::min(width_px, static_cast<int>(cx + radius + 2));
      const int y_begin = std::max(0, static_cast<int>(cy - radius - 1));
      const int y_end = std::min(height_px, static_cast<int>(cy + radius + 2));
      for (int y = y_begin; y < y_end; ++y) {
        for (int x = x_begin; x < x_end; ++x) {
          const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
          // Antialiased over a pixel so that small specks are faint rather than blocky.
          const double coverage = std::clamp(radius + 0.5 - d, 0.0, 1.0);
          double& value = map[static_cast<std::size_t>(y) * width_px + x];
          value = std::max(value, coverage);
        }
      }
    }
  }
  std::vector<double> iron;
  std::vector<double> lime;
};

void CheckSpec(const BrickWallSpec& spec) {
  ProblemList problems;
  const auto positive_size = [&](const char* name, int value) {
    if (value <= 0 || value > kMaxWallSidePx) {
      problems.Add(std::string("brick wall: ") + name + " (" + std::to_string(value) +
                   ") should be between 1 and " + std::to_string(kMaxWallSidePx));
    }
  };
  positive_size("width_px", spec.width_px);
  positive_size("height_px", spec.height_px);
  // !(x >= y) also catches NaN.
  if (!(spec.mortar_px >= 0)) {
    problems.Add("brick wall: mortar_px (" + FormatNumber(spec.mortar_px) +
                 ") should be zero or more");
  }
  const auto larger_than_joint = [&](const char* name, double value) {
    if (!(value >= spec.mortar_px + 4) || !std::isfinite(value)) {
      problems.Add(std::string("brick wall: ") + name + " (" + FormatNumber(value) +
                   ") should be finite and at least 4 px more than mortar_px (" +
                   FormatNumber(spec.mortar_px) + ")");
    }
  };
  larger_than_joint("brick_length_px", spec.brick_length_px);
  larger_than_joint("course_height_px", spec.course_height_px);
  problems.ThrowIfAny();
}

inline double Smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

}  // namespace

Texture::Texture(const cv::Mat& bgr) {
  if (bgr.empty()) {
    throw InputError("texture image is empty (expected an 8-bit BGR image, CV_8UC3)");
  }
  if (bgr.type() != CV_8UC3) {
    throw InputError("texture image has type " + cv::typeToString(bgr.type()) +
                     " (expected an 8-bit BGR image, CV_8UC3)");
  }
  static const std::array<float, 256> kSrgbToLinear = SrgbToLinearTable();
  cv::Mat level(bgr.rows, bgr.cols, CV_32FC3);
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* in = bgr.ptr<std::uint8_t>(y);
    float* out = level.ptr<float>(y);
    for (int i = 0; i < 3 * bgr.cols; ++i) out[i] = kSrgbToLinear[in[i]];
  }
  levels_.push_back(level);
  // Filtering the linear values keeps a distant surface as bright as the near one.
  while (levels_.back().cols > 1 || levels_.back().rows > 1) {
    const cv::Mat& finer = levels_.back();
    cv::Mat coarser;
    cv::resize(finer, coarser, cv::Size((finer.cols + 1) / 2, (finer.rows + 1) / 2), 0, 0,
               cv::INTER_AREA);
    levels_.push_back(coarser);
  }
  // Every level in one buffer, shared by copies, so that a packet of samples indexes them
  // from one base (Texture::MipTable); the levels become views of it.
  std::size_t total = 0;
  for (const cv::Mat& l : levels_) total += l.total() * 3;
  auto pool = std::make_shared<std::vector<float>>(total);
  HALFDR_CHECK(levels_.size() <= kMaxLevels && total < (std::size_t{1} << 31));
  table_.texels = pool->data();
  table_.count = static_cast<int>(levels_.size());
  std::size_t offset = 0;
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    cv::Mat view(levels_[k].rows, levels_[k].cols, CV_32FC3, pool->data() + offset);
    levels_[k].copyTo(view);
    levels_[k] = view;
    table_.offset[k] = static_cast<int>(offset);
    table_.cols[k] = view.cols;
    table_.rows[k] = view.rows;
    offset += view.total() * 3;
  }
  pool_ = std::move(pool);
}

Texture Texture::Load(const std::filesystem::path& path) {
  return Texture(ReadImage(path, cv::IMREAD_COLOR, "a texture (PNG or JPEG)"));
}

cv::Mat GenerateBrickWall(const BrickWallSpec& spec) {
  CheckSpec(spec);
  Random random(spec.seed, RandomPurpose::kTexture);
  const BrickLayout layout(random, spec);
  const int w = spec.width_px;
  const int h = spec.height_px;
  // Structure at several scales, so that every patch of the wall is distinctive at the
  // distances the cameras see it from: the whole wall's weathering, the clay's mottling,
  // its grain, and speckles of iron and lime.
  const ValueNoise weathering(random, w, h, 260);
  const ValueNoise mottling(random, w, h, 45);
  const ValueNoise clay(random, w, h, 13);
  const ValueNoise grain(random, w, h, 4);
  const ValueNoise hue(random, w, h, 30);
  const Speckles spots(random, w, h);
  const ValueNoise sand(random, w, h, 2);
  const ValueNoise edge_wobble(random, w, h, 5);

  cv::Mat bgr(h, w, CV_8UC3);
  const auto to_byte = [](double value) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(value * 255.0), 0L, 255L));
  };
  for (int y = 0; y < h; ++y) {
    std::uint8_t* row = bgr.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const double px = x + 0.5;
      const double py = y + 0.5;
      const BrickLayout::Hit hit = layout.At(px, py);
      // Faces are not cut straight: a fraction of a pixel of wobble along every edge.
      const double wobble = 0.7 * edge_wobble.At(px, py);
      const double depth = hit.depth_px + wobble;
      const double weather = 1.0 + 0.07 * weathering.At(px, py);
      const double fine = random.Gaussian();
      Rgb color{};
      if (depth > 0) {
        const Brick& brick = *hit.brick;
        color = brick.color;
        const double tint = hue.At(px, py);
        color.r *= 1.0 + 0.06 * tint;
        color.g *= 1.0 - 0.05 * tint;
        double shade = weather * (1.0 + brick.gradient_x * hit.from_center_x_px +
                                  brick.gradient_y * hit.from_center_y_px);
        shade *= 1.0 + brick.mottling * (0.10 * mottling.At(px, py) + 0.08 * clay.At(px, py)) +
                 0.06 * grain.At(px, py) + 0.035 * fine;
        // The rim is rounded: darker, and lighter where it turns toward the light.
        const double rim = 1.0 - Smoothstep(0.0, kEdgeWidthPx, depth);
        shade *= 1.0 - 0.2 * rim;
        shade *= 1.0 + 0.25 * rim * (hit.normal_x * kLightX + hit.normal_y * kLightY);
        // A chip is a rough recess, darker than the face around it.
        if (hit.chip_px + wobble < 0) shade *= 0.62 + 0.1 * fine;
        const std::size_t index = static_cast<std::size_t>(y) * w + x;
        shade *= 1.0 - 0.45 * spots.iron[index];
        const double lime = 0.55 * spots.lime[index];
        color = {(1 - lime) * color.r + lime * 0.80, (1 - lime) * color.g + lime * 0.75,
                 (1 - lime) * color.b + lime * 0.66};
        // Grain that does not scale with the brick's color, so dark bricks keep it.
        const double grit = 0.02 * fine;
        color = {color.r * shade + grit, color.g * shade + grit, color.b * shade + grit};
      } else {
        double shade =
            weather * (1.0 + 0.08 * sand.At(px, py) + 0.05 * fine + 0.04 * clay.At(px, py));
        // Recessed joints: darker next to the faces, and shadowed by the brick between
        // them and the light.
        shade *= 0.84 + 0.16 * Smoothstep(0.0, 2.0, -depth);
        const BrickLayout::Hit toward_light = layout.At(px + 2.5 * kLightX, py + 2.5 * kLightY);
        shade *= 1.0 - 0.2 * Smoothstep(-0.5, 1.0, toward_light.depth_px);
        color = {kMortar.r * shade, kMortar.g * shade, kMortar.b * shade};
      }
      row[3 * x + 0] = to_byte(color.b);
      row[3 * x + 1] = to_byte(color.g);
      row[3 * x + 2] = to_byte(color.r);
    }
  }
  return bgr;
}

}  // namespace halfdr::sim
