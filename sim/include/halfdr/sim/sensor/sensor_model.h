#pragma once

// A scene's sensor model: the range, the noise (sensor_noise.h) and the timing of the
// three sensors, from a preset ("perfect" or "xtion") and the scene file's `sensor:` keys
// (docs/results.md, "Sensor fidelity").

#include <cstdint>
#include <string>
#include <vector>

#include "halfdr/geometry/per_camera.h"
#include "halfdr/sim/sensor/sensor_noise.h"

namespace halfdr {
namespace yaml {
class MapReader;
}  // namespace yaml

namespace sim {

struct SensorModel {
  // or "xtion" (range 0.8-3.5 m, XtionNoise(), unsynchronized), or "xtion_stacked" (the
  // same with the parts stacked: NoiseComposition::kStacked, halfdr 0.1.0's xtion)
  std::string name = "perfect";
  double min_depth_m = 0.0;   // nearer returns are 0 (no return)
  double max_depth_m = 65.535;
  SensorNoise noise;          // sensor_noise.h
  double noise_level = 1.0;   // the scale applied to the preset's random parts (ScaleNoise)
  // Timing: each sensor's frame is taken this long after the frame's time (the center's
  // is the reference the joint angles belong to). Unsynchronized sensors draw the side
  // sensors' offsets from the scene seed, uniform within half a frame period either way.
  PerCamera<double> frame_offset_s{0, 0, 0};
  bool unsynchronized = false;

  // Reads the mapping under a scene's "sensor:": a preset (`model`), then each of its
  // parts on or off, or set. Problems go to the reader's ProblemList.
  static SensorModel Read(yaml::MapReader& sensor);
};

// The presets' names: the command line's choices (SensorPresets) and messages.
inline const std::vector<std::string>& SensorPresets() {
  static const std::vector<std::string> names = {"perfect", "xtion", "xtion_stacked"};
  return names;
}

// The named sensor models "perfect", "xtion" and "xtion_stacked"; throws InputError for any
// other name.
SensorModel SensorPreset(const std::string& name);

// The frame offsets of a sensor model for a seed and frame rate (frame_offset_s, or drawn
// when unsynchronized).
PerCamera<double> FrameOffsets(const SensorModel& sensor, std::uint64_t seed, double rate_hz);

}  // namespace sim
}  // namespace halfdr
