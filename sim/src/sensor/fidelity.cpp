// The sensor model against the published figures (fidelity.h; docs/method.md#sensor-fidelity).

#include "halfdr/sim/sensor/fidelity.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/sim/sensor/sensor_noise.h"

namespace halfdr::sim {

namespace {

// A frontal or tilted plane and, when board_m > 0, a frontal board at depth_m before a wall
// at depth_m + board_m: the perfect depth (range cut as the sensor does), each pixel's
// published variance in m^2, and for the board 1 on it, 2 within 2 px of its vertical edges.
struct PlaneImages {
  cv::Mat depth_mm, published_m2, board;
};

// The board's half size in normalized image coordinates.
constexpr double kBoardHalf = 0.15;

PlaneImages Render(const CameraIntrinsics& k, const SensorModel& model, double depth_m, double angle_rad, double board_m) {
  PlaneImages out;
  out.depth_mm = cv::Mat::zeros(k.height, k.width, CV_16UC1);
  out.published_m2 = cv::Mat::zeros(k.height, k.width, CV_64FC1);
  out.board = cv::Mat::zeros(k.height, k.width, CV_8UC1);
  const double s = std::sin(angle_rad);
  const double c = std::cos(angle_rad);
  const double edge_px = 2.0 / k.fx;  // 2 px in normalized coordinates
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const double x = (u - k.cx) / k.fx;
      const double y = (v - k.cy) / k.fy;
      // The plane through (0, 0, depth) with normal (sin a, 0, cos a): the point t (x, y, 1).
      double z = 0, cos_incidence = 0;
      const bool on_board = board_m > 0 && std::abs(x) < kBoardHalf && std::abs(y) < kBoardHalf;
      if (board_m > 0) {
        z = on_board ? depth_m : depth_m + board_m;
        cos_incidence = 1 / std::sqrt(x * x + y * y + 1);
        const bool near_edge = std::abs(y) < kBoardHalf && std::abs(std::abs(x) - kBoardHalf) < edge_px;
        out.board.at<std::uint8_t>(v, u) = near_edge ? 2 : on_board ? 1 : 0;
      } else {
        const double denominator = x * s + c;
        if (!(denominator > 1e-6)) continue;
        z = depth_m * c / denominator;
        cos_incidence = denominator / std::sqrt(x * x + y * y + 1);
      }
      if (z < model.min_depth_m || z > model.max_depth_m) continue;
      out.depth_mm.at<std::uint16_t>(v, u) = DepthMToMm(z);
      const double theta = std::acos(std::min(1.0, cos_incidence));
      const double sigma = NguyenSigmaM(z, theta);
      out.published_m2.at<double>(v, u) = sigma * sigma;
    }
  }
  return out;
}

// The perfect depth through the model's noise, frame by frame, stacked.
struct Noisy {
  cv::Mat perfect, noisy, published_m2, where;
};
Noisy ThroughModel(const SensorModel& model, const CameraIntrinsics& k, std::uint64_t seed, int frames,
                   const PlaneImages& plane, const cv::Mat& where) {
  CameraIntrinsics pinhole = k;
  pinhole.distortion.clear();
  const PinholeCamera camera(pinhole, Eigen::Isometry3d::Identity());
  std::vector<cv::Mat> perfect, noisy, published, masks;
  for (int f = 0; f < frames; ++f) {
    cv::Mat depth = plane.depth_mm.clone();
    cv::Mat color = cv::Mat::zeros(k.height, k.width, CV_8UC3);
    ApplySensorNoise(model.noise, seed, f, CameraRole::kCenter, camera, &depth, &color);
    perfect.push_back(plane.depth_mm);
    noisy.push_back(depth);
    published.push_back(plane.published_m2);
    masks.push_back(where);
  }
  Noisy out;
  cv::vconcat(perfect, out.perfect);
  cv::vconcat(noisy, out.noisy);
  cv::vconcat(published, out.published_m2);
  cv::vconcat(masks, out.where);
  return out;
}

