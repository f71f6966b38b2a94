// halfdr's simulated sensors as an OpenNI2 driver: three devices, halfdr-sim://left,
// halfdr-sim://center and halfdr-sim://right (device_uri.h), each with a 640x480 depth
// stream (1 mm) and an RGB888 color stream at 30 Hz, serving the frames the simulator
// renders for a scene. OpenNI2 loads it like the Xtion's driver, so `halfdr run --driver
// openni2` and `halfdr record` take the same code path on it as on real sensors.
//
// It is configured from the environment (docs/live.md, "Simulated sensors"; sim_config.h):
//   HALFDR_SIM_SCENE        the scene file; without it (or a dataset) no devices
//   HALFDR_SIM_DATASET      or a dataset directory (dataset.h), served frame by frame
//                           with its own timestamps and frame numbers
//   HALFDR_SIM_FRAMES       A:B, the frames to serve (default all)
//   HALFDR_SIM_FPS          frames per second sent (default 30); timestamps are the
//                           scene's frame times whatever the pace
//   HALFDR_SIM_SENSORS      the devices that exist, e.g. left,center (default all three)
//   HALFDR_SIM_UNPLUG       ROLE@FRAME: that device disconnects before sending FRAME
//   HALFDR_SIM_CLOCK_OFFSET_MS  ROLE=MS[,ROLE=MS]: added to that device's timestamps
// After the last frame every device disconnects, center first, as if unplugged.
//
// This file holds the driver's entry points; the devices and streams are in sim_device.h,
// the frame production in sim_feed.h.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

// The driver API's export macro allocates with these.
#define XN_NEW(type, ...) new type(__VA_ARGS__)
#define XN_DELETE(p) delete (p)
#include <Driver/OniDriverAPI.h>

#include "halfdr/input/device_uri.h"
#include "sim_config.h"
#include "sim_feed.h"

namespace halfdr::sim::openni2_driver {

class SimDriver final : public oni::driver::DriverBase {
 public:
  explicit SimDriver(OniDriverServices* services) : DriverBase(services) {}
  ~SimDriver() override { shutdown(); }

  OniStatus initialize(oni::driver::DeviceConnectedCallback connected,
                       oni::driver::DeviceDisconnectedCallback disconnected,
                       oni::driver::DeviceStateChangedCallback state_changed, void* cookie) override {
    const OniStatus status = DriverBase::initialize(connected, disconnected, state_changed, cookie);
    if (status != ONI_STATUS_OK) return status;
    std::optional<Config> config = Config::FromEnvironment();
    if (!config) return ONI_STATUS_OK;  // no simulated devices wanted (or asked for wrongly)
    PerCamera<std::string> uris;
    for (CameraRole role : kCameraRoles) uris[role] = SimDeviceUri(role);
    auto feed = std::make_unique<Feed>();
    if (feed->Load(std::move(*config), uris, Connected(), Disconnected())) feeds_.push_back(std::move(feed));
    return ONI_STATUS_OK;
  }

  oni::driver::DeviceBase* deviceOpen(const char* uri, const char* /*mode*/) override {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& feed : feeds_) {
      if (SimDevice* device = feed->Open(uri)) return device;
    }
    getServices().errorLoggerAppend("halfdr-sim: no device at URI '%s'", uri);
    return nullptr;
  }

  void deviceClose(oni::driver::DeviceBase* device) override {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& feed : feeds_) {
      if (feed->Close(device)) return;
    }
  }

  // A dataset's sensor opened by URI: halfdr-dataset://ROLE@/absolute/dataset/dir. It
  // serves the dataset's frames of that sensor at 100 per second, with their timestamps
  // and frame numbers, then disconnects (this is how `halfdr record --oni` hands a dataset
  // to OpenNI2's recorder).
  OniStatus tryDevice(const char* uri) override {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& feed : feeds_) {
      if (feed->Offers(uri)) return ONI_STATUS_OK;
    }
    const std::optional<DatasetSensorAddress> address = ParseDatasetSensorUri(uri);
    if (!address) return ONI_STATUS_ERROR;
    Config config;
    config.dataset = address->dataset_dir.string();
    config.fps = 100;
    config.present = {false, false, false};
    config.present[address->role] = true;
    // The device's URI is the one asked for.
    PerCamera<std::string> uris;
    uris[address->role] = uri;
    auto feed = std::make_unique<Feed>();
    if (!feed->Load(std::move(config), uris, Connected(), Disconnected())) return ONI_STATUS_ERROR;
    feeds_.push_back(std::move(feed));
    return ONI_STATUS_OK;
  }

  void shutdown() override {
    std::lock_guard<std::mutex> lock(mutex_);
    feeds_.clear();
  }

 private:
  Feed::DeviceEvent Connected() {
    return [this](const OniDeviceInfo* info) { deviceConnected(info); };
  }
  Feed::DeviceEvent Disconnected() {
    return [this](const OniDeviceInfo* info) { deviceDisconnected(info); };
  }

  std::mutex mutex_;
  std::vector<std::unique_ptr<Feed>> feeds_;
};

}  // namespace halfdr::sim::openni2_driver

ONI_EXPORT_DRIVER(halfdr::sim::openni2_driver::SimDriver)
