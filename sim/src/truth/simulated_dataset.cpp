#include "halfdr/sim/truth/simulated_dataset.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include <opencv2/core.hpp>

#include "halfdr/common/version.h"

namespace halfdr::sim {

namespace {

std::string LabelName(CameraRole role) { return std::string(ToString(role)) + "_label"; }

// Every image of a simulated frame with its name, in the order dataset.yaml lists them.
// `changed` stands in for the frame's changed region (zeros when it is empty).
template <typename Frame, typename Image>
std::vector<std::pair<std::string, Image*>> Images(Frame& frame, Image* changed) {
  std::vector<std::pair<std::string, Image*>> images;
  for (CameraRole role : kCameraRoles) {
    images.emplace_back(DatasetImageName(role, CameraImage::kColor), &frame.views[role].color_bgr);
    images.emplace_back(DatasetImageName(role, CameraImage::kDepth), &frame.views[role].depth_mm);
    images.emplace_back(LabelName(role), &frame.views[role].label);
    images.emplace_back(DatasetImageName(role, CameraImage::kArmMask), &frame.arm_mask[role]);
    images.emplace_back(ArmFreeImageName(role, CameraImage::kColor), &frame.arm_free[role].color_bgr);
    images.emplace_back(ArmFreeImageName(role, CameraImage::kDepth), &frame.arm_free[role].depth_mm);
  }
  images.emplace_back(kTruthClassImage, &frame.truth_class);
  images.emplace_back(kChangedImage, changed);
  return images;
}

}  // namespace

DatasetInfo SimulatedDatasetInfo(const Simulator& simulator) {
  const Scene& scene = simulator.scene();
  DatasetInfo info;
  info.scene = scene.name;
  info.source = {scene.sensor.name, scene.sensor.noise_level, scene.seed, Version()};
  info.rate_hz = scene.orbit.rate_hz();
  info.joint_names = scene.robot.position_names();
  info.X_WBase = scene.X_WBase;
  info.labels = simulator.labels();
  for (int c = 0; c <= static_cast<int>(OcclusionClass::kNoBackground); ++c) {
    info.truth_classes[static_cast<std::uint8_t>(c)] = ToString(static_cast<OcclusionClass>(c));
  }
  const SimulatedFrame none;
  const cv::Mat nothing;
  for (const auto& [name, image] : Images(none, &nothing)) info.images.push_back(name);
  return info;
}

void WriteSimulatedFrame(const SimulatedFrame& frame, DatasetWriter* writer) {
  const cv::Mat changed =
      frame.changed.empty() ? cv::Mat(cv::Mat::zeros(frame.truth_class.size(), CV_8UC1)) : frame.changed;
  writer->WriteFrame({frame.index, frame.timestamp_us, frame.q}, Images(frame, &changed));
}

}  // namespace halfdr::sim
