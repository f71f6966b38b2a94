// The OpenNI2 frame source (openni2_source.h). Compiled only with HALFDR_WITH_OPENNI2.

#include "halfdr/input/openni2_source.h"

#include <OpenNI.h>
#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstdio>
#include <deque>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "halfdr/input/dataset.h"
#include "halfdr/common/error.h"
#include "halfdr/input/triplet_assembler.h"
#include "halfdr/common/yaml_fields.h"

namespace halfdr {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kFps = 30;

std::string ExtendedError() {
  std::string text = openni::OpenNI::getExtendedError();
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!text.empty() && blank(text.back())) text.pop_back();
  std::size_t start = 0;
  while (start < text.size() && blank(text[start])) ++start;
  text.erase(0, start);
  return text.empty() ? "no details from OpenNI2" : text;
}

// OpenNI2 initialized once per process and shut down with the last source. Its
// initialize() may change the working directory while it loads drivers; it is put back.
class OpenNiSession {
 public:
  static std::shared_ptr<OpenNiSession> Get() {
    static std::mutex mutex;
    static std::weak_ptr<OpenNiSession> current;
    std::lock_guard<std::mutex> lock(mutex);
    std::shared_ptr<OpenNiSession> session = current.lock();
    if (!session) {
      session = std::shared_ptr<OpenNiSession>(new OpenNiSession());
      current = session;
    }
    return session;
  }
  ~OpenNiSession() { openni::OpenNI::shutdown(); }

 private:
  // OpenNI2 unloads its drivers at shutdown; what they never freed then shows in leak
  // reports as "<unknown module>". Loading them once more with RTLD_NODELETE keeps them
  // mapped for the process's life, so that such reports name the driver (and the test
  // suite's leak suppressions can).
  static void KeepDriversMapped() {
    Dl_info info;
    if (dladdr(reinterpret_cast<void*>(&oniInitialize), &info) == 0 || info.dli_fname == nullptr) return;
    const fs::path drivers = fs::path(info.dli_fname).parent_path() / "OpenNI2" / "Drivers";
    std::error_code error;
    for (const fs::directory_entry& entry : fs::directory_iterator(drivers, error)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("lib", 0) == 0 && name.size() > 5 && name.compare(name.size() - 5, 5, ".so.0") == 0) {
        dlopen(entry.path().c_str(), RTLD_LAZY | RTLD_NODELETE);
      }
    }
  }

  OpenNiSession() {
    KeepDriversMapped();
    std::error_code error;
    const fs::path cwd = fs::current_path(error);
    const openni::Status status = openni::OpenNI::initialize();
    if (!error) fs::current_path(cwd, error);
    if (status != openni::STATUS_OK) throw InputError("openni2: cannot initialize OpenNI2: " + ExtendedError());
  }
};

std::string PixelFormatName(openni::PixelFormat format) {
  switch (format) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM: return "depth 1 mm";
    case openni::PIXEL_FORMAT_DEPTH_100_UM: return "depth 100 um";
    case openni::PIXEL_FORMAT_SHIFT_9_2: return "shift 9.2";
    case openni::PIXEL_FORMAT_SHIFT_9_3: return "shift 9.3";
    case openni::PIXEL_FORMAT_RGB888: return "RGB888";
    case openni::PIXEL_FORMAT_YUV422: return "YUV422";
    case openni::PIXEL_FORMAT_GRAY8: return "gray 8";
    case openni::PIXEL_FORMAT_GRAY16: return "gray 16";
    case openni::PIXEL_FORMAT_JPEG: return "JPEG";
    case openni::PIXEL_FORMAT_YUYV: return "YUYV";
  }
  return "format " + std::to_string(static_cast<int>(format));
}

std::string ModeName(const openni::VideoMode& mode) {
  return std::to_string(mode.getResolutionX()) + "x" + std::to_string(mode.getResolutionY()) + " " +
         PixelFormatName(mode.getPixelFormat()) + " at " + std::to_string(mode.getFps()) + " Hz";
}

const char* KindName(StreamKind kind) { return kind == StreamKind::kDepth ? "depth" : "color"; }

