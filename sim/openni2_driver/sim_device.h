#pragma once

// The device and stream classes of halfdr's simulated-sensor OpenNI2 driver: one device
// per simulated sensor, with a depth stream (1 mm) and an RGB888 color stream at the rig
// camera's size and 30 Hz, answering the properties OpenNI2 and its recorder ask an
// Xtion for. The frames come from a Feed (sim_feed.h).

#include <array>
#include <atomic>
#include <cstdint>

#include <Driver/OniDriverAPI.h>

#include "halfdr/geometry/camera.h"
#include "halfdr/geometry/per_camera.h"

namespace halfdr::sim {
struct View;  // simulator.h
}  // namespace halfdr::sim

namespace halfdr::sim::openni2_driver {

class Feed;

// The one mode a simulated stream of `type` offers: the camera's size at 30 Hz.
OniVideoMode StreamMode(OniSensorType type, const PinholeCamera& camera);

// One device's depth or color stream.
class SimStream final : public oni::driver::StreamBase {
 public:
  SimStream(CameraRole role, OniSensorType type, const PinholeCamera& camera)
      : role_(role), type_(type), camera_(camera) {}
  ~SimStream() override { stop(); }

  CameraRole role() const { return role_; }
  OniSensorType type() const { return type_; }
  bool started() const { return started_; }
  OniVideoMode Mode() const { return StreamMode(type_, camera_); }

  OniStatus start() override {
    started_ = true;
    return ONI_STATUS_OK;
  }
  void stop() override { started_ = false; }

  OniBool isPropertySupported(int id) override;
  OniStatus getProperty(int id, void* data, int* size) override;
  OniStatus setProperty(int id, const void* data, int size) override;

  // Sends one frame: the view's depth or color, with the given timestamp.
  void Send(const View& view, int frame_index, std::uint64_t timestamp_us);

 private:
  CameraRole role_;
  OniSensorType type_;
  const PinholeCamera& camera_;
  std::atomic<bool> started_{false};
};

// One simulated sensor. Its streams register with the feed that sends their frames.
class SimDevice final : public oni::driver::DeviceBase {
 public:
  SimDevice(Feed& feed, CameraRole role, const PinholeCamera& camera);

  CameraRole role() const { return role_; }

  OniStatus getSensorInfoList(OniSensorInfo** sensors, int* count) override {
    *sensors = sensors_.data();
    *count = static_cast<int>(sensors_.size());
    return ONI_STATUS_OK;
  }
  oni::driver::StreamBase* createStream(OniSensorType type) override;
  void destroyStream(oni::driver::StreamBase* stream) override;

  OniBool isPropertySupported(int id) override {
    return id == ONI_DEVICE_PROPERTY_SERIAL_NUMBER || id == ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION ? TRUE : FALSE;
  }
  OniStatus getProperty(int id, void* data, int* size) override;
  OniStatus setProperty(int id, const void* data, int size) override;
  OniBool isImageRegistrationModeSupported(OniImageRegistrationMode mode) override {
    return mode == ONI_IMAGE_REGISTRATION_OFF || mode == ONI_IMAGE_REGISTRATION_DEPTH_TO_COLOR ? TRUE : FALSE;
  }

 private:
  Feed& feed_;
  CameraRole role_;
  const PinholeCamera& camera_;
  std::array<OniVideoMode, 2> modes_;
  std::array<OniSensorInfo, 2> sensors_;
  OniImageRegistrationMode registration_ = ONI_IMAGE_REGISTRATION_OFF;
};

}  // namespace halfdr::sim::openni2_driver
