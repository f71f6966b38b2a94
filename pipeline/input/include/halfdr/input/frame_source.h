#pragma once

// Where frames come from: synchronized triplets of RGB-D views with the arm's joint angles
// and a timestamp. The pipeline runs the same on every source: a dataset directory
// (DatasetFrameSource), the simulator in-process (halfdr/sim/render/simulator_frame_source.h),
// live sensors.
//
// Images follow camera.h: color CV_8UC3 BGR, depth CV_16UC1 millimetres (0 = no return),
// arm_mask CV_8UC1 (255 = arm) when the source gives the arm area itself (data without a
// robot model, or a mask from another segmenter). A missing or failed camera has empty
// images.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "halfdr/input/dataset.h"
#include "halfdr/input/rgbd_view.h"
#include "halfdr/geometry/rig.h"
#include "halfdr/robot/robot_model.h"

namespace halfdr {

struct Triplet {
  int index = 0;
  std::int64_t timestamp_us = 0;
  Eigen::VectorXd q;              // radians, the robot's joint order
  PerCamera<RgbdView> views;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const Rig& rig() const = 0;
  // The robot's URDF; empty when the source gives arm masks instead.
  virtual std::filesystem::path urdf_path() const = 0;
  virtual Eigen::Isometry3d X_WBase() const { return Eigen::Isometry3d::Identity(); }
  // The past view: the center camera's color and depth before the arm came (no arm mask).
  // Its color is empty when the source has none, its depth when the source has color only
  // (datasets written before halfdr kept the past depth).
  virtual RgbdView PastView() const = 0;
  // The number of frames, or -1 when it is not known in advance (live input).
  virtual int num_frames() const { return -1; }
  // The next triplet; false at the end.
  virtual bool Next(Triplet* triplet) = 0;
};

// Frames of a dataset directory (dataset.h). With use_masks, each view's arm mask is read
// from the dataset's {camera}_arm_mask.png. Throws InputError for a directory that is not
// a dataset, and for missing or unreadable images when they are read.
class DatasetFrameSource final : public FrameSource {
 public:
  explicit DatasetFrameSource(const std::filesystem::path& dir, bool use_masks = false);

  const Rig& rig() const override { return reader_.rig(); }
  std::filesystem::path urdf_path() const override { return reader_.urdf_path(); }
  Eigen::Isometry3d X_WBase() const override { return reader_.info().X_WBase; }
  RgbdView PastView() const override;
  int num_frames() const override { return reader_.num_frames(); }
  bool Next(Triplet* triplet) override;
  const DatasetReader& reader() const { return reader_; }

 private:
  DatasetReader reader_;
  bool use_masks_;
  int next_ = 0;
};

// The robot model a source's frames are posed with, loaded from its URDF (urdf_path); none
// (nullptr) with use_masks, when the frames' arm masks stand in for it. Throws InputError
// naming `source` when it has no robot and no masks are asked for; `command` is what the
// message tells the user to do with --use-masks ("run", "evaluate").
std::unique_ptr<RobotModel> LoadSourceRobot(const std::filesystem::path& urdf_path, bool use_masks,
                                            const std::string& source, const std::string& command);

}  // namespace halfdr
