#pragma once

// What the evaluation scores against (docs/method.md#metrics): per frame, the true arm
// area, the center view without the arm and, where known, the true class of every center
// arm pixel. A TruthSource hands out the input triplets with their truth; the simulator
// (in-process, sim/truth/simulator_truth_source.h) and any dataset directory that carries
// truth images (dataset_truth.h) are truth sources.
//
// The truth images of a dataset frame, beside its CAMERA_color, CAMERA_depth and
// CAMERA_arm_mask (dataset.h):
//   armfree_center_color  the center view without the arm (required to score colors)
//   armfree_center_depth  its depth, 16-bit mm (optional; with it the classes can be
//                         recomputed by reprojection, reprojection.h)
//   truth_class           an OcclusionClass per center pixel (optional)
//   changed_center        255 where the scene is no longer what the past image shows
//                         (optional)

#include <cstdint>
#include <filesystem>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "halfdr/common/enum_names.h"
#include "halfdr/geometry/per_camera.h"
#include "halfdr/geometry/rig.h"
#include "halfdr/input/dataset.h"
#include "halfdr/input/frame_source.h"
#include "halfdr/robot/robot_model.h"

namespace halfdr {

// Whether the background point X_gt behind a center arm pixel is seen by the side cameras.
enum class OcclusionClass : std::uint8_t {
  kNotArm = 0,        // the pixel is not an arm pixel
  kLeftOnly = 1,      // class a
  kRightOnly = 2,     // class b
  kBoth = 3,
  kNeither = 4,       // class c
  kNoBackground = 5,  // no true background depth: nothing within the sensor's range, or unknown
};
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<OcclusionClass>, 6> kOcclusionClassNames{{
    {OcclusionClass::kNotArm, "not_arm"},
    {OcclusionClass::kLeftOnly, "a_left_only"},
    {OcclusionClass::kRightOnly, "b_right_only"},
    {OcclusionClass::kBoth, "both"},
    {OcclusionClass::kNeither, "c_neither"},
    {OcclusionClass::kNoBackground, "no_background"},
}};
const char* ToString(OcclusionClass c);

// The dataset names of the truth images above.
std::string ArmFreeImageName(CameraRole role, CameraImage image);  // "armfree_center_color"
inline constexpr const char* kTruthClassImage = "truth_class";
inline constexpr const char* kChangedImage = "changed_center";

struct TruthFrame {
  int index = 0;
  double t_s = 0;
  PerCamera<cv::Mat> arm_mask;  // the true arm area per camera (CV_8UC1); empty: none known
  cv::Mat arm_free_bgr;         // center, CV_8UC3
  cv::Mat arm_free_depth_mm;    // center, CV_16UC1; may be empty
  cv::Mat truth_class;          // center, CV_8UC1 OcclusionClass; empty when not known
  std::string classes_absent;   // why truth_class is empty, for the figures it rules out
  cv::Mat changed;              // center, CV_8UC1; empty while nothing has changed
  // center, CV_64FC1: when the true background last changed at each pixel (seconds, on the
  // clock of t_s; -inf: not since the past image). Set by Evaluate from the frames in
  // order (ChangeClock, evaluation.h); empty while nothing has changed.
  cv::Mat last_change_s;
  // center, CV_64FC1: when a sensor last saw the true background at each pixel: the center
  // where the arm is not, a side camera where the true class says it sees the background
  // (-inf: not since the first change). Set by ChangeClock with last_change_s.
  cv::Mat last_seen_s;
};

// The changed-region test (docs/method.md#changed-region) on one pixel of two exact views:
// the depth moved by more than max(10 mm, z_then / 100), or a color channel by more than 6
// levels.
inline bool BackgroundChanged(std::uint16_t z_then_mm, std::uint16_t z_now_mm, const cv::Vec3b& then,
                              const cv::Vec3b& now) {
  const int dz = static_cast<int>(z_now_mm) - static_cast<int>(z_then_mm);
  if ((dz < 0 ? -dz : dz) > (z_then_mm / 100 > 10 ? z_then_mm / 100 : 10)) return true;
  for (int k = 0; k < 3; ++k) {
    const int dc = static_cast<int>(now[k]) - static_cast<int>(then[k]);
    if ((dc < 0 ? -dc : dc) > 6) return true;
  }
  return false;
}

class TruthSource {
 public:
  virtual ~TruthSource() = default;
  virtual const Rig& rig() const = 0;
  virtual Eigen::Isometry3d X_WBase() const = 0;
  // The past view (FrameSource::PastView): color and depth, each empty when there is none.
  virtual RgbdView PastView() const = 0;
  virtual int num_frames() const = 0;
  // A name for people: the scene or the dataset.
  virtual std::string name() const = 0;
  // What else made the frames (sensor model, seed, ...), written into the eval JSON.
  virtual nlohmann::json Describe() const = 0;
  // Whether the background may change after the past image (a changed region may exist);
  // false only when it is known not to.
  virtual bool MayChange() const = 0;
  // The robot model the frames were made with, when the source holds it (the simulator's);
  // null otherwise.
  virtual const RobotModel* robot() const { return nullptr; }
  // The URDF of the robot the frames were recorded with, when the source names one (a
  // dataset's robot: section); empty otherwise.
  virtual std::filesystem::path robot_urdf() const { return {}; }
  // The next input frame and its truth; false at the end. Throws InputError naming the
  // file or the frame when the truth does not fit the frame.
  virtual bool Next(Triplet* triplet, TruthFrame* truth) = 0;
};

}  // namespace halfdr
