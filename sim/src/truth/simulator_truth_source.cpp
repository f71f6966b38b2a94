#include "halfdr/sim/truth/simulator_truth_source.h"

#include "halfdr/sim/sensor/sensor_model.h"

namespace halfdr::sim {

namespace {

Scene Varied(Scene scene, const SceneVariation& variation) {
  if (!variation.sensor.empty()) scene.sensor = SensorPreset(variation.sensor);
  if (variation.noise_level) {
    ScaleNoise(*variation.noise_level, &scene.sensor.noise);
    scene.sensor.noise_level *= *variation.noise_level;
  }
  if (variation.seed) scene.seed = *variation.seed;
  return scene;
}

}  // namespace

SimulatorTruthSource::SimulatorTruthSource(Scene scene, const SceneVariation& variation, int begin, int end,
                                           int every)
    : scene_(Varied(std::move(scene), variation)),
      frames_(scene_, begin, end, every) {}

nlohmann::json SimulatorTruthSource::Describe() const {
  return {{"sensor", scene_.sensor.name}, {"seed", scene_.seed}, {"noise_level", scene_.sensor.noise_level}};
}

TruthFrame ToTruthFrame(const SimulatedFrame& frame) {
  TruthFrame truth;
  truth.index = frame.index;
  truth.t_s = frame.t_s;
  truth.arm_mask = frame.arm_mask;
  truth.arm_free_bgr = frame.arm_free.center().color_bgr;
  truth.arm_free_depth_mm = frame.arm_free.center().depth_mm;
  truth.truth_class = frame.truth_class;
  truth.changed = frame.changed;
  return truth;
}

bool SimulatorTruthSource::Next(Triplet* triplet, TruthFrame* truth) {
  if (!frames_.Next(triplet)) return false;
  *truth = ToTruthFrame(frames_.last());
  return true;
}

}  // namespace halfdr::sim