// Converts a frame into the conventions of camera.h: depth CV_16UC1 mm, color BGR.
cv::Mat ToImage(const openni::VideoFrameRef& frame, StreamKind kind) {
  const int w = frame.getWidth();
  const int h = frame.getHeight();
  void* data = const_cast<void*>(frame.getData());
  const auto stride = static_cast<std::size_t>(frame.getStrideInBytes());
  cv::Mat image;
  if (kind == StreamKind::kDepth) {
    cv::Mat(h, w, CV_16UC1, data, stride).copyTo(image);
  } else {
    cv::cvtColor(cv::Mat(h, w, CV_8UC3, data, stride), image, cv::COLOR_RGB2BGR);
  }
  return image;
}

// What OpenNI2's recorder does not keep, per stream of a recording: the sensor's clock at
// the first frame (it starts every stream at 0) and the sensor's frame numbers (it counts
// from 1).
struct OniClock {
  std::array<std::int64_t, 2> first_timestamp_us{};
  std::array<std::vector<int>, 2> frame_indices;
};

void WriteOniClock(const fs::path& oni_file, const OniClock& clock) {
  const fs::path path = OniClockPath(oni_file);
  const fs::path temp = path.string() + ".partial";
  {
    YAML::Emitter out;
    out << YAML::BeginMap;
    for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
      const int k = static_cast<int>(kind);
      out << YAML::Key << KindName(kind) << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "first_timestamp_us" << YAML::Value << clock.first_timestamp_us[k];
      out << YAML::Key << "frame_indices" << YAML::Value << YAML::Flow << clock.frame_indices[k];
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
    std::ofstream file(temp);
    file << "# The sensor's clock and frame numbers for " << oni_file.filename().string()
         << " (OpenNI2's recorder starts each stream at time 0, frame 1); halfdr's playback puts them back.\n"
         << out.c_str() << "\n";
    if (!file) throw InputError(temp.string() + ": cannot write the file");
  }
  std::error_code error;
  fs::rename(temp, path, error);
  if (error) throw InputError(path.string() + ": cannot write the file: " + error.message());
}

std::optional<OniClock> ReadOniClock(const fs::path& oni_file) {
  const fs::path path = OniClockPath(oni_file);
  if (!fs::exists(path)) return std::nullopt;
  const YAML::Node root = yaml::LoadFile(path);
  ProblemList problems;
  yaml::MapReader top(root, path.string(), "", &problems);
  OniClock clock;
  for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
    yaml::MapReader stream = top.Map(KindName(kind), KindName(kind));
    const int k = static_cast<int>(kind);
    clock.first_timestamp_us[k] = static_cast<std::int64_t>(stream.Number("first_timestamp_us"));
    for (double index : stream.Numbers("frame_indices")) clock.frame_indices[k].push_back(static_cast<int>(index));
    stream.RejectUnknownKeys();
  }
  top.RejectUnknownKeys();
  problems.ThrowIfAny();
  return clock;
}

struct Sensor {
  CameraRole role = CameraRole::kCenter;
  std::string name;  // the URI or file, for messages
  openni::Device device;
  std::array<openni::VideoStream, 2> streams;  // by StreamKind
  OniClock clock;                    // playback: from the clock file
  std::array<int, 2> frames_total{}; // playback: from the file
  std::array<int, 2> frames_read{};
  std::atomic<bool> gone{false};
};

class OpenNi2Source final : public LiveFrameSource, private openni::OpenNI::DeviceDisconnectedListener {
 public:
  OpenNi2Source(const OpenNi2Options& options, std::unique_ptr<JointStateSource> joints)
      : options_(options), joints_(std::move(joints)), session_(OpenNiSession::Get()),
        assembler_(options.max_skew_us) {
    for (CameraRole role : kCameraRoles) {
      auto sensor = std::make_unique<Sensor>();
      sensor->role = role;
      sensors_[role] = std::move(sensor);
    }
    if (options_.input == OpenNi2Options::Input::kFiles) {
      OpenFiles();
    } else {
      OpenDevices();
    }
  }

  ~OpenNi2Source() override {
    RequestStop();
    for (std::thread& t : threads_) {
      if (t.joinable()) t.join();
    }
    if (options_.input == OpenNi2Options::Input::kDevices) {
      openni::OpenNI::removeDeviceDisconnectedListener(this);
    }
    for (auto& sensor : sensors_) {
      for (openni::VideoStream& s : sensor->streams) {
        s.stop();
        s.destroy();
      }
      sensor->device.close();
    }
  }

