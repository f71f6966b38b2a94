#pragma once

// What an Xtion-class structured-light sensor does to a perfect rendering (method.md,
// section 4), applied to the views a sensor delivers (never to the arm-free views and the
// ground truth). Every part is off unless the scene's sensor model switches it on; the
// noise is drawn from a counter-based generator keyed by (scene seed, frame, camera,
// pixel), so the same scene and seed give the same bytes whatever the threading.
//
// Depth, in this order:
//   axial noise    Khoshelham & Oude Elberink 2012: sigma_z = 1.425e-3 z^2 m (z in m)
//   quantization   disparity d = f b / z rounded to 1/step px (Barron & Malik 2013 as
//                  used by Handa et al. 2014, ICL-NUIM: b = 0.075 m, step 1/8 px), with
//                  the camera's own focal length f
// Color: a gain per sensor and channel (white balance and exposure differ between
// sensors), drawn once per camera, and Gaussian image noise per pixel and channel.

#include <cstdint>

#include <opencv2/core.hpp>

#include "halfdr/camera.h"
#include "halfdr/rig.h"

namespace halfdr::sim {

struct SensorNoise {
  bool axial_noise = false;          // Khoshelham & Oude Elberink
  double disparity_step_px = 0;      // 0: no quantization; 1/8 for an Xtion
  double projector_baseline_m = 0.075;
  double color_noise_sigma = 0;      // 8-bit levels
  double color_gain_sigma = 0;       // relative, per sensor and channel
  bool any() const {
    return axial_noise || disparity_step_px > 0 || color_noise_sigma > 0 || color_gain_sigma > 0;
  }
};

// The Xtion preset's noise (README.md, "Scene file").
SensorNoise XtionNoise();

// Applies the noise to one delivered view in place: depth CV_16UC1 mm (0 stays 0),
// color CV_8UC3. `frame` is the frame index (-1 for the past image).
void ApplySensorNoise(const SensorNoise& noise, std::uint64_t seed, int frame, CameraRole role,
                      const PinholeCamera& camera, cv::Mat* depth_mm, cv::Mat* color_bgr);

// A standard normal number from a 64-bit key (splitmix64, then a table of the normal's
// quantiles at 2^16 levels): the same key, the same number.
double NormalFromKey(std::uint64_t key);

}  // namespace halfdr::sim
