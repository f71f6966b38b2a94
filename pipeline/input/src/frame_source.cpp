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

std::unique_ptr<RobotModel> LoadSourceRobot(const std::filesystem::path& urdf_path, bool use_masks,
                                            const std::string& source, const std::string& command) {
  if (use_masks) return nullptr;
  if (urdf_path.empty()) {
    throw InputError(source + ": the dataset has no robot (no robot: section in dataset.yaml); " + command +
                     " it with --use-masks, on its CAMERA_arm_mask images");
  }
  return std::make_unique<RobotModel>(RobotModel::Load(urdf_path));
}

}  // namespace halfdr