  const Rig& rig() const override { return options_.rig; }
  fs::path urdf_path() const override { return options_.urdf; }
  Eigen::Isometry3d X_WBase() const override { return options_.X_WBase; }
  cv::Mat PastImage() const override { return options_.past_bgr; }
  int num_frames() const override {
    if (options_.input != OpenNi2Options::Input::kFiles) return -1;
    return center().frames_total[static_cast<int>(StreamKind::kDepth)];
  }

  void RequestStop() override {
    stop_.store(true);
  }

  std::vector<std::string> TakeMessages() override {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    out.swap(messages_);
    return out;
  }

  std::string Report() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string text = std::to_string(assembler_.stats().triplets) + " triplets within " +
                       FormatNumber(static_cast<double>(options_.max_skew_us) / 1000.0) + " ms\n" +
                       assembler_.stats().ToString();
    if (dropped_waiting_ > 0) {
      text += std::to_string(dropped_waiting_) + " triplets dropped because processing fell behind\n";
    }
    return text;
  }

  PerCamera<bool> active() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return {assembler_.active(CameraRole::kLeft), assembler_.active(CameraRole::kCenter),
            assembler_.active(CameraRole::kRight)};
  }

  bool Next(Triplet* triplet) override {
    HALFDR_CHECK(triplet != nullptr);
    std::optional<AssembledTriplet> next;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      for (;;) {
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
        if (!waiting_.empty()) {
          next = std::move(waiting_.front());
          waiting_.pop_front();
          break;
        }
        if (ended_ || stop_.load()) return false;
        if (options_.input == OpenNi2Options::Input::kFiles) {
          lock.unlock();
          const bool more = ReadNextFileFrame();
          lock.lock();
          if (!more) {
            CollectTriplets(/*flush=*/true);
            ended_ = waiting_.empty();
          }
          continue;
        }
        changed_.wait_for(lock, std::chrono::milliseconds(100));
      }
    }
    changed_.notify_all();  // room for the playback readers
    triplet->index = next->frame_index;
    triplet->timestamp_us = next->timestamp_us;
    triplet->q = joints_ ? joints_->At(next->timestamp_us) : Eigen::VectorXd();
    for (CameraRole role : kCameraRoles) {
      RgbdView& view = triplet->views[role];
      view.depth_mm = next->images[StreamId(role, StreamKind::kDepth)];
      view.color_bgr = next->images[StreamId(role, StreamKind::kColor)];
      view.arm_mask = cv::Mat();
    }
    return true;
  }

 private:
  Sensor& center() { return *sensors_[CameraRole::kCenter]; }
  const Sensor& center() const { return *sensors_[CameraRole::kCenter]; }

  // ---- Live devices -------------------------------------------------------------------

  void OpenDevices() {
    openni::Array<openni::DeviceInfo> list;
    openni::OpenNI::enumerateDevices(&list);
    std::vector<std::string> found;
    for (int i = 0; i < list.getSize(); ++i) found.emplace_back(list[i].getUri());
    const auto found_text = [&] {
      std::string text = std::to_string(found.size()) + (found.size() == 1 ? " device" : " devices");
      for (std::size_t i = 0; i < found.size(); ++i) text += (i == 0 ? ": " : ", ") + found[i];
      return text;
    };
    PerCamera<std::string> uris = options_.uris;
    bool need_serials = false;
    for (CameraRole role : kCameraRoles) {
      if (uris[role].empty()) uris[role] = options_.rig.device(role).uri;
      if (uris[role].empty()) need_serials = true;
    }
    if (found.empty()) {
      std::string tried;
      for (CameraRole role : kCameraRoles) {
        const std::string& uri = uris[role];
        const std::string& serial = options_.rig.device(role).serial;
        tried += std::string(tried.empty() ? "" : ", ") + ToString(role) + " " +
                 (!uri.empty() ? uri : serial.empty() ? "(no URI or serial given)" : "serial \"" + serial + "\"");
      }
      throw InputError("openni2: no devices found (tried " + tried +
                       "); are the sensors plugged in and their driver installed?");
    }
    if (need_serials) MatchSerials(found, &uris, found_text());
    int missing = 0;
    std::string missing_text;
    for (CameraRole role : kCameraRoles) {
      const std::string& uri = uris[role];
      if (std::find(found.begin(), found.end(), uri) == found.end()) {
        ++missing;
        missing_text += std::string(missing_text.empty() ? "" : "; ") + ToString(role) + " sensor: no device at URI \"" +
                        uri + "\"";
      }
    }
    if (missing > 0) {
      throw InputError("openni2: " + missing_text + " (" + found_text() + ", 3 needed)");
    }
    openni::OpenNI::addDeviceDisconnectedListener(this);
    for (CameraRole role : kCameraRoles) {
      Sensor& sensor = *sensors_[role];
      sensor.name = uris[role];
      if (sensor.device.open(sensor.name.c_str()) != openni::STATUS_OK) {
        throw InputError("openni2: " + std::string(ToString(role)) + " sensor: cannot open \"" + sensor.name +
                         "\": " + ExtendedError());
      }
      OpenStreams(sensor);
    }
    for (auto& sensor : sensors_) {
      for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
        if (sensor->streams[static_cast<int>(kind)].start() != openni::STATUS_OK) {
          throw InputError("openni2: " + std::string(ToString(sensor->role)) + " sensor (" + sensor->name +
                           "): cannot start the " + KindName(kind) + " stream: " + ExtendedError());
        }
      }
    }
    threads_.emplace_back([this] { ReadDevices(); });
  }

  void MatchSerials(const std::vector<std::string>& found, PerCamera<std::string>* uris,
                    const std::string& found_text) {
    std::map<std::string, std::string> by_serial;
    std::string listing;
    for (const std::string& uri : found) {
      openni::Device device;
      if (device.open(uri.c_str()) != openni::STATUS_OK) continue;
      char serial[128] = {};
      int size = sizeof serial;
      if (device.getProperty(openni::DEVICE_PROPERTY_SERIAL_NUMBER, serial, &size) == openni::STATUS_OK) {
        by_serial[serial] = uri;
        listing += std::string(listing.empty() ? "" : ", ") + uri + " (serial " + serial + ")";
      }
      device.close();
    }
    for (CameraRole role : kCameraRoles) {
      std::string& uri = (*uris)[role];
      if (!uri.empty()) continue;
      const std::string& serial = options_.rig.device(role).serial;
      if (serial.empty()) {
        throw InputError(std::string("openni2: cannot tell which device is the ") + ToString(role) +
                         " sensor: give --uris LEFT,CENTER,RIGHT or the rig file's uri: or serial: (" + found_text +
                         (listing.empty() ? "" : "; " + listing) + ")");
      }
      const auto it = by_serial.find(serial);
      if (it == by_serial.end()) {
        throw InputError(std::string("openni2: ") + ToString(role) + " sensor: no device with serial \"" + serial +
                         "\" (" + found_text + (listing.empty() ? "" : "; " + listing) + ")");
      }
      uri = it->second;
    }
  }

  void OpenStreams(Sensor& sensor) {
    const PinholeCamera& camera = options_.rig.camera(sensor.role);
    const std::string who = std::string(ToString(sensor.role)) + " sensor (" + sensor.name + ")";
    for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
      const openni::SensorType type = kind == StreamKind::kDepth ? openni::SENSOR_DEPTH : openni::SENSOR_COLOR;
      const openni::PixelFormat format =
          kind == StreamKind::kDepth ? openni::PIXEL_FORMAT_DEPTH_1_MM : openni::PIXEL_FORMAT_RGB888;
      const openni::SensorInfo* info = sensor.device.getSensorInfo(type);
      if (info == nullptr) throw InputError("openni2: " + who + " has no " + KindName(kind) + " sensor");
      std::optional<openni::VideoMode> chosen;
      std::string offered;
      const openni::Array<openni::VideoMode>& modes = info->getSupportedVideoModes();
      for (int m = 0; m < modes.getSize(); ++m) {
        offered += std::string(offered.empty() ? "" : ", ") + ModeName(modes[m]);
        if (modes[m].getPixelFormat() == format && modes[m].getResolutionX() == camera.width() &&
            modes[m].getResolutionY() == camera.height() && modes[m].getFps() == kFps) {
          chosen = modes[m];
        }
      }
      openni::VideoMode wanted;
      wanted.setPixelFormat(format);
      wanted.setResolution(camera.width(), camera.height());
      wanted.setFps(kFps);
      if (!chosen && !sensor.device.isFile()) {
        throw InputError("openni2: " + who + " offers no " + KindName(kind) + " mode " + ModeName(wanted) +
                         " (the rig camera's size); it offers " + (offered.empty() ? "none" : offered));
      }
      openni::VideoStream& stream = sensor.streams[static_cast<int>(kind)];
      if (stream.create(sensor.device, type) != openni::STATUS_OK) {
        throw InputError("openni2: " + who + ": cannot create the " + KindName(kind) + " stream: " + ExtendedError());
      }
      if (sensor.device.isFile()) {
        // A recording plays back in the mode it was recorded in.
        const openni::VideoMode recorded = stream.getVideoMode();
        if (recorded.getPixelFormat() != format || recorded.getResolutionX() != camera.width() ||
            recorded.getResolutionY() != camera.height()) {
          throw InputError(sensor.name + ": the " + KindName(kind) + " stream was recorded as " + ModeName(recorded) +
                           "; the rig camera needs " + ModeName(wanted));
        }
      } else if (stream.setVideoMode(*chosen) != openni::STATUS_OK) {
        throw InputError("openni2: " + who + ": cannot set the " + KindName(kind) + " mode " + ModeName(*chosen) +
                         ": " + ExtendedError());
      }
      if (stream.isPropertySupported(openni::STREAM_PROPERTY_MIRRORING)) stream.setMirroringEnabled(false);
    }
    if (sensor.device.isFile()) return;  // a recording is registered as it was recorded
    if (sensor.device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
      sensor.device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    } else {
      Message("warning: " + who + " cannot register depth to color; depth and color pixels may not correspond");
    }
    sensor.device.setDepthColorSyncEnabled(true);  // a hint; not every driver offers it
  }

  void onDeviceDisconnected(const openni::DeviceInfo* info) override {
    for (auto& sensor : sensors_) {
      if (sensor->name == info->getUri()) sensor->gone.store(true);
    }
    changed_.notify_all();
  }

  void Message(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.push_back(text);
  }

  void Fail(std::exception_ptr error) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = error;
    ended_ = true;
    changed_.notify_all();
  }

  // Called with mutex_ held after frames were pushed: moves complete triplets to the
  // consumer and watches for a skew that never lets a triplet through.
  void CollectTriplets(bool flush) {
    AssembledTriplet t;
    while (assembler_.Pop(&t, flush)) {
      waiting_.push_back(std::move(t));
      if (options_.input == OpenNi2Options::Input::kDevices && waiting_.size() > options_.max_waiting_triplets) {
        waiting_.pop_front();
        ++dropped_waiting_;
      }
    }
    if (assembler_.consecutive_unmatched() >= options_.unmatched_limit) {
      throw InputError("openni2: no triplet within the maximum skew of " +
                       FormatNumber(static_cast<double>(options_.max_skew_us) / 1000.0) + " ms in " +
                       std::to_string(assembler_.consecutive_unmatched()) + " center frames in a row: " +
                       assembler_.last_mismatch() +
                       "; check that the sensors run at 30 Hz on one clock, or raise --max-skew-ms");
    }
    changed_.notify_all();
  }

  void ReadDevices() {
    try {
      Clock::time_point last_frame = Clock::now();
      while (!stop_.load()) {
        std::vector<openni::VideoStream*> streams;
        std::vector<int> ids;
        // The center first: once it has gone the input ends, whatever else has gone too.
        for (CameraRole role : {CameraRole::kCenter, CameraRole::kLeft, CameraRole::kRight}) {
          const std::unique_ptr<Sensor>& sensor = sensors_[role];
          if (sensor->gone.load()) {
            bool was_active;
            {
              std::lock_guard<std::mutex> lock(mutex_);
              was_active = assembler_.active(sensor->role);
              if (was_active) assembler_.SetActive(sensor->role, false);
            }
            if (!was_active) continue;
            if (sensor->role == CameraRole::kCenter) {
              Message("the center sensor (" + sensor->name + ") disconnected; the input ends");
              std::lock_guard<std::mutex> lock(mutex_);
              CollectTriplets(/*flush=*/true);
              ended_ = true;
              changed_.notify_all();
              return;
            }
            const CameraRole other = sensor->role == CameraRole::kLeft ? CameraRole::kRight : CameraRole::kLeft;
            Message(std::string("the ") + ToString(sensor->role) + " sensor (" + sensor->name +
                    ") disconnected; going on with the center and " + ToString(other) +
                    " sensors (one-side mode)");
            continue;
          }
          for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
            streams.push_back(&sensor->streams[static_cast<int>(kind)]);
            ids.push_back(StreamId(sensor->role, kind));
          }
        }
        int ready = -1;
        const openni::Status status =
            openni::OpenNI::waitForAnyStream(streams.data(), static_cast<int>(streams.size()), &ready, 100);
        if (status != openni::STATUS_OK) {
          if (std::chrono::duration<double>(Clock::now() - last_frame).count() > options_.stall_s) {
            throw InputError("openni2: no frames from any sensor for " + FormatNumber(options_.stall_s) + " s");
          }
          continue;
        }
        openni::VideoFrameRef frame;
        if (streams[static_cast<std::size_t>(ready)]->readFrame(&frame) != openni::STATUS_OK) continue;
        last_frame = Clock::now();
        const int id = ids[static_cast<std::size_t>(ready)];
        const auto kind = static_cast<StreamKind>(id % 2);
        StreamFrame f{id, static_cast<std::int64_t>(frame.getTimestamp()), frame.getFrameIndex(), ToImage(frame, kind)};
        std::lock_guard<std::mutex> lock(mutex_);
        assembler_.Push(std::move(f));
        CollectTriplets(/*flush=*/false);
      }
    } catch (...) {
      Fail(std::current_exception());
    }
  }

  // ---- Playback -----------------------------------------------------------------------

  void OpenFiles() {
    bool any_without_clock = false;
    for (auto& sensor : sensors_) {
      const fs::path file = options_.files[sensor->role];
      sensor->name = file.string();
      if (!fs::is_regular_file(file)) {
        throw InputError(file.string() + ": no such recording (expected the " + ToString(sensor->role) +
                         " sensor's .oni file)");
      }
      if (sensor->device.open(file.c_str()) != openni::STATUS_OK || !sensor->device.isFile()) {
        throw InputError(file.string() + ": cannot play back (expected an OpenNI2 .oni recording): " + ExtendedError());
      }
      openni::PlaybackControl* control = sensor->device.getPlaybackControl();
      control->setSpeed(-1);  // manual: one frame per read, none dropped
      control->setRepeatEnabled(false);
      OpenStreams(*sensor);
      for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
        const int k = static_cast<int>(kind);
        sensor->frames_total[k] = control->getNumberOfFrames(sensor->streams[k]);
      }
      if (const auto clock = ReadOniClock(file)) {
        sensor->clock = *clock;
      } else {
        any_without_clock = true;
      }
    }
    if (any_without_clock) {
      Message("note: not every recording has its clock file (" + OniClockPath("NAME.oni").string() +
              "); recordings without one are taken to start at time 0 and frame 1");
    }
    for (auto& sensor : sensors_) {
      for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
        if (sensor->streams[static_cast<int>(kind)].start() != openni::STATUS_OK) {
          throw InputError(sensor->name + ": cannot start the " + KindName(kind) + " stream: " + ExtendedError());
        }
      }
    }
  }

  // Playback reads in the consumer's thread. In manual mode the player hands out one more
  // frame, to whichever stream it belongs, each time waitForAnyStream finds no frame
  // ready, and a frame handed to a stream nobody reads would be overwritten by the next.
  // So each read waits on both streams of a recording and takes the one that is ready:
  // never more than one frame is out, and none is lost. The recordings are read in turn.
  // Returns false when every recording has been read to the end.
  bool ReadNextFileFrame() {
    for (int tries = 0; tries < 3; ++tries) {
      Sensor& sensor = *sensors_[kCameraRoles[static_cast<std::size_t>(next_file_)]];
      next_file_ = (next_file_ + 1) % 3;
      std::vector<openni::VideoStream*> streams;
      std::vector<int> kinds;
      for (int k = 0; k < 2; ++k) {
        if (sensor.frames_read[k] < sensor.frames_total[k]) {
          streams.push_back(&sensor.streams[k]);
          kinds.push_back(k);
        }
      }
      if (streams.empty()) continue;
      int ready = -1;
      if (openni::OpenNI::waitForAnyStream(streams.data(), static_cast<int>(streams.size()), &ready, 2000) !=
          openni::STATUS_OK) {
        // Fewer frames than the header says (a recording cut short): take what is there.
        for (int k : kinds) {
          Message("note: " + sensor.name + ": " + KindName(static_cast<StreamKind>(k)) + " ends after " +
                  std::to_string(sensor.frames_read[k]) + " of the " + std::to_string(sensor.frames_total[k]) +
                  " frames its header counts");
          sensor.frames_total[k] = sensor.frames_read[k];
        }
        return true;
      }
      const int k = kinds[static_cast<std::size_t>(ready)];
      openni::VideoFrameRef frame;
      if (sensor.streams[k].readFrame(&frame) != openni::STATUS_OK) {
        throw InputError(sensor.name + ": cannot read " + KindName(static_cast<StreamKind>(k)) + " frame " +
                         std::to_string(sensor.frames_read[k] + 1) + ": " + ExtendedError());
      }
      ++sensor.frames_read[k];
      const auto kind = static_cast<StreamKind>(k);
      const std::vector<int>& indices = sensor.clock.frame_indices[k];
      const auto n = static_cast<std::size_t>(sensor.frames_read[k] - 1);
      StreamFrame f{StreamId(sensor.role, kind),
                    static_cast<std::int64_t>(frame.getTimestamp()) + sensor.clock.first_timestamp_us[k],
                    n < indices.size() ? indices[n] : frame.getFrameIndex(), ToImage(frame, kind)};
      std::lock_guard<std::mutex> lock(mutex_);
      assembler_.Push(std::move(f));
      CollectTriplets(/*flush=*/false);
      return true;
    }
    return false;
  }

  OpenNi2Options options_;
  std::unique_ptr<JointStateSource> joints_;
  std::shared_ptr<OpenNiSession> session_;
  PerCamera<std::unique_ptr<Sensor>> sensors_;
  std::vector<std::thread> threads_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  TripletAssembler assembler_;
  std::deque<AssembledTriplet> waiting_;
  std::int64_t dropped_waiting_ = 0;
  std::vector<std::string> messages_;
  std::exception_ptr error_;
  bool ended_ = false;
  int next_file_ = 0;
  std::atomic<bool> stop_{false};
};

}  // namespace

