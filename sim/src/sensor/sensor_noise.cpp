#include "halfdr/sim/sensor/sensor_noise.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <tbb/parallel_for.h>

#include "halfdr/common/depth_table.h"
#include "halfdr/common/error.h"
#include "halfdr/common/random.h"
#include "halfdr/common/rounding.h"
#include "halfdr/geometry/pose.h"
#include "sensor/noise_lanes.h"

namespace halfdr::sim {

namespace {

// What a key stands for.
enum Stream : int { kDepthBits = 0, kColorBits = 1, kInterferenceBits = 2, kGainBits = 10 };

// One key per (seed, frame, camera, stream).
std::uint64_t Key(std::uint64_t seed, int frame, CameraRole role, int stream) {
  return StreamKey(seed, {static_cast<std::uint64_t>(frame + 1),
                          static_cast<std::uint64_t>(role) << 8 | static_cast<std::uint64_t>(stream)});
}

// Quantiles of the standard normal at (i + 0.5) / 65536: drawing an index uniformly gives
// a normal number to 1/65536 in probability (tails to +-4.3 sigma), for the cost of a
// table look-up. Computed once by bisection on erfc.
const std::vector<float>& NormalQuantiles() {
  static const std::vector<float> table = [] {
    std::vector<float> q(65536);
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double p = (static_cast<double>(i) + 0.5) / 65536.0;
      double lo = -10, hi = 10;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      q[i] = static_cast<float>(0.5 * (lo + hi));
    }
    return q;
  }();
  return table;
}

// Nguyen et al.'s angle ratio theta / (pi/2 - theta) against cos^2(theta), tabulated at
// 4096 steps; theta is capped at 80 degrees, beyond which the published fits were not
// measured (the ratio is 8 there).
constexpr int kCosSteps = 4096;
constexpr double kMaxIncidence_rad = DegToRad(80.0);
const std::vector<float>& AngleRatio() {
  static const std::vector<float> table = [] {
    std::vector<float> r(kCosSteps + 1);
    for (int i = 0; i <= kCosSteps; ++i) {
      const double theta = std::min(std::acos(std::sqrt(static_cast<double>(i) / kCosSteps)), kMaxIncidence_rad);
      r[static_cast<std::size_t>(i)] = static_cast<float>(theta / (kPi / 2 - theta));
    }
    return r;
  }();
  return table;
}

// The hot loops draw from a coarser table, 2^12 quantiles (16 KiB, in the first-level
// cache; tails to +-3.5 sigma, standard deviation 0.9985), 12 bits of a hash each.
const std::vector<float>& CoarseNormalQuantiles() {
  static const std::vector<float> table = [] {
    const std::vector<float>& fine = NormalQuantiles();
    std::vector<float> q(4096);
    // The mean of the fine quantiles of each of 16 neighbours: the coarse level's
    // conditional mean, which keeps the variance closest to 1.
    for (std::size_t i = 0; i < q.size(); ++i) {
      double sum = 0;
      for (std::size_t k = 0; k < 16; ++k) sum += fine[16 * i + k];
      q[i] = static_cast<float>(sum / 16);
    }
    return q;
  }();
  return table;
}

// Axial sigma in mm per whole millimetre of depth to 16 m: Khoshelham's, Nguyen's without
// its angle term, and Nguyen's angle factor 0.0001 / sqrt(z).
struct AxialTables {
  std::vector<float> khoshelham_mm, nguyen_mm, nguyen_angle_mm;
};
const AxialTables& Axial() {
  static const AxialTables tables = [] {
    AxialTables t;
    t.khoshelham_mm.resize(kDepthTableMm);
    t.nguyen_mm.resize(kDepthTableMm);
    t.nguyen_angle_mm.resize(kDepthTableMm);
    for (std::size_t mm = 0; mm < kDepthTableMm; ++mm) {
      const double z = static_cast<double>(std::max<std::size_t>(mm, 1)) * 1e-3;
      t.khoshelham_mm[mm] = static_cast<float>(1e3 * 1.425e-3 * z * z);
      t.nguyen_mm[mm] = static_cast<float>(1e3 * (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4)));
      t.nguyen_angle_mm[mm] = static_cast<float>(1e3 * 0.0001 / std::sqrt(z));
    }
    return t;
  }();
  return tables;
}

