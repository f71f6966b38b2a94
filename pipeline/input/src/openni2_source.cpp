// The OpenNI2 frame source (openni2_source.h): the reader of live sensors and the player
// of .oni recordings; the session and the opening of devices and streams are in
// openni2_session.h. Compiled only with HALFDR_WITH_OPENNI2.

#include "halfdr/input/openni2_source.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/input/triplet_assembler.h"
#include "oni_clock.h"
#include "openni2_session.h"

namespace halfdr {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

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

struct Sensor : OpenNiSensor {
  OniClock clock;                    // playback: from the clock file
  OniFileRecords records;            // playback: the file's record headers
  std::array<int, 2> frames_total{}; // playback: from the records
  std::array<int, 2> frames_read{};
  std::array<bool, 2> timestamps_differ_noted{};
  int depth_min_mm = 0;  // playback: the non-zero depth of the frames decoded; 0 before any
  int depth_max_mm = 0;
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
      // A camera a one-sided rig lacks has no sensor: its views stay empty from the start.
      if (options_.rig.has(role)) {
        present_.push_back(sensor.get());
      } else {
        assembler_.SetActive(role, false);
      }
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
    CloseSensors(std::vector<OpenNiSensor*>(present_.begin(), present_.end()));
  }

  const Rig& rig() const override { return options_.rig; }
  fs::path urdf_path() const override { return options_.urdf; }
  Eigen::Isometry3d X_WBase() const override { return options_.X_WBase; }
  RgbdView PastView() const override { return options_.past; }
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
    std::string text = options_.input == OpenNi2Options::Input::kFiles ? RecordingsReport() : "";
    text += std::to_string(assembler_.stats().triplets) + " triplets within " +
                       FormatNumber(static_cast<double>(options_.max_skew_us) / 1000.0) + " ms\n" +
                       assembler_.stats().ToString();
    if (left_by_stop_ > 0) {
      text += std::to_string(left_by_stop_) + " triplets in the queue not handed out: the stop came first\n";
    }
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
    std::optional<AssembledTriplet> next = WaitForTriplet();
    if (!next) return false;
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

