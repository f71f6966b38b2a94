#pragma once

// What the environment asks of halfdr's simulated-sensor OpenNI2 driver (docs/live.md,
// "Simulated sensors"; the variables are listed in sim_device_driver.cpp).

#include <cstdint>
#include <optional>
#include <string>

#include "halfdr/geometry/per_camera.h"

namespace halfdr::sim::openni2_driver {

// The frame rate every simulated stream offers, as an Xtion's.
inline constexpr int kFps = 30;

// Prints a problem of the driver's on stderr: OpenNI2 loads the driver where no exception
// can reach the user.
void Complain(const std::string& message);

// The devices to serve and how.
struct Config {
  std::string scene;
  std::string dataset;
  int begin = 0;
  int end = -1;  // -1: to the last frame
  double fps = kFps;
  PerCamera<bool> present = {true, true, true};
  std::optional<CameraRole> unplug_role;
  int unplug_frame = -1;
  PerCamera<std::int64_t> clock_offset_us = {0, 0, 0};

  // None when neither HALFDR_SIM_SCENE nor HALFDR_SIM_DATASET is set, or when a variable
  // is malformed: its problems are printed (Complain) and the driver offers no devices.
  static std::optional<Config> FromEnvironment();
};

}  // namespace halfdr::sim::openni2_driver