// What the per-pixel loop reads of a view, computed from its perfect depth:
//   flags   per pixel: kShadowed where the projector does not light the point, kEdge
//           beside a depth jump or a pixel without return
//   lost    per 4 x 4 window: lit by another sensor's projector and lost to interference
//   ratio   per 4 x 4 window: Nguyen's angle ratio theta / (pi/2 - theta) at its center
struct DepthMaps {
  cv::Mat flags, lost, ratio;
};

// A continuous image with kGatherPadBytes readable bytes after its last pixel, for the
// row noise's 4-byte gathers (noise_lanes.h).
cv::Mat PaddedImage(cv::Size size, int type) {
  const std::size_t row_bytes = static_cast<std::size_t>(size.width) * CV_ELEM_SIZE(type);
  const int extra_rows = static_cast<int>((kGatherPadBytes + row_bytes - 1) / std::max<std::size_t>(row_bytes, 1));
  return cv::Mat(size.height + extra_rows, size.width, type).rowRange(0, size.height);
}

// With the projector at +x its column is u_p = u - f b / z; scanning a row from the
// projector's side, a point whose u_p is not left of every u_p already seen is hidden
// from it (mirrored for a projector at -x).
void MarkShadowsAndEdges(const SensorNoise& noise, double fx, const cv::Mat& depth, cv::Mat* flags) {
  *flags = PaddedImage(depth.size(), CV_8UC1);
  const int w = depth.cols;
  const int h = depth.rows;
  const float fb = static_cast<float>(fx * std::abs(noise.projector_offset_m) * 1000.0);  // px mm
  const bool projector_right = noise.projector_offset_m > 0;
  const auto jump = static_cast<int>(std::lround(noise.edge_jump_m * 1000.0));
  const bool mark_edges = noise.edge_dropout > 0;
  // The shadow scan's column offsets fb / z, in floats, per depth in mm.
  const float* offset = noise.projector_shadows ? DepthTable(fb, [](double key, std::uint16_t z) {
    return static_cast<float>(key) / static_cast<float>(z);
  })
                                                : nullptr;
  const EdgeRowFn edge_row = ChooseEdgeRow();
  tbb::parallel_for(0, h, [&](int v) {
    const std::uint16_t* d = depth.ptr<std::uint16_t>(v);
    const std::uint16_t* above = depth.ptr<std::uint16_t>(std::max(v - 1, 0));
    const std::uint16_t* below = depth.ptr<std::uint16_t>(std::min(v + 1, h - 1));
    std::uint8_t* f = flags->ptr<std::uint8_t>(v);
    if (mark_edges) {
      edge_row(above, d, below, w, jump, f);  // the row's interior, many pixels at a time
      for (int u : {0, w - 1}) f[u] = EdgeFlag(above, d, below, u, std::max(u - 1, 0), std::min(u + 1, w - 1), jump);
    } else {
      std::fill(f, f + w, std::uint8_t{0});
    }
    if (!noise.projector_shadows) return;
    float seen = 1e30f;
    for (int k = 0; k < w; ++k) {
      const int u = projector_right ? w - 1 - k : k;
      if (d[u] == 0) continue;
      const float column = (projector_right ? static_cast<float>(u) : -static_cast<float>(u)) - offset[d[u]];
      if (column >= seen) {
        f[u] |= kShadowed;
      } else {
        seen = column;
      }
    }
  });
}