// The most common difference between adjacent depth levels that hold at least 0.2 % of the
// window's depths each (the levels of the quantization that the noise visits often).
double StepSeen(const cv::Mat& noisy, const cv::Mat& where) {
  std::map<int, int> levels;
  int total = 0;
  for (int v = 0; v < noisy.rows; ++v) {
    for (int u = 0; u < noisy.cols; ++u) {
      const int z = noisy.at<std::uint16_t>(v, u);
      if (z == 0 || where.at<std::uint8_t>(v, u) == 0) continue;
      ++levels[z];
      ++total;
    }
  }
  std::vector<int> kept;
  for (const auto& [z, n] : levels) {
    if (n * 500 >= total) kept.push_back(z);
  }
  std::map<int, int> differences;
  for (std::size_t i = 1; i < kept.size(); ++i) ++differences[kept[i] - kept[i - 1]];
  int best = 0, count = 0;
  for (const auto& [d, n] : differences) {
    if (n > count) {
      best = d;
      count = n;
    }
  }
  return best;
}

cv::Mat Window(const CameraIntrinsics& k, int half_u, int half_v) {
  cv::Mat where = cv::Mat::zeros(k.height, k.width, CV_8UC1);
  const int cu = static_cast<int>(std::lround(k.cx));
  const int cv_ = static_cast<int>(std::lround(k.cy));
  where(cv::Rect(std::max(0, cu - half_u), std::max(0, cv_ - half_v), std::min(k.width, 2 * half_u + 1),
                 std::min(k.height, 2 * half_v + 1)))
      .setTo(1);
  return where;
}

PlaneFigures Plane(const SensorModel& model, const CameraIntrinsics& k, std::uint64_t seed, int frames, double depth_m,
                   double angle_deg, const cv::Mat& where) {
  const PlaneImages plane = Render(k, model, depth_m, DegToRad(angle_deg), 0);
  const Noisy n = ThroughModel(model, k, seed, frames, plane, where);
  const SurfaceSigma s = MeasureSurface(n.perfect, n.noisy, n.published_m2, n.where);
  PlaneFigures out;
  out.depth_m = depth_m;
  out.angle_deg = angle_deg;
  out.pixels = s.pixels;
  out.measured = s.measured;
  out.sigma_mm = s.sigma_mm;
  out.published_mm = s.published_mm;
  out.no_depth = s.no_depth;
  out.step_mm = angle_deg == 0 ? StepSeen(n.noisy, n.where) : 0;
  out.expected_step_mm =
      1e3 * DisparityDepthStepM(depth_m, model.noise.disparity_step_px, k.fx, model.noise.disparity_baseline_m);
  return out;
}

nlohmann::ordered_json PlaneJson(const PlaneFigures& p) {
  return {{"depth_m", p.depth_m},       {"angle_deg", p.angle_deg},     {"pixels", p.pixels},
          {"measured", p.measured},     {"sigma_mm", p.sigma_mm},       {"nguyen_mm", p.published_mm},
          {"ratio", p.ratio()},         {"no_depth", p.no_depth},       {"step_mm", p.step_mm},
          {"expected_step_mm", p.expected_step_mm}};
}

}  // namespace

double NguyenSigmaM(double z_m, double theta_rad) {
  const double ratio = theta_rad / (kPi / 2 - std::min(theta_rad, DegToRad(89.9)));
  return 0.0012 + 0.0019 * (z_m - 0.4) * (z_m - 0.4) + 0.0001 / std::sqrt(z_m) * ratio * ratio;
}

double DisparityDepthStepM(double z_m, double step_px, double fx_px, double baseline_m) {
  return step_px > 0 ? z_m * z_m * step_px / (fx_px * baseline_m) : 0;
}

