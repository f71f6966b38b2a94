#pragma once

// How a sensor model's depth compares with what real Kinect-class sensors were measured at
// (`halfdr sensor check`; docs/method.md#sensor-fidelity). Planes at 0.8 to 3.5 m, frontal
// and tilted 0 to 70 degrees, are rendered exactly (one depth per pixel, by intersecting
// each pixel's ray with the plane) and put through the model's depth noise; the figures
// are the total depth sigma beside Nguyen, Izadi and Lovell's (2012) total at the same
// depths and angles, the fraction of pixels without depth, and the depth step seen beside
// the disparity quantization's. A frontal board before a wall gives the losses near its
// edge.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "halfdr/geometry/camera.h"
#include "halfdr/sim/sensor/sensor_model.h"

namespace halfdr::sim {

// Nguyen et al.'s axial sigma in m at depth z_m (m) and incidence theta_rad (between the
// ray and the surface normal): 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) theta^2 /
// (pi/2 - theta)^2, measured on a real sensor's depth (quantization included).
double NguyenSigmaM(double z_m, double theta_rad);

// The depth step of a disparity quantized to step_px (fx in px, baseline in m) at z_m: z^2
// step / (fx b), in m; 0 without quantization.
double DisparityDepthStepM(double z_m, double step_px, double fx_px, double baseline_m);

// The figures of one plane, over the pixels of its measured window.
struct PlaneFigures {
  double depth_m = 0;     // along the optical axis, at the image center
  double angle_deg = 0;   // the plane's tilt about the camera's vertical axis
  int pixels = 0;         // in the window
  int measured = 0;       // of those, with depth and not outliers (MeasureSurface)
  double sigma_mm = 0;    // the standard deviation of noisy - perfect depth over the measured pixels
  double published_mm = 0;  // Nguyen's total, root mean square over the same pixels
  double no_depth = 0;      // the window's fraction without depth
  double step_mm = 0;       // the most common difference between two adjacent depth levels seen; 0: none
  double expected_step_mm = 0;  // the disparity quantization's at depth_m (DisparityDepthStepM); 0: none
  double ratio() const { return published_mm > 0 ? sigma_mm / published_mm : 0; }
};

// A frontal board before a wall 0.5 m behind it: the fraction without depth within 2 px of
// the board's vertical edges, and inside the board away from them.
struct EdgeFigures {
  double depth_m = 0;
  int edge_pixels = 0, interior_pixels = 0;
  double edge_no_depth = 0, interior_no_depth = 0;
};

// A surface's noise against its perfect depth, as the planes are measured: the pixels with
// perfect depth where `where` is nonzero (or everywhere when it is empty). Outliers (a
// jitter shift across an edge) are left out: errors more than 5 standard deviations of the
// rest from their mean, clipped until none is left.
struct SurfaceSigma {
  int pixels = 0, measured = 0;
  double sigma_mm = 0, published_mm = 0, no_depth = 0;
};
// `perfect` and `noisy` are CV_16UC1 mm; `published_m2` (CV_64FC1) holds each pixel's
// published variance in m^2.
SurfaceSigma MeasureSurface(const cv::Mat& perfect, const cv::Mat& noisy, const cv::Mat& published_m2, const cv::Mat& where);

// A scene's smooth surfaces (pixels more than 2 px from a depth jump of edge_jump_m or a
// pixel without depth), by depth: the perfect depths given (CV_16UC1 mm, e.g. the center
// sensor's over some frames) through the model's noise, frame i with draw i, each pixel's
// published variance from its normal (central differences of the back-projected depth).
struct DepthBin {
  double from_m = 0, to_m = 0;  // [from, to)
  SurfaceSigma figures;
};
std::vector<DepthBin> CheckSurfaceFidelity(const SensorModel& model, const CameraIntrinsics& camera, std::uint64_t seed,
                                           const std::vector<cv::Mat>& perfect_depths, const std::vector<double>& edges_m);

struct FidelityReport {
  std::string sensor;
  double fx_px = 0;
  std::vector<PlaneFigures> frontal;  // 0.8 to 3.5 m
  std::vector<PlaneFigures> tilted;   // at 1.5 m, 0 to 70 degrees
  std::vector<EdgeFigures> edges;     // boards at 1, 2 and 3 m
  nlohmann::ordered_json ToJson() const;
};

// The check of `model`'s depth noise through `camera` (its intrinsics; distortion is left
// out) with the noise drawn from `seed`, each plane over `frames` frames of draws.
FidelityReport CheckFidelity(const SensorModel& model, const CameraIntrinsics& camera, std::uint64_t seed, int frames);

}  // namespace halfdr::sim
