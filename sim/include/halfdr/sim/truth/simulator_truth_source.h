#pragma once

// The simulator in-process as a truth source (halfdr/eval/truth.h): each rendered frame
// with the simulator's own truth, the true classes ray cast (docs/method.md#ground-truth).

#include <cstdint>
#include <optional>
#include <string>

#include "halfdr/eval/truth.h"
#include "halfdr/sim/render/simulator_frame_source.h"
#include "halfdr/sim/scene/scene.h"

namespace halfdr::sim {

// What to change in a scene before it is simulated for the evaluation.
struct SceneVariation {
  std::string sensor;                 // a sensor preset (perfect, xtion) instead of the scene's
  std::optional<double> noise_level;  // scales the sensor noise's random parts
  std::optional<std::uint64_t> seed;  // the noise seed (the debris stays where it settled)
};

class SimulatorTruthSource final : public TruthSource {
 public:
  // Frames begin, begin + every, ... before end (exclusive; -1 for the whole orbit).
  SimulatorTruthSource(Scene scene, const SceneVariation& variation, int begin, int end, int every);

  const Rig& rig() const override { return scene_.rig; }
  Eigen::Isometry3d X_WBase() const override { return scene_.X_WBase; }
  RgbdView PastView() const override { return frames_.PastView(); }
  int num_frames() const override { return frames_.num_frames(); }
  std::string name() const override { return scene_.name; }
  bool MayChange() const override { return scene_.MayChange(); }
  nlohmann::json Describe() const override;
  bool Next(Triplet* triplet, TruthFrame* truth) override;

  const Scene& scene() const { return scene_; }
  const RobotModel* robot() const override { return &scene_.robot; }
  const SimulatedFrame& last() const { return frames_.last(); }

 private:
  Scene scene_;
  SimulatorFrameSource frames_;
};

// The truth of a simulated frame, sharing its images.
TruthFrame ToTruthFrame(const SimulatedFrame& frame);

}  // namespace halfdr::sim
