#pragma once

// The frame production of halfdr's simulated-sensor OpenNI2 driver: one set of simulated
// devices and the thread that feeds them, rendering a scene (simulator.h) or reading a
// dataset directory (dataset.h) frame by frame and sending each sensor's frames to its
// started streams at the configured pace.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <Driver/OniDriverAPI.h>

#include "halfdr/geometry/rig.h"
#include "halfdr/input/dataset.h"
#include "halfdr/sim/render/simulator.h"
#include "halfdr/sim/scene/scene.h"
#include "sim_config.h"
#include "sim_device.h"

namespace halfdr::sim::openni2_driver {

// The three devices the environment configures, or one sensor of a dataset opened by URI.
// After the last frame every present device disconnects, center first, as if unplugged.
class Feed {
 public:
  using DeviceEvent = std::function<void(const OniDeviceInfo*)>;

  // Loads the scene or dataset; false (after saying why) when it cannot be served. Each
  // present device gets its URI from `uris` and is announced through `connected`;
  // `disconnected` is called as each one goes.
  bool Load(Config config, const PerCamera<std::string>& uris, const DeviceEvent& connected,
            DeviceEvent disconnected);
  ~Feed();

  // Whether a present device has this URI.
  bool Offers(const char* uri) const;
  // The device at `uri`, made on first opening; null for none, or once it has gone.
  SimDevice* Open(const char* uri);
  // Deletes `device` if it is one of this feed's; false otherwise.
  bool Close(oni::driver::DeviceBase* device);

  // Streams call these as they are created and destroyed; the first starts the feeding.
  void AddStream(SimStream* stream);
  void RemoveStream(SimStream* stream);

 private:
  using SteadyClock = std::chrono::steady_clock;

  // Waits until every present device's two streams have started (or a second has passed),
  // then renders (or reads) the frames and sends them at the configured pace.
  void Serve();
  void WaitForStreams();
  // Waits until `until`; true when the feed is asked to stop first.
  bool StopsBefore(SteadyClock::time_point until);
  // Renders or reads frame `f`; false (after saying why) when it cannot.
  bool Produce(int f, SimulatedFrame* frame);
  void Send(const SimulatedFrame& frame);
  void Unplug(CameraRole role);

  Config config_;
  DeviceEvent disconnected_;
  std::unique_ptr<Scene> scene_;
  std::unique_ptr<Simulator> simulator_;
  std::unique_ptr<DatasetReader> dataset_;
  Rig rig_;
  PerCamera<OniDeviceInfo> infos_{};
  PerCamera<SimDevice*> devices_ = {nullptr, nullptr, nullptr};
  PerCamera<bool> gone_ = {false, false, false};
  std::vector<SimStream*> streams_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  SteadyClock::time_point first_stream_;
  std::thread thread_;
};

}  // namespace halfdr::sim::openni2_driver
