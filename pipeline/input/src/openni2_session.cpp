// The OpenNI2 session and the opening of sensors (openni2_session.h). Compiled only with
// HALFDR_WITH_OPENNI2.

#include "openni2_session.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "halfdr/common/error.h"
#include "halfdr/input/triplet_assembler.h"

namespace halfdr {

namespace fs = std::filesystem;

namespace {

// OpenNI2 unloads its drivers at shutdown; what they never freed then shows in leak
// reports as "<unknown module>". Loading them once more with RTLD_NODELETE keeps them
// mapped for the process's life, so that such reports name the driver (and the test
// suite's leak suppressions can).
void KeepDriversMapped() {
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

// ---- Finding the live devices ---------------------------------------------------------

std::vector<std::string> EnumerateDeviceUris() {
  openni::Array<openni::DeviceInfo> list;
  openni::OpenNI::enumerateDevices(&list);
  std::vector<std::string> found;
  for (int i = 0; i < list.getSize(); ++i) found.emplace_back(list[i].getUri());
  return found;
}

// "2 devices: URI, URI".
std::string FoundText(const std::vector<std::string>& found) {
  std::string text = std::to_string(found.size()) + (found.size() == 1 ? " device" : " devices");
  for (std::size_t i = 0; i < found.size(); ++i) text += (i == 0 ? ": " : ", ") + found[i];
  return text;
}

[[noreturn]] void ThrowNoDevices(const PerCamera<std::string>& uris, const Rig& rig) {
  std::string tried;
  for (CameraRole role : kCameraRoles) {
    if (!rig.has(role)) continue;
    const std::string& uri = uris[role];
    const std::string& serial = rig.device(role).serial;
    tried += std::string(tried.empty() ? "" : ", ") + ToString(role) + " " +
             (!uri.empty() ? uri : serial.empty() ? "(no URI or serial given)" : "serial \"" + serial + "\"");
  }
  throw InputError("openni2: no devices found (tried " + tried +
                   "); are the sensors plugged in and their driver installed?");
}

// Fills in the URIs not given from the serial numbers of the devices found.
void MatchSerials(const std::vector<std::string>& found, const Rig& rig, PerCamera<std::string>* uris) {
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
  const std::string found_text = FoundText(found) + (listing.empty() ? "" : "; " + listing);
  for (CameraRole role : kCameraRoles) {
    std::string& uri = (*uris)[role];
    if (!uri.empty() || !rig.has(role)) continue;
    const std::string& serial = rig.device(role).serial;
    if (serial.empty()) {
      throw InputError(std::string("openni2: cannot tell which device is the ") + ToString(role) +
                       " sensor: give --uris, one per rig camera left to right, or the rig file's uri: or serial: (" + found_text + ")");
    }
    const auto it = by_serial.find(serial);
    if (it == by_serial.end()) {
      throw InputError(std::string("openni2: ") + ToString(role) + " sensor: no device with serial \"" + serial +
                       "\" (" + found_text + ")");
    }
    uri = it->second;
  }
}

void CheckAllFound(const std::vector<std::string>& found, const PerCamera<std::string>& uris, const Rig& rig) {
  std::string missing_text;
  int needed = 0;
  for (CameraRole role : kCameraRoles) {
    if (!rig.has(role)) continue;
    ++needed;
    const std::string& uri = uris[role];
    if (std::find(found.begin(), found.end(), uri) == found.end()) {
      missing_text += std::string(missing_text.empty() ? "" : "; ") + ToString(role) + " sensor: no device at URI \"" +
                      uri + "\"";
    }
  }
  if (!missing_text.empty()) {
    throw InputError("openni2: " + missing_text + " (" + FoundText(found) + ", " + std::to_string(needed) + " needed)");
  }
}

// ---- Streams --------------------------------------------------------------------------

openni::VideoMode WantedMode(StreamKind kind, const PinholeCamera& camera) {
  openni::VideoMode wanted;
  wanted.setPixelFormat(kind == StreamKind::kDepth ? openni::PIXEL_FORMAT_DEPTH_1_MM : openni::PIXEL_FORMAT_RGB888);
  wanted.setResolution(camera.width(), camera.height());
  wanted.setFps(kSensorFps);
  return wanted;
}

// The live device's mode that is `wanted`; throws, listing the modes offered, without one.
openni::VideoMode ChooseMode(const openni::SensorInfo& info, const openni::VideoMode& wanted, StreamKind kind,
                             const std::string& who) {
  std::optional<openni::VideoMode> chosen;
  std::string offered;
  const openni::Array<openni::VideoMode>& modes = info.getSupportedVideoModes();
  for (int m = 0; m < modes.getSize(); ++m) {
    offered += std::string(offered.empty() ? "" : ", ") + ModeName(modes[m]);
    if (modes[m].getPixelFormat() == wanted.getPixelFormat() && modes[m].getResolutionX() == wanted.getResolutionX() &&
        modes[m].getResolutionY() == wanted.getResolutionY() && modes[m].getFps() == wanted.getFps()) {
      chosen = modes[m];
    }
  }
  if (!chosen) {
    throw InputError("openni2: " + who + " offers no " + ToString(kind) + " mode " + ModeName(wanted) +
                     " (the rig camera's size); it offers " + (offered.empty() ? "none" : offered));
  }
  return *chosen;
}

// A recording plays back in the mode it was recorded in; it must be the one wanted.
void CheckRecordedMode(const OpenNiSensor& sensor, const openni::VideoStream& stream, const openni::VideoMode& wanted,
                       StreamKind kind) {
  const openni::VideoMode recorded = stream.getVideoMode();
  if (recorded.getPixelFormat() != wanted.getPixelFormat() || recorded.getResolutionX() != wanted.getResolutionX() ||
      recorded.getResolutionY() != wanted.getResolutionY()) {
    throw InputError(sensor.name + ": the " + ToString(kind) + " stream was recorded as " + ModeName(recorded) +
                     "; the rig camera needs " + ModeName(wanted));
  }
}

void OpenStream(OpenNiSensor& sensor, StreamKind kind, const PinholeCamera& camera, const std::string& who) {
  const openni::SensorType type = kind == StreamKind::kDepth ? openni::SENSOR_DEPTH : openni::SENSOR_COLOR;
  const openni::SensorInfo* info = sensor.device.getSensorInfo(type);
  if (info == nullptr) throw InputError("openni2: " + who + " has no " + ToString(kind) + " sensor");
  const openni::VideoMode wanted = WantedMode(kind, camera);
  const bool recording = sensor.device.isFile();
  const openni::VideoMode chosen = recording ? wanted : ChooseMode(*info, wanted, kind, who);
  openni::VideoStream& stream = sensor.streams[static_cast<int>(kind)];
  if (stream.create(sensor.device, type) != openni::STATUS_OK) {
    throw InputError("openni2: " + who + ": cannot create the " + ToString(kind) + " stream: " + ExtendedError());
  }
  if (recording) {
    CheckRecordedMode(sensor, stream, wanted, kind);
  } else if (stream.setVideoMode(chosen) != openni::STATUS_OK) {
    throw InputError("openni2: " + who + ": cannot set the " + ToString(kind) + " mode " + ModeName(chosen) + ": " +
                     ExtendedError());
  }
  if (stream.isPropertySupported(openni::STREAM_PROPERTY_MIRRORING)) stream.setMirroringEnabled(false);
}

}  // namespace

// ---- The session ----------------------------------------------------------------------

std::shared_ptr<OpenNiSession> OpenNiSession::Get() {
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

OpenNiSession::OpenNiSession() {
  KeepDriversMapped();
  std::error_code error;
  const fs::path cwd = fs::current_path(error);
  const openni::Status status = openni::OpenNI::initialize();
  if (!error) fs::current_path(cwd, error);
  if (status != openni::STATUS_OK) throw InputError("openni2: cannot initialize OpenNI2: " + ExtendedError());
}

OpenNiSession::~OpenNiSession() { openni::OpenNI::shutdown(); }

std::string ExtendedError() {
  std::string text = openni::OpenNI::getExtendedError();
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!text.empty() && blank(text.back())) text.pop_back();
  std::size_t start = 0;
  while (start < text.size() && blank(text[start])) ++start;
  text.erase(0, start);
  return text.empty() ? "no details from OpenNI2" : text;
}

std::string ModeName(const openni::VideoMode& mode) {
  return std::to_string(mode.getResolutionX()) + "x" + std::to_string(mode.getResolutionY()) + " " +
         PixelFormatName(mode.getPixelFormat()) + " at " + std::to_string(mode.getFps()) + " Hz";
}

// ---- Opening sensors ------------------------------------------------------------------

PerCamera<std::string> FindDeviceUris(const PerCamera<std::string>& given, const Rig& rig) {
  const std::vector<std::string> found = EnumerateDeviceUris();
  PerCamera<std::string> uris = given;
  bool need_serials = false;
  for (CameraRole role : kCameraRoles) {
    if (!rig.has(role)) continue;
    if (uris[role].empty()) uris[role] = rig.device(role).uri;
    if (uris[role].empty()) need_serials = true;
  }
  if (found.empty()) ThrowNoDevices(uris, rig);
  if (need_serials) MatchSerials(found, rig, &uris);
  CheckAllFound(found, uris, rig);
  return uris;
}

void OpenDevice(OpenNiSensor& sensor) {
  if (sensor.device.open(sensor.name.c_str()) != openni::STATUS_OK) {
    throw InputError("openni2: " + std::string(ToString(sensor.role)) + " sensor: cannot open \"" + sensor.name +
                     "\": " + ExtendedError());
  }
}

OniFileRecords OpenRecording(OpenNiSensor& sensor, const fs::path& file) {
  sensor.name = file.string();
  if (!fs::is_regular_file(file)) {
    throw InputError(file.string() + ": no such recording (expected the " + ToString(sensor.role) +
                     " sensor's .oni file)");
  }
  OniFileRecords records = ReadOniFile(file);
  if (sensor.device.open(file.c_str()) != openni::STATUS_OK || !sensor.device.isFile()) {
    throw InputError(file.string() + ": cannot play back (expected an OpenNI2 .oni recording): " + ExtendedError());
  }
  openni::PlaybackControl* control = sensor.device.getPlaybackControl();
  control->setSpeed(-1);  // manual: one frame per read, none dropped
  control->setRepeatEnabled(false);
  return records;
}

std::optional<std::string> OpenStreams(OpenNiSensor& sensor, const PinholeCamera& camera) {
  const std::string who = std::string(ToString(sensor.role)) + " sensor (" + sensor.name + ")";
  for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) OpenStream(sensor, kind, camera, who);
  if (sensor.device.isFile()) return std::nullopt;  // a recording is registered as it was recorded
  std::optional<std::string> warning;
  if (sensor.device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
    sensor.device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
  } else {
    warning = "warning: " + who + " cannot register depth to color; depth and color pixels may not correspond";
  }
  sensor.device.setDepthColorSyncEnabled(true);  // a hint; not every driver offers it
  return warning;
}

void StartStreams(OpenNiSensor& sensor, const std::string& who) {
  for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
    if (sensor.streams[static_cast<int>(kind)].start() != openni::STATUS_OK) {
      throw InputError(who + ": cannot start the " + ToString(kind) + " stream: " + ExtendedError());
    }
  }
}

void CloseSensors(const std::vector<OpenNiSensor*>& sensors) {
  bool any_recording = false;
  for (OpenNiSensor* sensor : sensors) {
    for (openni::VideoStream& stream : sensor->streams) stream.stop();
    any_recording = any_recording || (sensor->device.isValid() && sensor->device.isFile());
  }
  // The player sleeps 10 ms between its looks at an all-stopped list.
  if (any_recording) std::this_thread::sleep_for(std::chrono::milliseconds(30));
  for (OpenNiSensor* sensor : sensors) {
    for (openni::VideoStream& stream : sensor->streams) stream.destroy();
    sensor->device.close();
  }
}

}  // namespace halfdr
