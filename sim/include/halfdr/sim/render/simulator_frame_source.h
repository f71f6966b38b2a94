#pragma once

// The simulator as a frame source: the pipeline reads rendered triplets in-process the
// same way it reads a dataset or live sensors. The arm masks are left empty, so the
// pipeline computes the arm area from the robot model as it would on real data.

#include <memory>

#include "halfdr/input/frame_source.h"
#include "halfdr/sim/render/simulator.h"

namespace halfdr::sim {

class SimulatorFrameSource final : public FrameSource {
 public:
  // Frames begin, begin + every, ... before end (exclusive; -1 for the whole orbit).
  SimulatorFrameSource(const Scene& scene, int begin = 0, int end = -1, int every = 1);

  const Rig& rig() const override { return scene_.rig; }
  std::filesystem::path urdf_path() const override { return scene_.robot.urdf_path(); }
  Eigen::Isometry3d X_WBase() const override { return scene_.X_WBase; }
  RgbdView PastView() const override {
    return {simulator_.past_view().color_bgr, simulator_.past_view().depth_mm, cv::Mat()};
  }
  int num_frames() const override;
  bool Next(Triplet* triplet) override;

  // The whole simulated set of the frame Next() returned last (ground truth included).
  const SimulatedFrame& last() const { return last_; }
  Simulator& simulator() { return simulator_; }

 private:
  const Scene& scene_;
  Simulator simulator_;
  int next_, end_, every_;
  SimulatedFrame last_;
};

}  // namespace halfdr::sim
