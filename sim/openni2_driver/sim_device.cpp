#include "sim_device.h"

#include <cmath>
#include <cstring>
#include <string>

#include <opencv2/imgproc.hpp>

#include "halfdr/sim/render/simulator.h"
#include "sim_config.h"
#include "sim_feed.h"

namespace halfdr::sim::openni2_driver {

namespace {

// Copies `value` out to OpenNI2, which must have asked for exactly its size.
template <typename T>
OniStatus Put(const T& value, void* data, int* size) {
  if (*size != static_cast<int>(sizeof(T))) return ONI_STATUS_BAD_PARAMETER;
  std::memcpy(data, &value, sizeof(T));
  return ONI_STATUS_OK;
}

// The value OpenNI2 sets, which must be exactly the size of T.
template <typename T>
bool Take(const void* data, int size, T* value) {
  if (size != static_cast<int>(sizeof(T))) return false;
  std::memcpy(value, data, sizeof(T));
  return true;
}

}  // namespace

OniVideoMode StreamMode(OniSensorType type, const PinholeCamera& camera) {
  OniVideoMode mode{};
  mode.pixelFormat = type == ONI_SENSOR_DEPTH ? ONI_PIXEL_FORMAT_DEPTH_1_MM : ONI_PIXEL_FORMAT_RGB888;
  mode.resolutionX = camera.width();
  mode.resolutionY = camera.height();
  mode.fps = kFps;
  return mode;
}

// ---- SimStream ------------------------------------------------------------------------

OniBool SimStream::isPropertySupported(int id) {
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

OniStatus SimStream::getProperty(int id, void* data, int* size) {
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

OniStatus SimStream::setProperty(int id, const void* data, int size) {
  switch (id) {
    case ONI_STREAM_PROPERTY_VIDEO_MODE: {
      OniVideoMode asked;
      if (!Take(data, size, &asked)) return ONI_STATUS_BAD_PARAMETER;
      const OniVideoMode mode = Mode();
      const bool same = asked.pixelFormat == mode.pixelFormat && asked.resolutionX == mode.resolutionX &&
                        asked.resolutionY == mode.resolutionY && asked.fps == mode.fps;
      return same ? ONI_STATUS_OK : ONI_STATUS_NOT_SUPPORTED;
    }
    case ONI_STREAM_PROPERTY_MIRRORING: {
      OniBool on;
      if (!Take(data, size, &on)) return ONI_STATUS_BAD_PARAMETER;
      return on ? ONI_STATUS_NOT_SUPPORTED : ONI_STATUS_OK;
    }
    case ONI_STREAM_PROPERTY_CROPPING: {
      OniCropping cropping;
      if (!Take(data, size, &cropping)) return ONI_STATUS_BAD_PARAMETER;
      return cropping.enabled ? ONI_STATUS_NOT_SUPPORTED : ONI_STATUS_OK;
    }
    default:
      return ONI_STATUS_NOT_SUPPORTED;
  }
}

void SimStream::Send(const View& view, int frame_index, std::uint64_t timestamp_us) {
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

// ---- SimDevice ------------------------------------------------------------------------

SimDevice::SimDevice(Feed& feed, CameraRole role, const PinholeCamera& camera)
    : feed_(feed), role_(role), camera_(camera) {
  const OniSensorType types[2] = {ONI_SENSOR_DEPTH, ONI_SENSOR_COLOR};
  for (int k = 0; k < 2; ++k) {
    modes_[k] = StreamMode(types[k], camera);
    sensors_[k].sensorType = types[k];
    sensors_[k].numSupportedVideoModes = 1;
    sensors_[k].pSupportedVideoModes = &modes_[k];
  }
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

OniStatus SimDevice::getProperty(int id, void* data, int* size) {
  if (id == ONI_DEVICE_PROPERTY_SERIAL_NUMBER) {
    const std::string serial = std::string("halfdr-sim-") + ToString(role_);
    if (*size < static_cast<int>(serial.size() + 1)) return ONI_STATUS_BAD_PARAMETER;
    std::memcpy(data, serial.c_str(), serial.size() + 1);
    *size = static_cast<int>(serial.size() + 1);
    return ONI_STATUS_OK;
  }
  if (id == ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION) return Put(registration_, data, size);
  return ONI_STATUS_NOT_SUPPORTED;
}

OniStatus SimDevice::setProperty(int id, const void* data, int size) {
  if (id != ONI_DEVICE_PROPERTY_IMAGE_REGISTRATION) return ONI_STATUS_NOT_SUPPORTED;
  // The simulator renders depth and color from one optical center: registered either way.
  return Take(data, size, &registration_) ? ONI_STATUS_OK : ONI_STATUS_BAD_PARAMETER;
}

}  // namespace halfdr::sim::openni2_driver