SurfaceSigma MeasureSurface(const cv::Mat& perfect, const cv::Mat& noisy, const cv::Mat& published_m2, const cv::Mat& where) {
  HALFDR_CHECK(perfect.type() == CV_16UC1 && noisy.type() == CV_16UC1 && published_m2.type() == CV_64FC1 &&
               perfect.size() == noisy.size() && perfect.size() == published_m2.size());
  SurfaceSigma out;
  std::vector<double> errors, variances;
  int lost = 0;
  for (int v = 0; v < perfect.rows; ++v) {
    for (int u = 0; u < perfect.cols; ++u) {
      const int z = perfect.at<std::uint16_t>(v, u);
      if (z == 0 || (!where.empty() && where.at<std::uint8_t>(v, u) == 0)) continue;
      ++out.pixels;
      const int measured = noisy.at<std::uint16_t>(v, u);
      if (measured == 0) {
        ++lost;
        continue;
      }
      errors.push_back(measured - z);
      variances.push_back(published_m2.at<double>(v, u));
    }
  }
  out.no_depth = out.pixels > 0 ? static_cast<double>(lost) / out.pixels : 0;
  if (errors.empty()) return out;
  // Outliers (a jitter shift across an edge) are left out: beyond 5 standard deviations
  // of the rest, clipped until none is left (quantized depths have too few levels for a
  // median-based sigma).
  std::vector<char> kept(errors.size(), 1);
  double sum = 0, sum2 = 0, published = 0;
  for (int round = 0; round < 10; ++round) {
    sum = sum2 = published = 0;
    out.measured = 0;
    for (std::size_t i = 0; i < errors.size(); ++i) {
      if (!kept[i]) continue;
      ++out.measured;
      sum += errors[i];
      sum2 += errors[i] * errors[i];
      published += variances[i];
    }
    const double n = out.measured;
    const double mean = sum / n;
    const double sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    bool dropped = false;
    for (std::size_t i = 0; i < errors.size(); ++i) {
      if (kept[i] && std::abs(errors[i] - mean) > std::max(5 * sd, 1.0)) {
        kept[i] = 0;
        dropped = true;
      }
    }
    if (!dropped) break;
  }
  const double n = out.measured;
  out.sigma_mm = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : 0;
  out.published_mm = n > 0 ? 1e3 * std::sqrt(published / n) : 0;
  return out;
}

nlohmann::ordered_json FidelityReport::ToJson() const {
  nlohmann::ordered_json out;
  out["sensor"] = sensor;
  out["fx_px"] = fx_px;
  out["frontal"] = nlohmann::ordered_json::array();
  for (const PlaneFigures& p : frontal) out["frontal"].push_back(PlaneJson(p));
  out["tilted"] = nlohmann::ordered_json::array();
  for (const PlaneFigures& p : tilted) out["tilted"].push_back(PlaneJson(p));
  out["edges"] = nlohmann::ordered_json::array();
  for (const EdgeFigures& e : edges) {
    out["edges"].push_back({{"depth_m", e.depth_m},
                            {"edge_pixels", e.edge_pixels},
                            {"edge_no_depth", e.edge_no_depth},
                            {"interior_pixels", e.interior_pixels},
                            {"interior_no_depth", e.interior_no_depth}});
  }
  return out;
}

