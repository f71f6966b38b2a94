#include "halfdr/sim/sensor/sensor_model.h"

#include <cmath>
#include <utility>

#include "halfdr/common/enum_names.h"
#include "halfdr/common/error.h"
#include "halfdr/common/limits.h"
#include "halfdr/common/random.h"
#include "halfdr/common/yaml_fields.h"

namespace halfdr::sim {

namespace {

// The noise parts a scene file may switch on, off or set, each defaulting to the preset's.
void ReadNoiseParts(yaml::MapReader& sensor, SensorNoise* noise) {
  if (sensor.Has("axial_noise")) {
    try {
      noise->axial = ParseAxialNoise(sensor.String("axial_noise", ""), "axial_noise");
    } catch (const InputError& e) {
      sensor.Problem("axial_noise", e.what());
    }
  }
  if (sensor.Has("noise_composition")) {
    try {
      noise->composition = ParseNoiseComposition(sensor.String("noise_composition", ""), "noise_composition");
    } catch (const InputError& e) {
      sensor.Problem("noise_composition", e.what());
    }
  }
  noise->disparity_step_px = sensor.Number("disparity_step_px", noise->disparity_step_px);
  noise->lateral_jitter = sensor.Boolean("lateral_jitter", noise->lateral_jitter);
  noise->projector_shadows = sensor.Boolean("projector_shadows", noise->projector_shadows);
  noise->projector_offset_m = sensor.Number("projector_offset_m", noise->projector_offset_m);
  noise->edge_dropout = sensor.Number("edge_dropout", noise->edge_dropout);
  noise->edge_jump_m = sensor.Number("edge_jump_m", noise->edge_jump_m);
  noise->interference_dropout = sensor.Number("interference_dropout", noise->interference_dropout);
  noise->color_noise_sigma = sensor.Number("color_noise_sigma", noise->color_noise_sigma);
  noise->color_gain_sigma = sensor.Number("color_gain_sigma", noise->color_gain_sigma);
}

void CheckNoiseParts(yaml::MapReader& sensor, const SensorNoise& noise) {
  if (!(noise.disparity_step_px >= 0 && noise.disparity_step_px <= 1)) {
    sensor.Problem("disparity_step_px", "disparity_step_px (" + FormatNumber(noise.disparity_step_px) +
                                           ") should be in [0, 1] (0: none; 0.125 for an Xtion)");
  }
  for (const auto& [key, p] : {std::pair{"edge_dropout", noise.edge_dropout}, {"interference_dropout", noise.interference_dropout}}) {
    if (!(p >= 0 && p <= 1)) sensor.Problem(key, std::string(key) + " (" + FormatNumber(p) + ") should be a probability in [0, 1]");
  }
  if (!(noise.edge_jump_m > 0)) sensor.Problem("edge_jump_m", "edge_jump_m (" + FormatNumber(noise.edge_jump_m) + ") should be > 0");
  if (!(std::abs(noise.projector_offset_m) > 0 && std::abs(noise.projector_offset_m) < 1)) {
    sensor.Problem("projector_offset_m", "projector_offset_m (" + FormatNumber(noise.projector_offset_m) +
                                            ") should be a nonzero offset under 1 m (0.075 for an Xtion)");
  }
  if (!(noise.color_noise_sigma >= 0) || !(noise.color_gain_sigma >= 0)) {
    sensor.Problem("expected color_noise_sigma >= 0 and color_gain_sigma >= 0");
  }
}

}  // namespace

SensorModel SensorModel::Read(yaml::MapReader& sensor) {
  SensorModel model;
  const std::string name = sensor.String("model", "perfect");
  try {
    model = SensorPreset(name);
  } catch (const InputError& e) {
    sensor.Problem("model", e.what());
  }
  model.min_depth_m = sensor.Number("min_depth_m", model.min_depth_m);
  model.max_depth_m = sensor.Number("max_depth_m", model.max_depth_m);
  ReadNoiseParts(sensor, &model.noise);
  model.unsynchronized = sensor.Boolean("unsynchronized", model.unsynchronized);
  if (const auto offsets = sensor.OptionalNumbers("frame_offsets_ms", 3)) {
    for (CameraRole role : kCameraRoles) {
      model.frame_offset_s[role] = (*offsets)[static_cast<std::size_t>(role)] * 1e-3;
    }
    if (model.unsynchronized) sensor.Problem("frame_offsets_ms", "give frame_offsets_ms or unsynchronized: true, not both");
    // The joint angles and the ground truth belong to the center's time.
    if ((*offsets)[1] != 0) {
      sensor.Problem("frame_offsets_ms", "the center's offset (" + FormatNumber((*offsets)[1]) +
                                             " ms) must be 0: the side sensors' offsets are relative to it");
    }
  }
  const double level = sensor.Number("noise_level", 1.0);
  CheckNoiseParts(sensor, model.noise);
  if (!(level >= 0 && level <= 100)) {
    sensor.Problem("noise_level", "noise_level (" + FormatNumber(level) + ") should be in [0, 100] (1: the preset's)");
  } else {
    ScaleNoise(level, &model.noise);
    model.noise_level = level;
  }
  if (!(model.min_depth_m >= 0 && model.max_depth_m > model.min_depth_m)) {
    sensor.Problem("expected 0 <= min_depth_m < max_depth_m");
  } else if (!(model.max_depth_m <= limits::kMaxExtentM)) {
    sensor.Problem("max_depth_m", "max_depth_m (" + FormatNumber(model.max_depth_m) + ") should be at most " +
                                      FormatNumber(limits::kMaxExtentM) + " m, as far as a scene reaches (docs/formats.md, \"Limits\")");
  }
  sensor.RejectUnknownKeys();
  return model;
}

SensorModel SensorPreset(const std::string& name) {
  SensorModel model;
  model.name = name;
  if (name == "xtion" || name == "xtion_stacked") {
    model.min_depth_m = 0.8;
    model.max_depth_m = 3.5;
    model.noise = XtionNoise(name == "xtion" ? NoiseComposition::kTotal : NoiseComposition::kStacked);
    model.unsynchronized = true;
  } else if (name != "perfect") {
    throw InputError("sensor model \"" + name + "\": expected " + ChoiceText(SensorPresets()));
  }
  return model;
}

PerCamera<double> FrameOffsets(const SensorModel& sensor, std::uint64_t seed, double rate_hz) {
  if (!sensor.unsynchronized) return sensor.frame_offset_s;
  // Uniform in [-T/2, T/2) from the seed: a side sensor's nearest frame to the center's.
  PerCamera<double> offsets{0, 0, 0};
  Random random(seed, RandomPurpose::kFrameOffsets);
  for (CameraRole role : {CameraRole::kLeft, CameraRole::kRight}) {
    offsets[role] = (random.Uniform() - 0.5) / rate_hz;
  }
  return offsets;
}

}  // namespace halfdr::sim
