// halfdr's simulated sensors as an OpenNI2 driver: three devices, halfdr-sim://left,
// halfdr-sim://center and halfdr-sim://right, each with a 640x480 depth stream (1 mm) and
// an RGB888 color stream at 30 Hz, serving the frames the simulator renders for a scene.
// OpenNI2 loads it like the Xtion's driver, so `halfdr run --driver openni2` and
// `halfdr record` take the same code path on it as on real sensors.
//
// It is configured from the environment (README.md, "Simulated OpenNI2 sensors"):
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

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>

// The driver API's export macro allocates with these.
#define XN_NEW(type, ...) new type(__VA_ARGS__)
#define XN_DELETE(p) delete (p)
#include <Driver/OniDriverAPI.h>

#include "halfdr/input/dataset.h"
#include "halfdr/geometry/rig.h"
#include "halfdr/sim/scene/scene.h"
#include "halfdr/sim/render/simulator.h"

namespace halfdr::sim {
namespace {

constexpr int kFps = 30;
constexpr const char* kUriPrefix = "halfdr-sim://";

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? value : "";
}

// OpenNI2 loads drivers from another working directory than the process's: a relative path
// is taken relative to the shell's ($PWD), where the user typed it.
std::string FromUser(const std::string& path) {
  if (path.empty() || path.front() == '/') return path;
  const std::string pwd = Env("PWD");
  return pwd.empty() ? path : pwd + "/" + path;
}

void Complain(const std::string& message) { std::fprintf(stderr, "halfdr-sim OpenNI2 driver: %s\n", message.c_str()); }

std::optional<CameraRole> ParseRole(const std::string& text) {
  for (CameraRole role : kCameraRoles) {
    if (text == ToString(role)) return role;
  }
  return std::nullopt;
}

// What the environment asks for. Problems are printed and leave the driver without devices.
struct Config {
  std::string scene;
  std::string dataset;
  int begin = 0;
  int end = -1;
  double fps = kFps;
  PerCamera<bool> present = {true, true, true};
  std::optional<CameraRole> unplug_role;
  int unplug_frame = -1;
  PerCamera<std::int64_t> clock_offset_us = {0, 0, 0};

  static std::optional<Config> FromEnvironment() {
    Config c;
    c.scene = FromUser(Env("HALFDR_SIM_SCENE"));
    c.dataset = FromUser(Env("HALFDR_SIM_DATASET"));
    if (c.scene.empty() && c.dataset.empty()) return std::nullopt;
    std::vector<std::string> problems;
    if (!c.scene.empty() && !c.dataset.empty()) problems.push_back("HALFDR_SIM_SCENE and HALFDR_SIM_DATASET: set one");
    if (const std::string frames = Env("HALFDR_SIM_FRAMES"); !frames.empty()) {
      if (std::sscanf(frames.c_str(), "%d:%d", &c.begin, &c.end) != 2 || c.begin < 0 || c.end <= c.begin) {
        problems.push_back("HALFDR_SIM_FRAMES=\"" + frames + "\": expected A:B with 0 <= A < B");
      }
    }
    if (const std::string fps = Env("HALFDR_SIM_FPS"); !fps.empty()) {
      char* rest = nullptr;
      c.fps = std::strtod(fps.c_str(), &rest);
      if (*rest != '\0' || !(c.fps > 0 && c.fps <= 1000)) {
        problems.push_back("HALFDR_SIM_FPS=\"" + fps + "\": expected frames per second in (0, 1000]");
      }
    }
    if (const std::string sensors = Env("HALFDR_SIM_SENSORS"); !sensors.empty()) {
      c.present = {false, false, false};
      std::stringstream list(sensors);
      for (std::string name; std::getline(list, name, ',');) {
        if (const auto role = ParseRole(name)) {
          c.present[*role] = true;
        } else {
          problems.push_back("HALFDR_SIM_SENSORS=\"" + sensors + "\": \"" + name + "\" is not left, center or right");
        }
      }
    }
    if (const std::string unplug = Env("HALFDR_SIM_UNPLUG"); !unplug.empty()) {
      const std::size_t at = unplug.find('@');
      const auto role = at == std::string::npos ? std::nullopt : ParseRole(unplug.substr(0, at));
      if (!role || std::sscanf(unplug.c_str() + at + 1, "%d", &c.unplug_frame) != 1) {
        problems.push_back("HALFDR_SIM_UNPLUG=\"" + unplug + "\": expected ROLE@FRAME, e.g. right@40");
      }
      c.unplug_role = role;
    }
    if (const std::string offsets = Env("HALFDR_SIM_CLOCK_OFFSET_MS"); !offsets.empty()) {
      std::stringstream list(offsets);
      for (std::string item; std::getline(list, item, ',');) {
        const std::size_t eq = item.find('=');
        const auto role = eq == std::string::npos ? std::nullopt : ParseRole(item.substr(0, eq));
        double ms = 0;
        if (!role || std::sscanf(item.c_str() + eq + 1, "%lf", &ms) != 1) {
          problems.push_back("HALFDR_SIM_CLOCK_OFFSET_MS=\"" + offsets + "\": expected ROLE=MS[,ROLE=MS]");
          continue;
        }
        c.clock_offset_us[*role] = std::llround(ms * 1000);
      }
    }
    for (const std::string& problem : problems) Complain(problem);
    if (!problems.empty()) return std::nullopt;
    return c;
  }
};

class SimDevice;
class Feed;

// One device's depth or color stream.
class SimStream final : public oni::driver::StreamBase {
 public:
  SimStream(CameraRole role, OniSensorType type, const PinholeCamera& camera)
      : role_(role), type_(type), camera_(camera) {}
  ~SimStream() override { stop(); }