std::vector<DepthBin> CheckSurfaceFidelity(const SensorModel& model, const CameraIntrinsics& camera, std::uint64_t seed,
                                           const std::vector<cv::Mat>& perfect_depths, const std::vector<double>& edges_m) {
  HALFDR_CHECK(edges_m.size() >= 2);
  CameraIntrinsics pinhole = camera;
  pinhole.distortion.clear();
  const PinholeCamera pinhole_camera(pinhole, Eigen::Isometry3d::Identity());
  const int jump_mm = static_cast<int>(std::lround(model.noise.edge_jump_m * 1000));
  std::vector<cv::Mat> perfect, noisy, published, smooth;
  for (std::size_t f = 0; f < perfect_depths.size(); ++f) {
    const cv::Mat& depth = perfect_depths[f];
    HALFDR_CHECK(depth.type() == CV_16UC1 && depth.rows == camera.height && depth.cols == camera.width);
    // Beside a jump or a pixel without depth, within 2 px: not smooth.
    cv::Mat rough = cv::Mat::zeros(depth.size(), CV_8UC1);
    cv::Mat variance = cv::Mat::zeros(depth.size(), CV_64FC1);
    const auto z_at = [&](int u, int v) { return static_cast<int>(depth.at<std::uint16_t>(v, u)); };
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const int z = z_at(u, v);
        bool edge = z == 0 || u == 0 || v == 0 || u + 1 == depth.cols || v + 1 == depth.rows;
        for (const auto& [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          if (edge) break;
          const int n = z_at(u + du, v + dv);
          edge = n == 0 || std::abs(n - z) > jump_mm;
        }
        rough.at<std::uint8_t>(v, u) = edge ? 1 : 0;
      }
    }
    cv::dilate(rough, rough, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
    // The published variance from each smooth pixel's normal: central differences of the
    // back-projected points two pixels either way.
    const auto point = [&](int u, int v) {
      const double z = z_at(u, v) * 1e-3;
      return Eigen::Vector3d((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
    };
    for (int v = 2; v + 2 < depth.rows; ++v) {
      for (int u = 2; u + 2 < depth.cols; ++u) {
        if (rough.at<std::uint8_t>(v, u) != 0) continue;
        const Eigen::Vector3d normal = (point(u + 2, v) - point(u - 2, v)).cross(point(u, v + 2) - point(u, v - 2));
        const Eigen::Vector3d ray = point(u, v);
        const double cos_incidence = std::abs(normal.dot(ray)) / (normal.norm() * ray.norm());
        const double sigma = NguyenSigmaM(ray.z(), std::acos(std::min(1.0, cos_incidence)));
        variance.at<double>(v, u) = sigma * sigma;
      }
    }
    cv::Mat through = depth.clone();
    cv::Mat color = cv::Mat::zeros(depth.size(), CV_8UC3);
    ApplySensorNoise(model.noise, seed, static_cast<int>(f), CameraRole::kCenter, pinhole_camera, &through, &color);
    perfect.push_back(depth);
    noisy.push_back(through);
    published.push_back(variance);
    smooth.push_back(rough == 0);
  }
  cv::Mat all_perfect, all_noisy, all_published, all_smooth;
  cv::vconcat(perfect, all_perfect);
  cv::vconcat(noisy, all_noisy);
  cv::vconcat(published, all_published);
  cv::vconcat(smooth, all_smooth);
  std::vector<DepthBin> bins;
  for (std::size_t i = 0; i + 1 < edges_m.size(); ++i) {
    DepthBin bin;
    bin.from_m = edges_m[i];
    bin.to_m = edges_m[i + 1];
    cv::Mat in_bin;
    cv::inRange(all_perfect, cv::Scalar(std::ceil(bin.from_m * 1e3)), cv::Scalar(std::ceil(bin.to_m * 1e3) - 1), in_bin);
    bin.figures = MeasureSurface(all_perfect, all_noisy, all_published, in_bin & all_smooth);
    bins.push_back(bin);
  }
  return bins;
}

FidelityReport CheckFidelity(const SensorModel& model, const CameraIntrinsics& camera, std::uint64_t seed, int frames) {
  HALFDR_CHECK(frames >= 1);
  FidelityReport report;
  report.sensor = model.name;
  report.fx_px = camera.fx;
  const cv::Mat frontal_window = Window(camera, 100, 100);
  for (double z : {0.8, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5}) {
    report.frontal.push_back(Plane(model, camera, seed, frames, z, 0, frontal_window));
  }
  // A narrow column about the image center: the tilted plane's depth changes fast across it.
  const cv::Mat column = Window(camera, 8, 100);
  for (double angle : {0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0}) {
    report.tilted.push_back(Plane(model, camera, seed, 4 * frames, 1.5, angle, column));
  }
  for (double z : {1.0, 2.0, 3.0}) {
    const PlaneImages board = Render(camera, model, z, 0, 0.5);
    const Noisy n = ThroughModel(model, camera, seed, frames, board, board.board);
    EdgeFigures e;
    e.depth_m = z;
    // Inside: more than 10 px from every edge of the board.
    const double inner = kBoardHalf - 10.0 / camera.fx;
    for (int v = 0; v < n.noisy.rows; ++v) {
      const double y = (v % camera.height - camera.cy) / camera.fy;
      for (int u = 0; u < n.noisy.cols; ++u) {
        const double x = (u - camera.cx) / camera.fx;
        const bool edge = n.where.at<std::uint8_t>(v, u) == 2;
        const bool interior = std::abs(x) < inner && std::abs(y) < inner;
        if (!edge && !interior) continue;
        const bool lost = n.noisy.at<std::uint16_t>(v, u) == 0;
        (edge ? e.edge_pixels : e.interior_pixels) += 1;
        (edge ? e.edge_no_depth : e.interior_no_depth) += lost ? 1 : 0;
      }
    }
    e.edge_no_depth /= std::max(1, e.edge_pixels);
    e.interior_no_depth /= std::max(1, e.interior_pixels);
    report.edges.push_back(e);
  }
  return report;
}

}  // namespace halfdr::sim