  // Per recording and stream, one line: its frames as its records give them and the frames
  // missing in the recording (oni_file.h), at the rate the recording gives, else 30 Hz.
  std::string RecordingsReport() const {
    std::string text;
    for (const Sensor* sensor : present_) {
      for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
        const OniStreamRecords& stream = sensor->records.streams[static_cast<std::size_t>(kind)];
        const double fps = stream.fps > 0 ? stream.fps : kSensorFps;
        text += std::string(ToString(sensor->role)) + " " + ToString(kind) + " (" + sensor->name + ", ONI " +
                sensor->records.version + "): " + DescribeFrames(stream, fps);
        if (kind == StreamKind::kDepth && sensor->depth_max_mm > 0) {
          text += "; decoded, non-zero depth " + std::to_string(sensor->depth_min_mm) + " to " +
                  std::to_string(sensor->depth_max_mm) + " mm";
        }
        text += "\n";
      }
    }
    return text;
  }

  // The next triplet for the consumer; none once the input has ended or a stop was asked
  // for. Rethrows what the reader failed with. Playback reads the files here, in the
  // consumer's thread.
  std::optional<AssembledTriplet> WaitForTriplet() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
      // A stop ends the input now: what waits in the queue is not handed out, so that the
      // consumer stops after the frame it is working on.
      if (stop_.load()) {
        left_by_stop_ += static_cast<std::int64_t>(waiting_.size());
        waiting_.clear();
        return std::nullopt;
      }
      if (!waiting_.empty()) {
        AssembledTriplet next = std::move(waiting_.front());
        waiting_.pop_front();
        return next;
      }
      if (ended_ || stop_.load()) return std::nullopt;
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

  void OpenSensorStreams(Sensor& sensor) {
    if (const std::optional<std::string> warning = OpenStreams(sensor, options_.rig.camera(sensor.role))) {
      Message(*warning);
    }
  }

  // Hands one frame to the assembler and what it completes to the consumer.
  void Push(StreamFrame frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    assembler_.Push(std::move(frame));
    CollectTriplets(/*flush=*/false);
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

  // ---- Live devices -------------------------------------------------------------------

  void OpenDevices() {
    const PerCamera<std::string> uris = FindDeviceUris(options_.uris, options_.rig);
    openni::OpenNI::addDeviceDisconnectedListener(this);
    for (Sensor* sensor : present_) {
      sensor->name = uris[sensor->role];
      OpenDevice(*sensor);
      OpenSensorStreams(*sensor);
    }
    for (Sensor* sensor : present_) {
      StartStreams(*sensor, "openni2: " + std::string(ToString(sensor->role)) + " sensor (" + sensor->name + ")");
    }
    threads_.emplace_back([this] { ReadDevices(); });
  }

  void onDeviceDisconnected(const openni::DeviceInfo* info) override {
    for (Sensor* sensor : present_) {
      if (sensor->name == info->getUri()) sensor->gone.store(true);
    }
    changed_.notify_all();
  }

  // Takes a sensor that has gone out of the triplets, once, and says so. Returns false
  // when it is the center sensor: the input then ends.
  bool LetGo(const Sensor& sensor) {
    bool other_side_there = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!assembler_.active(sensor.role)) return true;
      assembler_.SetActive(sensor.role, false);
      other_side_there = sensor.role != CameraRole::kCenter && assembler_.active(Opposite(sensor.role));
    }
    if (sensor.role == CameraRole::kCenter) {
      Message("the center sensor (" + sensor.name + ") disconnected; the input ends");
      std::lock_guard<std::mutex> lock(mutex_);
      CollectTriplets(/*flush=*/true);
      ended_ = true;
      changed_.notify_all();
      return false;
    }
    Message(std::string("the ") + ToString(sensor.role) + " sensor (" + sensor.name + ") disconnected; " +
            (other_side_there ? std::string("going on with the center and ") + ToString(Opposite(sensor.role)) +
                                    " sensors (one-side mode)"
                              : std::string("going on with the center sensor alone (no side sensor left)")));
    return true;
  }

  // The streams of the sensors still there, with their StreamIds; false once the center
  // sensor has gone.
  bool LiveStreams(std::vector<openni::VideoStream*>* streams, std::vector<int>* ids) {
    // The center first: once it has gone the input ends, whatever else has gone too.
    for (CameraRole role : {CameraRole::kCenter, CameraRole::kLeft, CameraRole::kRight}) {
      if (!options_.rig.has(role)) continue;
      Sensor& sensor = *sensors_[role];
      if (sensor.gone.load()) {
        if (!LetGo(sensor)) return false;
        continue;
      }
      for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
        streams->push_back(&sensor.streams[static_cast<int>(kind)]);
        ids->push_back(StreamId(sensor.role, kind));
      }
    }
    return true;
  }

  // The reader thread of live devices: every frame of every stream, into the assembler.
  void ReadDevices() {
    try {
      Clock::time_point last_frame = Clock::now();
      while (!stop_.load()) {
        std::vector<openni::VideoStream*> streams;
        std::vector<int> ids;
        if (!LiveStreams(&streams, &ids)) return;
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
        Push({id, static_cast<std::int64_t>(frame.getTimestamp()), frame.getFrameIndex(), ToImage(frame, kind)});
      }
    } catch (...) {
      Fail(std::current_exception());
    }
  }

  // ---- Playback -----------------------------------------------------------------------

  void OpenFiles() {
    bool any_without_clock = false;
    for (Sensor* sensor : present_) {
      const fs::path file = options_.files[sensor->role];
      sensor->records = OpenRecording(*sensor, file);
      OpenSensorStreams(*sensor);
      // The frames the records hold; a player that hands out fewer ends early (EndCutShort).
      for (int k = 0; k < 2; ++k) sensor->frames_total[k] = static_cast<int>(sensor->records.streams[k].frames.size());
      if (const auto clock = ReadOniClock(file)) {
        sensor->clock = *clock;
      } else {
        any_without_clock = true;
      }
    }
    if (any_without_clock) {
      Message("note: not every recording has its clock file (" + OniClockPath("NAME.oni").string() +
              "); those without one keep the timestamps and frame numbers their records hold");
    }
    for (Sensor* sensor : present_) StartStreams(*sensor, sensor->name);
  }

  // Playback reads in the consumer's thread. In manual mode the player hands out one more
  // frame, to whichever stream it belongs, each time waitForAnyStream finds no frame
  // ready, and a frame handed to a stream nobody reads would be overwritten by the next.
  // So each read waits on both streams of a recording and takes the one that is ready:
  // never more than one frame is out, and none is lost. The recordings are read in turn.
  // Returns false when every recording has been read to the end.
  bool ReadNextFileFrame() {
    for (std::size_t tries = 0; tries < present_.size(); ++tries) {
      Sensor& sensor = *present_[next_file_];
      next_file_ = (next_file_ + 1) % present_.size();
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
        EndCutShort(sensor, kinds);
        return true;
      }
      ReadFileFrame(sensor, static_cast<StreamKind>(kinds[static_cast<std::size_t>(ready)]));
      return true;
    }
    return false;
  }

  // Fewer frames than the header says (a recording cut short): takes what is there.
  void EndCutShort(Sensor& sensor, const std::vector<int>& kinds) {
    for (int k : kinds) {
      Message("note: " + sensor.name + ": " + ToString(static_cast<StreamKind>(k)) + " ends after " +
              std::to_string(sensor.frames_read[k]) + " of the " + std::to_string(sensor.frames_total[k]) +
              " frames its header counts");
      sensor.frames_total[k] = sensor.frames_read[k];
    }
  }

  // Reads the frame that is ready on one stream of a recording, with the sensor's clock
  // and frame number put back: from the clock file, else the frame number its record holds
  // (OpenNI2's player numbers the frames it plays 1..N). The player's timestamp is checked
  // against the record's, which says whether the n-th frame played is the n-th recorded.
  void ReadFileFrame(Sensor& sensor, StreamKind kind) {
    const int k = static_cast<int>(kind);
    openni::VideoFrameRef frame;
    if (sensor.streams[k].readFrame(&frame) != openni::STATUS_OK) {
      throw InputError(sensor.name + ": cannot read " + ToString(kind) + " frame " +
                       std::to_string(sensor.frames_read[k] + 1) + ": " + ExtendedError());
    }
    ++sensor.frames_read[k];
    const auto n = static_cast<std::size_t>(sensor.frames_read[k] - 1);
    const std::vector<OniFrameRecord>& recorded = sensor.records.streams[k].frames;
    const auto played_us = static_cast<std::int64_t>(frame.getTimestamp());
    int index = frame.getFrameIndex();
    if (n < recorded.size()) {
      index = static_cast<int>(recorded[n].frame_number);
      if (recorded[n].timestamp_us != played_us && !std::exchange(sensor.timestamps_differ_noted[k], true)) {
        Message("note: " + sensor.name + ": " + ToString(kind) + " frame " + std::to_string(n + 1) + " plays at " +
                std::to_string(played_us) + " us, its record says " + std::to_string(recorded[n].timestamp_us) +
                " us; the player's timestamps are used");
      }
    }
    const std::vector<int>& indices = sensor.clock.frame_indices[k];
    if (n < indices.size()) index = indices[n];
    cv::Mat image = ToImage(frame, kind);
    if (kind == StreamKind::kDepth) NoteDepthRange(sensor, image);
    Push({StreamId(sensor.role, kind), played_us + sensor.clock.first_timestamp_us[k], index, std::move(image)});
  }

  // Widens the recording's range of non-zero depth by a decoded frame's, for Report().
  void NoteDepthRange(Sensor& sensor, const cv::Mat& depth_mm) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(depth_mm, &lo, &hi, nullptr, nullptr, depth_mm > 0);
    if (hi <= 0) return;  // no returns in this frame
    std::lock_guard<std::mutex> lock(mutex_);  // Report() reads them
    const bool first = sensor.depth_max_mm == 0;
    sensor.depth_min_mm = first ? static_cast<int>(lo) : std::min(sensor.depth_min_mm, static_cast<int>(lo));
    sensor.depth_max_mm = std::max(sensor.depth_max_mm, static_cast<int>(hi));
  }

  OpenNi2Options options_;
  std::unique_ptr<JointStateSource> joints_;
  std::shared_ptr<OpenNiSession> session_;
  PerCamera<std::unique_ptr<Sensor>> sensors_;
  std::vector<Sensor*> present_;  // the rig's cameras' sensors, left to right
  std::vector<std::thread> threads_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  TripletAssembler assembler_;
  std::deque<AssembledTriplet> waiting_;
  std::int64_t dropped_waiting_ = 0;
  std::int64_t left_by_stop_ = 0;
  std::vector<std::string> messages_;
  std::exception_ptr error_;
  bool ended_ = false;
  std::size_t next_file_ = 0;
  std::atomic<bool> stop_{false};
};

}  // namespace

std::unique_ptr<LiveFrameSource> OpenOpenNi2Source(const OpenNi2Options& options,
                                                   std::unique_ptr<JointStateSource> joints) {
  return std::make_unique<OpenNi2Source>(options, std::move(joints));
}

bool OpenNi2Available() { return true; }

}  // namespace halfdr