  CameraRole role() const { return role_; }
  OniSensorType type() const { return type_; }
  bool started() const { return started_; }

  OniVideoMode Mode() const {
    OniVideoMode mode{};
    mode.pixelFormat = type_ == ONI_SENSOR_DEPTH ? ONI_PIXEL_FORMAT_DEPTH_1_MM : ONI_PIXEL_FORMAT_RGB888;
    mode.resolutionX = camera_.width();
    mode.resolutionY = camera_.height();
    mode.fps = kFps;
    return mode;
  }

  OniStatus start() override {
    started_ = true;
    return ONI_STATUS_OK;
  }
  void stop() override { started_ = false; }

  OniBool isPropertySupported(int id) override {
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE:
      case ONI_STREAM_PROPERTY_CROPPING:
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:
      case ONI_STREAM_PROPERTY_MIRRORING:
        return TRUE;
      case ONI_STREAM_PROPERTY_MAX_VALUE:
      case ONI_STREAM_PROPERTY_MIN_VALUE:
        return type_ == ONI_SENSOR_DEPTH ? TRUE : FALSE;
      default:
        return FALSE;
    }
  }

  OniStatus getProperty(int id, void* data, int* size) override {
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE:
        return Put(Mode(), data, size);
      case ONI_STREAM_PROPERTY_CROPPING: {
        // Always the full frame; recordings need the answer to play back.
        OniCropping cropping{};
        return Put(cropping, data, size);
      }
      case ONI_STREAM_PROPERTY_HORIZONTAL_FOV:
        return Put(static_cast<float>(2 * std::atan(camera_.width() / (2 * camera_.intrinsics().fx))), data, size);
      case ONI_STREAM_PROPERTY_VERTICAL_FOV:
        return Put(static_cast<float>(2 * std::atan(camera_.height() / (2 * camera_.intrinsics().fy))), data, size);
      case ONI_STREAM_PROPERTY_MIRRORING:
        return Put(OniBool{FALSE}, data, size);
      case ONI_STREAM_PROPERTY_MAX_VALUE:
        if (type_ != ONI_SENSOR_DEPTH) return ONI_STATUS_NOT_SUPPORTED;
        return Put(int{10000}, data, size);  // an Xtion's, in mm
      case ONI_STREAM_PROPERTY_MIN_VALUE:
        if (type_ != ONI_SENSOR_DEPTH) return ONI_STATUS_NOT_SUPPORTED;
        return Put(int{0}, data, size);
      default:
        return ONI_STATUS_NOT_SUPPORTED;
    }
  }

  OniStatus setProperty(int id, const void* data, int size) override {
    switch (id) {
      case ONI_STREAM_PROPERTY_VIDEO_MODE: {
        if (size != static_cast<int>(sizeof(OniVideoMode))) return ONI_STATUS_BAD_PARAMETER;
        OniVideoMode asked;
        std::memcpy(&asked, data, sizeof asked);
        const OniVideoMode mode = Mode();
        const bool same = asked.pixelFormat == mode.pixelFormat && asked.resolutionX == mode.resolutionX &&
                          asked.resolutionY == mode.resolutionY && asked.fps == mode.fps;
        return same ? ONI_STATUS_OK : ONI_STATUS_NOT_SUPPORTED;
      }
      case ONI_STREAM_PROPERTY_MIRRORING: {
        if (size != static_cast<int>(sizeof(OniBool))) return ONI_STATUS_BAD_PARAMETER;
        OniBool on;
        std::memcpy(&on, data, sizeof on);
        return on ? ONI_STATUS_NOT_SUPPORTED : ONI_STATUS_OK;
      }
      case ONI_STREAM_PROPERTY_CROPPING: {
        if (size != static_cast<int>(sizeof(OniCropping))) return ONI_STATUS_BAD_PARAMETER;
        OniCropping cropping;
        std::memcpy(&cropping, data, sizeof cropping);
        return cropping.enabled ? ONI_STATUS_NOT_SUPPORTED : ONI_STATUS_OK;
      }
      default:
        return ONI_STATUS_NOT_SUPPORTED;
    }
  }

  // Sends one frame: the view's depth or color, with the given timestamp.
  void Send(const View& view, int frame_index, std::uint64_t timestamp_us) {
    OniFrame* frame = getServices().acquireFrame();
    if (frame == nullptr) return;
    const int width = camera_.width();
    const int height = camera_.height();
    if (type_ == ONI_SENSOR_DEPTH) {
      cv::Mat out(height, width, CV_16UC1, frame->data);
      view.depth_mm.copyTo(out);
      frame->stride = width * static_cast<int>(sizeof(OniDepthPixel));
    } else {
      cv::Mat out(height, width, CV_8UC3, frame->data);
      cv::cvtColor(view.color_bgr, out, cv::COLOR_BGR2RGB);
      frame->stride = width * static_cast<int>(sizeof(OniRGB888Pixel));
    }
    frame->sensorType = type_;
    frame->timestamp = timestamp_us;
    frame->frameIndex = frame_index;
    frame->width = width;
    frame->height = height;
    frame->videoMode = Mode();
    frame->croppingEnabled = FALSE;
    frame->cropOriginX = 0;
    frame->cropOriginY = 0;
    raiseNewFrame(frame);
    getServices().releaseFrame(frame);
  }

 private:
  template <typename T>
  static OniStatus Put(const T& value, void* data, int* size) {
    if (*size != static_cast<int>(sizeof(T))) return ONI_STATUS_BAD_PARAMETER;
    std::memcpy(data, &value, sizeof(T));
    return ONI_STATUS_OK;
  }

  CameraRole role_;
  OniSensorType type_;
  const PinholeCamera& camera_;
  std::atomic<bool> started_{false};
};