std::unique_ptr<LiveFrameSource> OpenOpenNi2Source(const OpenNi2Options& options,
                                                   std::unique_ptr<JointStateSource> joints) {
  return std::make_unique<OpenNi2Source>(options, std::move(joints));
}

bool OpenNi2Available() { return true; }

namespace {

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

}  // namespace

void WriteOniRecordings(const fs::path& dataset_dir, const fs::path& out_dir) {
  const DatasetReader dataset(dataset_dir);
  if (dataset.num_frames() == 0) throw InputError(dataset_dir.string() + ": no frames to write as .oni recordings");
  OniClock clock;
  for (int k = 0; k < 2; ++k) {
    clock.first_timestamp_us[k] = dataset.record(0).timestamp_us;
    for (int i = 0; i < dataset.num_frames(); ++i) clock.frame_indices[k].push_back(dataset.record(i).index);
  }
  const std::shared_ptr<OpenNiSession> session = OpenNiSession::Get();
  for (CameraRole role : kCameraRoles) {
    const std::string uri = std::string("halfdr-dataset://") + ToString(role) + "@" + fs::absolute(dataset_dir).string();
    const fs::path file = out_dir / (std::string(ToString(role)) + ".oni");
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
    const bool finished = ok && done.Wait(10.0 + dataset.num_frames() / 10.0);
    recorder.destroy();  // writes what is queued and closes the file
    for (openni::VideoStream& stream : streams) {
      stream.stop();
      stream.destroy();
    }
    device.close();
    openni::OpenNI::removeDeviceDisconnectedListener(&done);
    if (!ok) throw InputError(file.string() + ": cannot record: " + error);
    if (!finished) throw InputError(file.string() + ": the dataset's frames did not all arrive in time");
    WriteOniClock(file, clock);
  }
}

}  // namespace halfdr
