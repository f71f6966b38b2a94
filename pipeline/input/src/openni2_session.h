#pragma once

// The OpenNI2 session and the opening of sensors through it, shared by the frame source
// (openni2_source.cpp) and the recorder (openni2_recorder.cpp). Private to the pipeline:
// OpenNI.h stays out of the public headers. Compiled only with HALFDR_WITH_OPENNI2.
//
// Every failure is an InputError that names the sensor (its role and URI, or its file) and
// ends with OpenNI2's own explanation where it gives one (ExtendedError).

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <OpenNI.h>

#include "halfdr/geometry/rig.h"
#include "halfdr/input/oni_file.h"

namespace halfdr {

// The frame rate halfdr asks of every stream (docs/live.md).
inline constexpr int kSensorFps = 30;

// OpenNI2 initialized once per process and shut down with the last holder. Its
// initialize() may change the working directory while it loads drivers; it is put back.
// Throws InputError when OpenNI2 cannot be initialized.
class OpenNiSession {
 public:
  static std::shared_ptr<OpenNiSession> Get();
  ~OpenNiSession();
  OpenNiSession(const OpenNiSession&) = delete;
  OpenNiSession& operator=(const OpenNiSession&) = delete;

 private:
  OpenNiSession();
};

// OpenNI2's explanation of the last failure, trimmed; "no details from OpenNI2" without one.
std::string ExtendedError();

// "640x480 depth 1 mm at 30 Hz".
std::string ModeName(const openni::VideoMode& mode);

// One sensor opened through OpenNI2: a live device or a .oni recording, and its depth and
// color streams.
struct OpenNiSensor {
  CameraRole role = CameraRole::kCenter;
  std::string name;  // the URI or file, for messages
  openni::Device device;
  std::array<openni::VideoStream, 2> streams;  // by StreamKind
};

// The URIs of the rig's live sensors (three, or two for a one-sided rig; a camera the rig
// lacks keeps an empty URI): `given` (all or none), else each rig camera's `uri`, else the
// enumerated device whose serial number is the rig camera's `serial`.
// Throws InputError when no device is found (saying what was tried), when a sensor has no
// URI or serial, when no device has the serial, or when a URI names no device found.
PerCamera<std::string> FindDeviceUris(const PerCamera<std::string>& given, const Rig& rig);

// Opens the live device at sensor->name.
void OpenDevice(OpenNiSensor& sensor);

// Opens the recording `file` for playback at manual speed (one frame per read, none
// dropped), without repeating; sets sensor->name to the file. Its record headers are read
// first (oni_file.h) and returned: a damaged file is refused with the offset and what is
// wrong before OpenNI2's player opens it.
OniFileRecords OpenRecording(OpenNiSensor& sensor, const std::filesystem::path& file);

// Creates the sensor's depth (1 mm) and color (RGB888) streams at the rig camera's size
// and 30 Hz, unmirrored, with depth registered to color on a live device. A recording
// must have been recorded in those modes. Returns a warning when the device cannot
// register depth to color.
std::optional<std::string> OpenStreams(OpenNiSensor& sensor, const PinholeCamera& camera);

// Starts the depth and the color stream; a failure is reported as "WHO: cannot start ...".
void StartStreams(OpenNiSensor& sensor, const std::string& who);

// Stops and destroys the streams and closes the devices. OpenNI2's file player walks its
// list of streams without a lock while it idles, and spins through that list once a
// recording has ended; destroying a stream then can crash the player thread. So every
// stream of every sensor is stopped first (an idle player then looks at its list once per
// 10 ms), the players are given time to reach that idle wait, and only then are the
// streams destroyed.
void CloseSensors(const std::vector<OpenNiSensor*>& sensors);

}  // namespace halfdr
