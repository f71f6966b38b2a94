#include "sim_feed.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>

namespace halfdr::sim::openni2_driver {

bool Feed::Load(Config config, const PerCamera<std::string>& uris, const DeviceEvent& connected,
                DeviceEvent disconnected) {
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
    std::snprintf(info.uri, sizeof info.uri, "%s", uris[role].c_str());
    std::snprintf(info.vendor, sizeof info.vendor, "halfdr");
    std::snprintf(info.name, sizeof info.name, "simulated Xtion (%s)", ToString(role));
    if (config_.present[role]) connected(&info);
  }
  return true;
}

Feed::~Feed() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  for (SimDevice* d : devices_) delete d;
}

bool Feed::Offers(const char* uri) const {
  for (CameraRole role : kCameraRoles) {
    if (std::strcmp(uri, infos_[role].uri) == 0 && config_.present[role]) return true;
  }
  return false;
}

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

void Feed::AddStream(SimStream* stream) {
  std::lock_guard<std::mutex> lock(mutex_);
  streams_.push_back(stream);
  if (!thread_.joinable()) {
    first_stream_ = SteadyClock::now();
    thread_ = std::thread([this] { Serve(); });
  }
}

void Feed::RemoveStream(SimStream* stream) {
  std::lock_guard<std::mutex> lock(mutex_);
  streams_.erase(std::remove(streams_.begin(), streams_.end(), stream), streams_.end());
}

void Feed::Serve() {
  WaitForStreams();
  const auto period = std::chrono::duration<double>(1.0 / config_.fps);
  const auto t0 = SteadyClock::now();
  SimulatedFrame frame;
  for (int f = config_.begin; f < config_.end; ++f) {
    if (StopsBefore(t0 + std::chrono::duration_cast<SteadyClock::duration>(period * (f - config_.begin)))) return;
    if (config_.unplug_role && f == config_.unplug_frame) Unplug(*config_.unplug_role);
    if (!Produce(f, &frame)) break;
    Send(frame);
  }
  // The cable is pulled a moment after the last frame, center first: a reader has
  // the last frames, and the input ends rather than dropping to one side.
  if (StopsBefore(SteadyClock::now() + std::chrono::milliseconds(300))) return;
  for (CameraRole role : {CameraRole::kCenter, CameraRole::kLeft, CameraRole::kRight}) Unplug(role);
}

void Feed::WaitForStreams() {
  int wanted = 0;
  for (bool p : config_.present) wanted += p ? 2 : 0;
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_until(lock, first_stream_ + std::chrono::seconds(1), [&] {
    return stopping_ ||
           std::count_if(streams_.begin(), streams_.end(), [](const SimStream* s) { return s->started(); }) >= wanted;
  });
}

bool Feed::StopsBefore(SteadyClock::time_point until) {
  std::unique_lock<std::mutex> lock(mutex_);
  return wake_.wait_until(lock, until, [&] { return stopping_; });
}

bool Feed::Produce(int f, SimulatedFrame* frame) {
  try {
    if (simulator_) {
      simulator_->Render(f, frame);
      return true;
    }
    const FrameRecord& record = dataset_->record(f);
    frame->index = record.index;
    frame->timestamp_us = record.timestamp_us;
    for (CameraRole role : kCameraRoles) {
      if (!config_.present[role]) continue;
      frame->views[role].color_bgr = dataset_->ReadImage(f, std::string(ToString(role)) + "_color");
      frame->views[role].depth_mm = dataset_->ReadImage(f, std::string(ToString(role)) + "_depth");
    }
    return true;
  } catch (const std::exception& e) {
    Complain(std::string("frame ") + std::to_string(f) + ": " + e.what());
    return false;
  }
}

void Feed::Send(const SimulatedFrame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (SimStream* stream : streams_) {
    const CameraRole role = stream->role();
    if (!stream->started() || gone_[role]) continue;
    stream->Send(frame.views[role], frame.index,
                 static_cast<std::uint64_t>(std::max<std::int64_t>(0, frame.timestamp_us + config_.clock_offset_us[role])));
  }
}

void Feed::Unplug(CameraRole role) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (gone_[role] || !config_.present[role]) return;
    gone_[role] = true;
  }
  disconnected_(&infos_[role]);
}

}  // namespace halfdr::sim::openni2_driver