class SimDevice final : public oni::driver::DeviceBase {
 public:
  SimDevice(Feed& feed, CameraRole role, const PinholeCamera& camera);
  ~SimDevice() override;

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
  OniStatus getProperty(int id, void* data, int* size) override {
    if (id == ONI_DEVICE_PROPERTY_SERIAL_NUMBER) {
      const std::string serial = std::string("halfdr-sim-") + ToString(role_);
      if (*size < static_cast<int>(serial.size() + 1)) return ONI_STATUS_BAD_PARAMETER;
      std::memcpy(data, serial.c_str(), serial.size() + 1);
      *size = static_cast<int>(serial.size() + 1);
      return ONI_STATUS_OK;
    }
    if (id == ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION) {
      if (*size != static_cast<int>(sizeof(OniImageRegistrationMode))) return ONI_STATUS_BAD_PARAMETER;
      std::memcpy(data, &registration_, sizeof registration_);
      return ONI_STATUS_OK;
    }
    return ONI_STATUS_NOT_SUPPORTED;
  }
  OniStatus setProperty(int id, const void* data, int size) override {
    if (id != ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION) return ONI_STATUS_NOT_SUPPORTED;
    if (size != static_cast<int>(sizeof(OniImageRegistrationMode))) return ONI_STATUS_BAD_PARAMETER;
    // The simulator renders depth and color from one optical center: registered either way.
    std::memcpy(&registration_, data, sizeof registration_);
    return ONI_STATUS_OK;
  }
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

// One set of simulated devices and the thread that feeds them: the three devices the
// environment configures, or one sensor of a dataset opened by URI.
class Feed {
 public:
  using DeviceEvent = std::function<void(const OniDeviceInfo*)>;