// The windows of view `role` that another sensor's projector also lights (that sensor
// sees the window's center point: its depth there agrees within 2 % + 10 mm), and of
// those the ones lost, with probability `dropout`.
void MarkInterference(double dropout, std::uint64_t key, const PerCamera<const PinholeCamera*>& cameras,
                      CameraRole role, const PerCamera<const cv::Mat*>& perfect, cv::Mat* lost) {
  const PinholeCamera& camera = *cameras[role];
  const cv::Mat& depth = *perfect[role];
  *lost = PaddedImage(cv::Size((depth.cols + kWindow - 1) / kWindow, (depth.rows + kWindow - 1) / kWindow), CV_8UC1);
  lost->setTo(0);
  // Per other sensor: p_O = R p_C + t (mm) from this camera's frame, and its intrinsics.
  struct Other {
    Eigen::Matrix3f R;
    Eigen::Vector3f t;
    CameraIntrinsics k;
    const cv::Mat* depth;
  };
  std::vector<Other> others;
  for (CameraRole other : kCameraRoles) {
    if (other == role || perfect[other] == nullptr || cameras[other] == nullptr) continue;
    const Eigen::Isometry3d X_OC = cameras[other]->X_CW() * camera.X_WC();
    others.push_back(Other{X_OC.linear().cast<float>(), (1e3 * X_OC.translation()).cast<float>(),
                           cameras[other]->intrinsics(), perfect[other]});
  }
  if (others.empty()) return;
  const CameraIntrinsics& in = camera.intrinsics();
  const auto threshold = static_cast<std::uint64_t>(std::lround(dropout * 65536.0));
  tbb::parallel_for(0, lost->rows, [&](int j) {
    for (int i = 0; i < lost->cols; ++i) {
      const int u = std::min(i * kWindow + kWindow / 2, depth.cols - 1);
      const int v = std::min(j * kWindow + kWindow / 2, depth.rows - 1);
      const std::uint16_t z = depth.at<std::uint16_t>(v, u);
      if (z == 0) continue;
      const Eigen::Vector3f p_C(static_cast<float>((u - in.cx) / in.fx) * z, static_cast<float>((v - in.cy) / in.fy) * z, z);
      bool lit = false;
      for (const Other& other : others) {
        const Eigen::Vector3f p_O = other.R * p_C + other.t;
        if (!(p_O.z() > 0)) continue;
        const int uo = FloorToInt(static_cast<float>(other.k.fx) * p_O.x() / p_O.z() + static_cast<float>(other.k.cx) + 0.5f);
        const int vo = FloorToInt(static_cast<float>(other.k.fy) * p_O.y() / p_O.z() + static_cast<float>(other.k.cy) + 0.5f);
        if (uo < 0 || vo < 0 || uo >= other.depth->cols || vo >= other.depth->rows) continue;
        const float seen_mm = other.depth->at<std::uint16_t>(vo, uo);
        if (seen_mm > 0 && std::abs(seen_mm - p_O.z()) < 0.02f * p_O.z() + 10.0f) {
          lit = true;
          break;
        }
      }
      const std::uint64_t window = static_cast<std::uint64_t>(j) * 4096u + static_cast<std::uint64_t>(i);
      if (lit && (HashBits(key, window) >> 48) < threshold) lost->at<std::uint8_t>(j, i) = 1;
    }
  });
}

// Nguyen's angle ratio per window, from the perfect depth's slopes at the window center.
void AngleRatios(const PinholeCamera& camera, double jump_m, const cv::Mat& depth, cv::Mat* ratio_image) {
  ratio_image->create((depth.rows + kWindow - 1) / kWindow, (depth.cols + kWindow - 1) / kWindow, CV_32FC1);
  const CameraIntrinsics& in = camera.intrinsics();
  const auto fx = static_cast<float>(in.fx);
  const auto jump_mm = static_cast<float>(jump_m * 1000.0);
  const std::vector<float>& ratio = AngleRatio();
  const int w = depth.cols;
  const int h = depth.rows;
  const auto at = [&](int u, int v) -> float { return depth.ptr<std::uint16_t>(v)[u]; };
  // A neighbour's depth difference, or none (a jump or no return): one-sided at edges.
  const auto slope = [&](float z, float before, float after) -> float {
    const bool b = before > 0 && std::abs(before - z) < jump_mm;
    const bool a = after > 0 && std::abs(after - z) < jump_mm;
    if (a && b) return 0.5f * (after - before);
    if (a) return after - z;
    if (b) return z - before;
    return 0.0f;
  };
  tbb::parallel_for(0, ratio_image->rows, [&](int j) {
    for (int i = 0; i < ratio_image->cols; ++i) {
      const int u = std::min(i * kWindow + kWindow / 2, w - 1);
      const int v = std::min(j * kWindow + kWindow / 2, h - 1);
      const float z = at(u, v);
      float r = 0;
      if (z > 0) {
        const float zu = slope(z, u > 0 ? at(u - 1, v) : 0.0f, u + 1 < w ? at(u + 1, v) : 0.0f);
        const float zv = slope(z, v > 0 ? at(u, v - 1) : 0.0f, v + 1 < h ? at(u, v + 1) : 0.0f);
        // The normal of P(u, v) = z (x~, y~, 1) is parallel to (-z_u, -z_v, z_u x~ + z_v y~ + z / f),
        // and its dot product with the ray (x~, y~, 1) is z / f (per unit of that vector).
        const auto xt = static_cast<float>((u - in.cx) / in.fx);
        const auto yt = static_cast<float>((v - in.cy) / in.fy);
        const float m3 = zu * xt + zv * yt + z / fx;
        const float m2 = zu * zu + zv * zv + m3 * m3;
        const float r2 = xt * xt + yt * yt + 1.0f;
        const float cos2_theta = (z * z / (fx * fx)) / (m2 * r2);
        r = ratio[static_cast<std::size_t>(std::min(cos2_theta, 1.0f) * kCosSteps + 0.5f)];
      }
      ratio_image->at<float>(j, i) = r;
    }
  });
}

