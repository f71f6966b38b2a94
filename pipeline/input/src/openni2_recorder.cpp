// A dataset written as .oni recordings through OpenNI2's recorder (openni2_recorder.h).
// Compiled only with HALFDR_WITH_OPENNI2.

#include "halfdr/input/openni2_recorder.h"

#include <array>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "halfdr/common/error.h"
#include "halfdr/input/dataset.h"
#include "halfdr/input/device_uri.h"
#include "oni_clock.h"
#include "openni2_session.h"

namespace halfdr {

namespace fs = std::filesystem;

namespace {

// Waits for the device at one URI to disconnect: the simulated-sensor driver disconnects a
// dataset's sensor after its last frame.
class DisconnectWaiter final : public openni::OpenNI::DeviceDisconnectedListener {
 public:
  explicit DisconnectWaiter(std::string uri) : uri_(std::move(uri)) {}
  void onDeviceDisconnected(const openni::DeviceInfo* info) override {
    if (uri_ != info->getUri()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    gone_ = true;
    changed_.notify_all();
  }
  bool Wait(double seconds) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return gone_; });
  }

 private:
  std::string uri_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool gone_ = false;
};

// The dataset's clock, the same for every sensor and stream: its first timestamp and its
// frame numbers.
OniClock DatasetClock(const DatasetReader& dataset) {
  OniClock clock;
  for (int k = 0; k < 2; ++k) {
    clock.first_timestamp_us[k] = dataset.record(0).timestamp_us;
    for (int i = 0; i < dataset.num_frames(); ++i) clock.frame_indices[k].push_back(dataset.record(i).index);
  }
  return clock;
}

// Records the device at `uri` into `file` until the device disconnects after its last
// frame, or `timeout_s` has passed.
void RecordDevice(const std::string& uri, const fs::path& file, double timeout_s) {
  DisconnectWaiter done(uri);
  openni::OpenNI::addDeviceDisconnectedListener(&done);
  openni::Device device;
  if (device.open(uri.c_str()) != openni::STATUS_OK) {
    openni::OpenNI::removeDeviceDisconnectedListener(&done);
    throw InputError(file.string() + ": cannot serve the dataset to OpenNI2's recorder (is halfdr's simulated-sensor "
                     "driver in the OpenNI2 driver directory?): " + ExtendedError());
  }
  std::array<openni::VideoStream, 2> streams;
  openni::Recorder recorder;
  bool ok = streams[0].create(device, openni::SENSOR_DEPTH) == openni::STATUS_OK &&
            streams[1].create(device, openni::SENSOR_COLOR) == openni::STATUS_OK &&
            recorder.create(file.c_str()) == openni::STATUS_OK &&
            recorder.attach(streams[0], /*allowLossyCompression=*/false) == openni::STATUS_OK &&
            recorder.attach(streams[1], /*allowLossyCompression=*/false) == openni::STATUS_OK &&
            recorder.start() == openni::STATUS_OK;
  // The recorder takes its start message on a thread of its own; frames before it are not recorded.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ok = ok && streams[0].start() == openni::STATUS_OK && streams[1].start() == openni::STATUS_OK;
  const std::string error = ok ? "" : ExtendedError();
  const bool finished = ok && done.Wait(timeout_s);
  recorder.destroy();  // writes what is queued and closes the file
  for (openni::VideoStream& stream : streams) {
    stream.stop();
    stream.destroy();
  }
  device.close();
  openni::OpenNI::removeDeviceDisconnectedListener(&done);
  if (!ok) throw InputError(file.string() + ": cannot record: " + error);
  if (!finished) throw InputError(file.string() + ": the dataset's frames did not all arrive in time");
}

}  // namespace

void WriteOniRecordings(const fs::path& dataset_dir, const fs::path& out_dir) {
  const DatasetReader dataset(dataset_dir);
  if (dataset.num_frames() == 0) throw InputError(dataset_dir.string() + ": no frames to write as .oni recordings");
  const OniClock clock = DatasetClock(dataset);
  const std::shared_ptr<OpenNiSession> session = OpenNiSession::Get();
  for (CameraRole role : kCameraRoles) {
    if (!dataset.rig().has(role)) continue;  // a one-sided dataset
    const fs::path file = out_dir / (std::string(ToString(role)) + ".oni");
    RecordDevice(DatasetSensorUri(role, dataset_dir), file, 10.0 + dataset.num_frames() / 10.0);
    WriteOniClock(file, clock);
  }
}

}  // namespace halfdr