  // Loads the scene or dataset; false (after saying why) when it cannot be served.
  bool Load(Config config, const std::string& uri_prefix, DeviceEvent connected, DeviceEvent disconnected) {
    config_ = std::move(config);
    disconnected_ = std::move(disconnected);
    int num_frames = 0;
    try {
      if (!config_.scene.empty()) {
        scene_ = std::make_unique<Scene>(Scene::Load(config_.scene));
        simulator_ = std::make_unique<Simulator>(*scene_);
        rig_ = scene_->rig;
        num_frames = simulator_->num_frames();
      } else {
        dataset_ = std::make_unique<DatasetReader>(config_.dataset);
        rig_ = dataset_->rig();
        num_frames = dataset_->num_frames();
      }
    } catch (const std::exception& e) {
      Complain((config_.scene.empty() ? "dataset " + config_.dataset : "HALFDR_SIM_SCENE=" + config_.scene) + ": " +
               e.what());
      return false;
    }
    if (config_.end < 0) config_.end = num_frames;
    if (config_.end > num_frames) {
      Complain("HALFDR_SIM_FRAMES: there are " + std::to_string(num_frames) + " frames");
      return false;
    }
    for (CameraRole role : kCameraRoles) {
      OniDeviceInfo& info = infos_[role];
      std::memset(&info, 0, sizeof info);
      std::snprintf(info.uri, sizeof info.uri, "%s%s", uri_prefix.c_str(), ToString(role));
      std::snprintf(info.vendor, sizeof info.vendor, "halfdr");
      std::snprintf(info.name, sizeof info.name, "simulated Xtion (%s)", ToString(role));
      if (config_.present[role]) connected(&info);
    }
    return true;
  }

  ~Feed() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    for (SimDevice* d : devices_) delete d;
  }

  bool Offers(const char* uri) const {
    for (CameraRole role : kCameraRoles) {
      if (std::strcmp(uri, infos_[role].uri) == 0 && config_.present[role]) return true;
    }
    return false;
  }

  SimDevice* Open(const char* uri);
  bool Close(oni::driver::DeviceBase* device);
  void Rename(CameraRole role, const std::string& uri) {
    std::snprintf(infos_[role].uri, sizeof infos_.left().uri, "%s", uri.c_str());
  }
  const OniDeviceInfo* info(CameraRole role) const { return &infos_[role]; }

  // Streams call these as they are created and destroyed.
  void AddStream(SimStream* stream) {
    std::lock_guard<std::mutex> lock(mutex_);
    streams_.push_back(stream);
    if (!thread_.joinable()) {
      first_stream_ = std::chrono::steady_clock::now();
      thread_ = std::thread([this] { Serve(); });
    }
  }
  void RemoveStream(SimStream* stream) {
    std::lock_guard<std::mutex> lock(mutex_);
    streams_.erase(std::remove(streams_.begin(), streams_.end(), stream), streams_.end());
  }