// The depth of one view from its perfect depth (see the header for the parts): per row,
// one draw of 64 bits for each pixel with a return, in order, then the row's noise many
// pixels at a time (noise_lanes.h).
void NoisyDepth(const SensorNoise& noise, std::uint64_t key, const PinholeCamera& camera, const cv::Mat& perfect,
                const DepthMaps& maps, cv::Mat* out) {
  HALFDR_CHECK(perfect.isContinuous() && out->data != perfect.data);
  const int w = perfect.cols;
  const int h = perfect.rows;
  NoisyDepthInputs in;
  in.width = w;
  in.height = h;
  in.perfect = perfect.ptr<std::uint16_t>();
  in.fb = static_cast<float>(camera.intrinsics().fx * noise.disparity_baseline_m * 1000.0);  // px mm
  in.step = static_cast<float>(noise.disparity_step_px);
  in.edge_threshold = static_cast<std::uint32_t>(std::lround(noise.edge_dropout * 65536.0));
  in.sigma_scale = static_cast<float>(noise.sigma_scale);
  in.jitter = noise.lateral_jitter;
  if (noise.composition == NoiseComposition::kTotal) {
    in.same_surface_mm = static_cast<int>(std::lround(noise.edge_jump_m * 1000.0));
    if (in.step > 0 && in.fb > 0) in.step_per_mm2 = in.step / in.fb;
  }
  in.normal = CoarseNormalQuantiles().data();
  const AxialTables& axial = Axial();
  in.sigma_mm = noise.axial == AxialNoise::kKhoshelham ? axial.khoshelham_mm.data()
                : noise.axial == AxialNoise::kNguyen   ? axial.nguyen_mm.data()
                                                       : nullptr;
  if (noise.axial == AxialNoise::kNguyen) in.angle_mm = axial.nguyen_angle_mm.data();
  // The quantized depth of every whole millimetre the table covers.
  std::vector<std::int32_t> quantized;
  if (in.step > 0) {
    quantized.assign(kDepthTableMm, 0);
    for (int mm = 1; mm < kDepthTableMm; ++mm) quantized[static_cast<std::size_t>(mm)] = QuantizedMm(in.fb, in.step, static_cast<float>(mm));
    in.quantized = quantized.data();
  }
  if (!maps.flags.empty()) {
    HALFDR_CHECK(maps.flags.isContinuous() && maps.flags.size() == perfect.size());
    in.flags = maps.flags.ptr<std::uint8_t>();
  }
  if (!maps.lost.empty()) {
    in.lost = maps.lost.ptr<std::uint8_t>();
    in.lost_stride = static_cast<int>(maps.lost.step1());
  }
  if (!maps.ratio.empty()) {
    in.ratio = maps.ratio.ptr<float>();
    in.ratio_stride = static_cast<int>(maps.ratio.step1());
  }
  const NoisyDepthRowFn noisy_row = ChooseNoisyDepthRow();
  tbb::parallel_for(0, h, [&](int v) {
    Random random(key, static_cast<std::uint64_t>(v));
    const std::uint16_t* row = perfect.ptr<std::uint16_t>(v);
    std::vector<std::uint64_t> bits(static_cast<std::size_t>(w));
    for (int u = 0; u < w; ++u) bits[static_cast<std::size_t>(u)] = row[u] != 0 ? random.Next() : 0;  // no return draws nothing
    noisy_row(in, v, bits.data(), out->ptr<std::uint16_t>(v));
  });
}

