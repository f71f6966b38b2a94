#include "halfdr/input/frame_source.h"

#include "halfdr/common/error.h"

namespace halfdr {

DatasetFrameSource::DatasetFrameSource(const std::filesystem::path& dir, bool use_masks)
    : reader_(dir), use_masks_(use_masks) {}

RgbdView DatasetFrameSource::PastView() const {
  return reader_.has_past_image() ? reader_.ReadPastView() : RgbdView{};
}

bool DatasetFrameSource::Next(Triplet* triplet) {
  HALFDR_CHECK(triplet != nullptr);
  if (next_ >= reader_.num_frames()) return false;
  const FrameRecord& record = reader_.record(next_);
  triplet->index = record.index;
  triplet->timestamp_us = record.timestamp_us;
  triplet->q = record.q;
  for (CameraRole role : kCameraRoles) {
    RgbdView& view = triplet->views[role];
    if (!reader_.rig().has(role)) {  // a one-sided dataset
      view = RgbdView{};
      continue;
    }
    view.color_bgr = reader_.ReadImage(next_, DatasetImageName(role, CameraImage::kColor));
    view.depth_mm = reader_.ReadImage(next_, DatasetImageName(role, CameraImage::kDepth));
    view.arm_mask = use_masks_ ? reader_.ReadImage(next_, DatasetImageName(role, CameraImage::kArmMask)) : cv::Mat();
  }
  ++next_;
  return true;
}

}  // namespace halfdr