 private:
  // Waits until every present device's two streams have started (or a second has passed),
  // then renders (or reads) the frames and sends them at the configured pace.
  void Serve() {
    int wanted = 0;
    for (bool p : config_.present) wanted += p ? 2 : 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_until(lock, first_stream_ + std::chrono::seconds(1), [&] {
        return stopping_ || std::count_if(streams_.begin(), streams_.end(),
                                          [](const SimStream* s) { return s->started(); }) >= wanted;
      });
    }
    const auto period = std::chrono::duration<double>(1.0 / config_.fps);
    const auto t0 = std::chrono::steady_clock::now();
    SimulatedFrame frame;
    for (int f = config_.begin; f < config_.end; ++f) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const auto due = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * (f - config_.begin));
        if (wake_.wait_until(lock, due, [&] { return stopping_; })) return;
      }
      if (config_.unplug_role && f == config_.unplug_frame) Unplug(*config_.unplug_role);
      try {
        if (simulator_) {
          simulator_->Render(f, &frame);
        } else {
          const FrameRecord& record = dataset_->record(f);
          frame.index = record.index;
          frame.timestamp_us = record.timestamp_us;
          for (CameraRole role : kCameraRoles) {
            if (!config_.present[role]) continue;
            frame.views[role].color_bgr = dataset_->ReadImage(f, std::string(ToString(role)) + "_color");
            frame.views[role].depth_mm = dataset_->ReadImage(f, std::string(ToString(role)) + "_depth");
          }
        }
      } catch (const std::exception& e) {
        Complain(std::string("frame ") + std::to_string(f) + ": " + e.what());
        break;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      for (SimStream* stream : streams_) {
        const CameraRole role = stream->role();
        if (!stream->started() || gone_[role]) continue;
        stream->Send(frame.views[role], frame.index,
                     static_cast<std::uint64_t>(std::max<std::int64_t>(0, frame.timestamp_us + config_.clock_offset_us[role])));
      }
    }
    // The cable is pulled a moment after the last frame, center first: a reader has
    // the last frames, and the input ends rather than dropping to one side.
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (wake_.wait_for(lock, std::chrono::milliseconds(300), [&] { return stopping_; })) return;
    }
    for (CameraRole role : {CameraRole::kCenter, CameraRole::kLeft, CameraRole::kRight}) Unplug(role);
  }

  void Unplug(CameraRole role) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (gone_[role] || !config_.present[role]) return;
      gone_[role] = true;
    }
    disconnected_(&infos_[role]);
  }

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
  std::chrono::steady_clock::time_point first_stream_;
  std::thread thread_;
};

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
    auto feed = std::make_unique<Feed>();
    if (feed->Load(std::move(*config), kUriPrefix, Connected(), Disconnected())) feeds_.push_back(std::move(feed));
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
    const std::string text = uri;
    const std::string scheme = "halfdr-dataset://";
    const std::size_t at = text.find('@');
    if (text.rfind(scheme, 0) != 0 || at == std::string::npos) return ONI_STATUS_ERROR;
    const auto role = ParseRole(text.substr(scheme.size(), at - scheme.size()));
    if (!role) return ONI_STATUS_ERROR;
    Config config;
    config.dataset = text.substr(at + 1);
    config.fps = 100;
    config.present = {false, false, false};
    config.present[*role] = true;
    auto feed = std::make_unique<Feed>();
    // The device's URI is the one asked for: prefix "halfdr-dataset://", the role, "@DIR".
    const std::string prefix = scheme;
    if (!feed->Load(std::move(config), prefix, [](const OniDeviceInfo*) {}, Disconnected())) return ONI_STATUS_ERROR;
    feed->Rename(*role, text);
    deviceConnected(feed->info(*role));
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

SimDevice::SimDevice(Feed& feed, CameraRole role, const PinholeCamera& camera)
    : feed_(feed), role_(role), camera_(camera) {
  const OniSensorType types[2] = {ONI_SENSOR_DEPTH, ONI_SENSOR_COLOR};
  for (int k = 0; k < 2; ++k) {
    modes_[k] = SimStream(role, types[k], camera).Mode();
    sensors_[k].sensorType = types[k];
    sensors_[k].numSupportedVideoModes = 1;
    sensors_[k].pSupportedVideoModes = &modes_[k];
  }
}

SimDevice::~SimDevice() = default;

SimDevice* Feed::Open(const char* uri) {
  for (CameraRole role : kCameraRoles) {
    if (std::strcmp(uri, infos_[role].uri) != 0 || !config_.present[role]) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    if (gone_[role]) return nullptr;
    if (devices_[role] == nullptr) devices_[role] = new SimDevice(*this, role, rig_.camera(role));
    return devices_[role];
  }
  return nullptr;
}

bool Feed::Close(oni::driver::DeviceBase* device) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (SimDevice*& d : devices_) {
    if (d == device) {
      delete d;
      d = nullptr;
      return true;
    }
  }
  return false;
}

oni::driver::StreamBase* SimDevice::createStream(OniSensorType type) {
  if (type != ONI_SENSOR_DEPTH && type != ONI_SENSOR_COLOR) return nullptr;
  auto* stream = new SimStream(role_, type, camera_);
  feed_.AddStream(stream);
  return stream;
}

void SimDevice::destroyStream(oni::driver::StreamBase* stream) {
  auto* sim_stream = static_cast<SimStream*>(stream);
  feed_.RemoveStream(sim_stream);
  delete sim_stream;
}

}  // namespace
}  // namespace halfdr::sim

ONI_EXPORT_DRIVER(halfdr::sim::SimDriver)