void NoisyColor(const SensorNoise& noise, std::uint64_t seed, int frame, CameraRole role, cv::Mat* color_bgr) {
  // The sensor's gains: once per camera, the same in every frame.
  float gain[3] = {1, 1, 1};
  if (noise.color_gain_sigma > 0) {
    const std::uint64_t gain_key = Key(seed, -2, role, kGainBits);
    for (int ch = 0; ch < 3; ++ch) {
      gain[ch] = static_cast<float>(std::max(0.0, 1.0 + noise.color_gain_sigma * NormalFromKey(gain_key + static_cast<std::uint64_t>(ch))));
    }
  }
  // Fixed point in 1/16 of a level: the gained value of each 8-bit level per channel, and
  // the noise of each of the 4096 quantiles.
  std::array<std::array<std::int32_t, 256>, 3> gained{};
  for (int ch = 0; ch < 3; ++ch) {
    for (int level = 0; level < 256; ++level) {
      gained[static_cast<std::size_t>(ch)][static_cast<std::size_t>(level)] =
          static_cast<std::int32_t>(std::lround(16.0 * level * gain[2 - ch]));  // BGR in memory; the gains are RGB
    }
  }
  const std::vector<float>& normal = CoarseNormalQuantiles();
  std::vector<std::int32_t> noise16(normal.size());
  for (std::size_t i = 0; i < normal.size(); ++i) noise16[i] = static_cast<std::int32_t>(std::lround(16.0 * noise.color_noise_sigma * normal[i]));
  const std::uint64_t color_key = Key(seed, frame, role, kColorBits);
  const bool draw = noise.color_noise_sigma > 0;
  const int w = color_bgr->cols;
  NoisyColorInputs in;
  for (int ch = 0; ch < 3; ++ch) in.gained[ch] = gained[static_cast<std::size_t>(ch)].data();
  in.noise16 = noise16.data();
  if (!draw) {
    // Nothing drawn: every pixel's noise is that of index 0, and each channel's new level a
    // function of its old one alone, NoisyColorPixel's for bits 0, applied as a table.
    cv::Mat table(1, 256, CV_8UC3);
    for (int level = 0; level < 256; ++level) {
      std::uint8_t bgr[3] = {static_cast<std::uint8_t>(level), static_cast<std::uint8_t>(level), static_cast<std::uint8_t>(level)};
      NoisyColorPixel(in, 0, bgr);
      table.at<cv::Vec3b>(0, level) = cv::Vec3b(bgr[0], bgr[1], bgr[2]);
    }
    cv::LUT(*color_bgr, table, *color_bgr);
    return;
  }
  const NoisyColorRowFn noisy_row = ChooseNoisyColorRow();
  tbb::parallel_for(0, color_bgr->rows, [&](int v) {
    // One 64-bit draw per pixel gives the three channels' noise, 12 bits each.
    std::vector<std::uint64_t> bits(static_cast<std::size_t>(w));
    Random random(color_key, static_cast<std::uint64_t>(v));
    for (std::uint64_t& b : bits) b = random.Next();
    noisy_row(in, w, bits.data(), color_bgr->ptr<std::uint8_t>(v));
  });
}

}  // namespace

const char* ToString(AxialNoise model) { return NameOf(kAxialNoiseNames, model); }

AxialNoise ParseAxialNoise(const std::string& text, const std::string& what) {
  for (AxialNoise model : {AxialNoise::kNone, AxialNoise::kKhoshelham, AxialNoise::kNguyen}) {
    if (text == ToString(model)) return model;
  }
  throw InputError(what + " (\"" + text + "\") should be none, khoshelham or nguyen");
}

double NormalFromKey(std::uint64_t key) { return NormalQuantiles()[SplitMix64(key) >> 48]; }

const char* ToString(NoiseComposition composition) { return NameOf(kNoiseCompositionNames, composition); }

NoiseComposition ParseNoiseComposition(const std::string& text, const std::string& what) {
  if (const std::optional<NoiseComposition> c = ValueNamed(kNoiseCompositionNames, text)) return *c;
  throw InputError(what + " (\"" + text + "\") should be " + NameChoice(kNoiseCompositionNames));
}

