#pragma once

// The simulator: what three RGB-D sensors would see of a Scene, frame by frame along the
// robot's orbit, ray cast with Embree, with the same instant rendered without the arm and
// the ground truth of every center arm pixel (docs/method.md#ground-truth).
//
// Images (conventions in halfdr/geometry/camera.h):
//   color_bgr   CV_8UC3, BGR, Lambertian shading of the materials under the scene's lights
//   depth_mm    CV_16UC1, z in millimetres, 0 where nothing is hit or the depth is outside
//               the sensor's range
//   label       CV_16UC1, what the pixel sees: 0 nothing, 1 the floor, 2... static bodies
//               then debris, kArmLabelBase + link index for the arm (see labels())
//   arm_mask    CV_8UC1, 255 where the first hit is the arm
//   truth_class CV_8UC1, center camera only, an OcclusionClass per pixel
//
// Rays go through pixel centers, one per pixel. Embree runs in robust mode and every
// pixel is computed independently, so the same scene and seed give the same bytes.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "halfdr/eval/truth.h"
#include "halfdr/sim/physics/physics.h"
#include "halfdr/sim/scene/scene.h"

namespace halfdr::sim {

// OcclusionClass, the truth class of a center arm pixel, is in halfdr/eval/truth.h.

inline constexpr std::uint16_t kArmLabelBase = 1000;
// Distance before X_gt at which a side camera's visibility ray stops, so that the surface
// X_gt lies on does not occlude itself. Floating-point error in X_gt is micrometres at
// these ranges; 2 mm stays far below a pixel's footprint (about 2.5 mm at 1.4 m).
inline constexpr double kVisibilityTolerance_m = 0.002;

struct View {
  cv::Mat color_bgr;
  cv::Mat depth_mm;
  cv::Mat label;
};

struct SimulatedFrame {
  int index = 0;
  double t_s = 0;
  std::int64_t timestamp_us = 0;
  Eigen::VectorXd q;                // joint positions, radians, the robot's order
  PerCamera<View> views;        // with the arm
  // The same instant without the arm: exact depths and labels, colors as each sensor shows
  // them without per-pixel noise (its gains, ApplyColorResponse).
  PerCamera<View> arm_free;
  PerCamera<cv::Mat> arm_mask;
  cv::Mat truth_class;              // center camera
  // Center camera, 255 where the arm-free view is no longer what the past image was taken
  // of (exactly, before the sensor's noise): another surface, depth more than 10 mm or 1 %
  // away, or color more than 6 levels away in a channel. Empty while nothing has changed
  // since the start (no debris moved, no lighting change).
  cv::Mat changed;
  std::vector<ArmContact> contacts; // where the arm touches debris or bodies
  std::vector<Cuboid> debris;       // debris poses at this instant
};

struct SimulatorOptions {
  // Keep the arm-free views between frames while nothing static moves (no shadows, debris
  // at rest) and trace only the pixels the arm can cover. The bytes are the same either way.
  bool reuse_static_views = true;
};

class Simulator {
 public:
  explicit Simulator(const Scene& scene, SimulatorOptions options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  const Scene& scene() const { return scene_; }
  int num_frames() const { return scene_.orbit.num_frames(); }
  // Label value -> name of the body or arm link.
  const std::map<std::uint16_t, std::string>& labels() const { return labels_; }

  // Renders frame `index` of the orbit. With ArmPhysics::kPush the debris state carries
  // over between frames: rendering in increasing order costs one physics frame each;
  // going back restarts the physics from the beginning.
  SimulatedFrame Render(int index);
  // The same into `frame`, reusing its images' buffers.
  void Render(int index, SimulatedFrame* frame);

  // The arm-free center view at the start of the sequence, before anything moves, as the
  // center sensor delivers it (with its noise).
  const View& past_view() const { return past_view_; }
  // The same, exact: what SimulatedFrame::changed compares with.
  const View& past_truth() const { return past_truth_; }

 private:
  struct Impl;
  const Scene& scene_;
  SimulatorOptions options_;
  std::unique_ptr<Impl> impl_;
  std::map<std::uint16_t, std::string> labels_;
  View past_view_;
  View past_truth_;
};

// The changed mask of SimulatedFrame::changed: `now` against `then`, two exact views.
void ChangedRegion(const View& then, const View& now, cv::Mat* changed);

}  // namespace halfdr::sim
