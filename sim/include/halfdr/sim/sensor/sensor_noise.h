#pragma once

// What an Xtion-class structured-light sensor does to a perfect rendering (docs/method.md#sensor-noise), applied to the views the sensors deliver (never to the arm-free views and
// the ground truth). Every part is off unless the scene's sensor model switches it on; the
// noise is drawn from a counter-based generator keyed by (scene seed, frame, camera,
// pixel), so the same scene and seed give the same bytes whatever the threading.
//
// Depth, for each pixel, from the perfect depth images of the three sensors:
//   lateral jitter  the pixel reads the perfect depth of a neighbour shifted by
//                   round(sigma_L N(0,1)) in u and v; Nguyen, Izadi & Lovell 2012:
//                   sigma_L = 0.8 + 0.035 theta / (pi/2 - theta) px, theta the angle
//                   between the viewing ray and the surface normal
//   projector       no return where the IR projector, offset along the camera's x axis,
//   shadows         does not light the point: along an image row the projector sees the
//                   points in the order the camera does, and a point whose projector
//                   column is not left of every point on its projector side is shadowed
//   ragged edges    a pixel beside a depth jump is lost with a probability
//   interference    a 4 x 4 pixel window whose surface another sensor's projector also
//                   lights is lost with a probability (two dot patterns defeat the
//                   matching); "lights" is tested against that sensor's depth image
//   axial noise     Khoshelham & Oude Elberink 2012: sigma_z = 1.425e-3 z^2 m, or
//                   Nguyen et al. 2012: sigma_z = 0.0012 + 0.0019 (z - 0.4)^2
//                   + 0.0001 / sqrt(z) theta^2 / (pi/2 - theta)^2 m (z in m)
//   quantization    disparity d = f b / z rounded to 1/step px (Barron & Malik 2013 as
//                   used by Handa et al. 2014, ICL-NUIM: b = 0.075 m, step 1/8 px), with
//                   the camera's own focal length f
// How the parts add up (NoiseComposition): the published axial sigmas were fitted to real
// sensors' depth, so they are the total on a smooth surface, quantization included. The
// total composition draws the axial noise so that with the quantization it makes that
// total (sigma_a^2 = sigma_z^2 - step_z^2 / 12, step_z = z^2 step / (f b) the depth step),
// and the lateral jitter moves only depth edges: a shift that lands on the same surface
// (within edge_jump_m) reads the pixel itself. The stacked composition adds every part
// on top of the others, as halfdr 0.1.0 did (the xtion_stacked preset): 1.2 to 1.6 times
// the published total. docs/method.md#how-the-parts-add-up.
// Color: a gain per sensor and channel (white balance and exposure differ between
// sensors), drawn once per camera, and Gaussian image noise per pixel and channel.
// The timing (unsynchronized sensors) is the simulator's part: SensorModel in sensor_model.h.

#include <array>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "halfdr/common/enum_names.h"
#include "halfdr/geometry/camera.h"
#include "halfdr/geometry/rig.h"

namespace halfdr::sim {

enum class AxialNoise { kNone, kKhoshelham, kNguyen };
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<AxialNoise>, 3> kAxialNoiseNames{{
    {AxialNoise::kNone, "none"},
    {AxialNoise::kKhoshelham, "khoshelham"},
    {AxialNoise::kNguyen, "nguyen"},
}};
const char* ToString(AxialNoise model);
// "none", "khoshelham" or "nguyen"; throws InputError naming `what` otherwise.
AxialNoise ParseAxialNoise(const std::string& text, const std::string& what);

enum class NoiseComposition { kTotal, kStacked };
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<NoiseComposition>, 2> kNoiseCompositionNames{{
    {NoiseComposition::kTotal, "total"},
    {NoiseComposition::kStacked, "stacked"},
}};
const char* ToString(NoiseComposition composition);
// "total" or "stacked"; throws InputError naming `what` otherwise.
NoiseComposition ParseNoiseComposition(const std::string& text, const std::string& what);

struct SensorNoise {
  AxialNoise axial = AxialNoise::kNone;
  NoiseComposition composition = NoiseComposition::kTotal;
  double disparity_step_px = 0;         // 0: no quantization; 1/8 for an Xtion
  double disparity_baseline_m = 0.075;  // b of the disparity (projector to IR camera)
  bool lateral_jitter = false;          // Nguyen's sigma_L
  bool projector_shadows = false;
  double projector_offset_m = 0.075;    // the projector's x in the camera frame (signed)
  double edge_dropout = 0;              // probability, per pixel beside a depth jump
  double edge_jump_m = 0.02;            // a jump: neighbours this much apart in depth
  double interference_dropout = 0;      // probability, per 4 x 4 window lit twice
  double color_noise_sigma = 0;         // 8-bit levels
  double color_gain_sigma = 0;          // relative, per sensor and channel
  double sigma_scale = 1;               // multiplies the axial and lateral sigmas (ScaleNoise)
  bool any_depth() const {
    return axial != AxialNoise::kNone || disparity_step_px > 0 || lateral_jitter || projector_shadows ||
           edge_dropout > 0 || interference_dropout > 0;
  }
  bool any_color() const { return color_noise_sigma > 0 || color_gain_sigma > 0; }
  bool any() const { return any_depth() || any_color(); }
};

// The Xtion preset's noise (docs/results.md, "Sensor fidelity"), composed as given.
SensorNoise XtionNoise(NoiseComposition composition = NoiseComposition::kTotal);

// Scales the random parts (the axial, lateral and color sigmas and gains, the dropout
// probabilities, capped at 1) by `level`: 0 switches them off, 1 keeps them. Quantization,
// shadows and the range are the sensor's geometry and stay.
void ScaleNoise(double level, SensorNoise* noise);

// One instant's images of the three sensors (by CameraRole): depth CV_16UC1 mm (0 stays
// 0), color CV_8UC3, changed in place where `deliver` says so. `frame` is the frame index
// (-1 for the past image). Interference reads every depth image given, delivered or not.
struct SensorImages {
  PerCamera<const PinholeCamera*> camera;
  PerCamera<cv::Mat*> depth_mm;
  PerCamera<cv::Mat*> color_bgr;
  PerCamera<bool> deliver = PerCamera<bool>::Filled(true);
};
void ApplySensorNoise(const SensorNoise& noise, std::uint64_t seed, int frame, const SensorImages& images);

// One sensor alone (no interference).
void ApplySensorNoise(const SensorNoise& noise, std::uint64_t seed, int frame, CameraRole role,
                      const PinholeCamera& camera, cv::Mat* depth_mm, cv::Mat* color_bgr);

// The sensor's color response alone: its per-channel gains (the same in every frame),
// without the per-pixel noise; in place on `color_bgr` (CV_8UC3). This is how the sensor
// shows a scene's colors: the arm-free views are scored in the center's
// (docs/method.md#color-gain-and-noise).
void ApplyColorResponse(const SensorNoise& noise, std::uint64_t seed, CameraRole role, cv::Mat* color_bgr);

// A standard normal number from a 64-bit key (a hash, then a table of the normal's
// quantiles at 2^16 levels): the same key, the same number.
double NormalFromKey(std::uint64_t key);

}  // namespace halfdr::sim