SensorNoise XtionNoise(NoiseComposition composition) {
  SensorNoise n;
  n.axial = AxialNoise::kNguyen;
  n.composition = composition;
  n.disparity_step_px = 1.0 / 8.0;
  n.lateral_jitter = true;
  n.projector_shadows = true;
  n.edge_dropout = 0.5;
  n.interference_dropout = 0.05;
  n.color_noise_sigma = 2.0;
  n.color_gain_sigma = 0.03;
  return n;
}

void ScaleNoise(double level, SensorNoise* noise) {
  HALFDR_CHECK(level >= 0 && noise != nullptr);
  if (level == 0) {
    noise->axial = AxialNoise::kNone;
    noise->lateral_jitter = false;
  }
  noise->sigma_scale *= level;
  noise->edge_dropout = std::min(1.0, noise->edge_dropout * level);
  noise->interference_dropout = std::min(1.0, noise->interference_dropout * level);
  noise->color_noise_sigma *= level;
  noise->color_gain_sigma *= level;
}

void ApplySensorNoise(const SensorNoise& noise, std::uint64_t seed, int frame, const SensorImages& images) {
  if (!noise.any()) return;
  // The perfect depths, read by every view's noise (jitter reads neighbours; interference
  // reads the other sensors).
  PerCamera<cv::Mat> perfect;
  PerCamera<const cv::Mat*> perfect_of{};
  for (CameraRole role : kCameraRoles) {
    if (images.depth_mm[role] == nullptr) continue;
    HALFDR_CHECK(images.depth_mm[role]->type() == CV_16UC1 && images.camera[role] != nullptr);
    if (noise.any_depth()) {
      perfect[role] = PaddedImage(images.depth_mm[role]->size(), CV_16UC1);
      images.depth_mm[role]->copyTo(perfect[role]);
      perfect_of[role] = &perfect[role];
    }
  }
  for (CameraRole role : kCameraRoles) {
    if (!images.deliver[role]) continue;
    if (noise.any_depth() && images.depth_mm[role] != nullptr) {
      const PinholeCamera& camera = *images.camera[role];
      DepthMaps maps;
      if (noise.projector_shadows || noise.edge_dropout > 0) MarkShadowsAndEdges(noise, camera.intrinsics().fx, perfect[role], &maps.flags);
      if (noise.interference_dropout > 0) {
        MarkInterference(noise.interference_dropout, Key(seed, frame, role, kInterferenceBits), images.camera, role,
                         perfect_of, &maps.lost);
      }
      if (noise.lateral_jitter || noise.axial == AxialNoise::kNguyen) AngleRatios(camera, noise.edge_jump_m, perfect[role], &maps.ratio);
      NoisyDepth(noise, Key(seed, frame, role, kDepthBits), camera, perfect[role], maps, images.depth_mm[role]);
    }
    if (noise.any_color() && images.color_bgr[role] != nullptr) {
      HALFDR_CHECK(images.color_bgr[role]->type() == CV_8UC3);
      NoisyColor(noise, seed, frame, role, images.color_bgr[role]);
    }
  }
}

void ApplyColorResponse(const SensorNoise& noise, std::uint64_t seed, CameraRole role, cv::Mat* color_bgr) {
  HALFDR_CHECK(color_bgr != nullptr && color_bgr->type() == CV_8UC3);
  if (!(noise.color_gain_sigma > 0)) return;
  SensorNoise gains_only;
  gains_only.color_gain_sigma = noise.color_gain_sigma;
  NoisyColor(gains_only, seed, 0, role, color_bgr);  // no noise: the frame does not matter
}

void ApplySensorNoise(const SensorNoise& noise, std::uint64_t seed, int frame, CameraRole role,
                      const PinholeCamera& camera, cv::Mat* depth_mm, cv::Mat* color_bgr) {
  HALFDR_CHECK(depth_mm != nullptr && color_bgr != nullptr);
  SensorImages images;
  images.camera[role] = &camera;
  images.depth_mm[role] = depth_mm;
  images.color_bgr[role] = color_bgr;
  images.deliver = {false, false, false};
  images.deliver[role] = true;
  ApplySensorNoise(noise, seed, frame, images);
}

}  // namespace halfdr::sim
