#pragma once

// The half-DR pipeline, per frame (docs/method.md#per-frame-pipeline): the arm area in the
// three cameras, the hidden area from the side cameras, the past image where neither sees
// the background, and the translucent arm blended over it (eq. 7):
//   I_out = alpha I_arm + (1 - alpha) I_cover inside the arm area, the center image outside.
// alpha = 0 shows only the background, 1 only the arm.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "halfdr/robot/arm_area.h"
#include "halfdr/input/frame_source.h"
#include "halfdr/method/background_memory.h"
#include "halfdr/method/color_transfer.h"
#include "halfdr/method/hidden_area.h"
#include "halfdr/method/visibility.h"
#include "halfdr/geometry/rectification.h"
#include "halfdr/geometry/rig.h"
#include "halfdr/robot/robot_model.h"

namespace halfdr {

struct HalfDrParams {
  HiddenAreaParams hidden;
  // Side matches behind the remembered surface, kept only where a sensor sees it gone
  // (visibility.h).
  VisibilityParams visibility;
  double alpha = 0.5;
  int margin_px = 0;  // arm masks grown by this much for calibration error
  // Where a camera's measured depth shows a surface nearer than the arm model by more than
  // this, something stands in front of the arm: the pixel is not arm (0: off).
  double foreground_margin_mm = 50.0;
  // What fills the pixels no side camera sees (background_memory.h); off: the past image.
  BackgroundMemoryParams memory;
  // Side colors mapped to the center's (color_transfer.h); off: as the side sensor saw them.
  ColorTransferParams colors;
};

struct StageTimes {
  double arm_area_ms = 0;
  double hidden_area_ms = 0;
  double fill_blend_ms = 0;
  double class_image_ms = 0;
  double memory_ms = 0;  // the background memory's update
  double color_ms = 0;   // the side colors' fit and map
  double total_ms() const {
    return arm_area_ms + hidden_area_ms + fill_blend_ms + class_image_ms + memory_ms + color_ms;
  }
  // Sums each stage's time (over frames).
  StageTimes& operator+=(const StageTimes& o) {
    arm_area_ms += o.arm_area_ms;
    hidden_area_ms += o.hidden_area_ms;
    fill_blend_ms += o.fill_blend_ms;
    class_image_ms += o.class_image_ms;
    memory_ms += o.memory_ms;
    color_ms += o.color_ms;
    return *this;
  }
};

struct HalfDrResult {
  cv::Mat half_dr_bgr;  // CV_8UC3, the output image
  cv::Mat cover_bgr;    // CV_8UC3, the recovered background inside the arm area, 0 outside
  cv::Mat class_map;    // CV_8UC1, CoverClass per pixel
  cv::Mat class_bgr;    // CV_8UC3, the class map in the paper's colors over the dimmed image
  HiddenArea hidden;    // source camera, match column and recovered depth per pixel
  // CV_32FC1, per center pixel, the age in seconds of what covers it: 0 where a side
  // camera recovered it this frame, the memory's age where it was filled (infinite for the
  // past image's own pixels), -1 outside the arm area and where nothing was known
  // (inpainted).
  cv::Mat age_s;
  PerCamera<ArmArea> arm;
  StageTimes times;
  std::vector<std::string> notes;  // what the frame lacked (a camera, the past image)
  // Per camera, the arm-model pixels kept as foreground in front of the arm (in the
  // center's class map: CoverClass::kForeground).
  PerCamera<int> foreground_px{};
  // The side matches rejected as behind the remembered surface (visibility.h); in the
  // class map they are the memory's fill (CoverClass::kPast).
  int rejected_behind_px = 0;
};

class HalfDrPipeline {
 public:
  // robot may be null when every frame brings its arm masks. A rig that is not
  // parallel-view, or has lens distortion, is served rectified (rectification.h); how,
  // lands in notes(). Throws InputError when an arm area is needed and no rasterizer can
  // be made, or when no rectification can serve the rig.
  HalfDrPipeline(const Rig& rig, const RobotModel* robot, const Eigen::Isometry3d& X_WBase, HalfDrParams params);
  ~HalfDrPipeline();

  const std::vector<std::string>& warnings() const { return warnings_; }
  const RigRectification& rectification() const { return rectification_; }
  const HalfDrParams& params() const { return params_; }
  // Changes the arm's opacity between frames (a live view's keys); clamped to [0, 1].
  // Throws InputError for an alpha outside the parameter table's range (params.h).
  void set_alpha(double alpha);
  // The hidden-area mode of the frames to come (halfdr serve's control).
  void set_mode(HiddenAreaMode mode) { params_.hidden.mode = mode; }

  // Throws InputError when the frame does not fit the rig or the robot (image sizes and
  // types, joint angles) or the center view is missing. Frames come in time order: the
  // background memory starts from the past view (its color, and its depth when it has one;
  // either may be empty) on the first frame, and again when a frame's timestamp is earlier
  // than the last one's (a new sequence).
  void Process(const Triplet& frame, const RgbdView& past, HalfDrResult* result);
  const BackgroundMemory& memory() const { return memory_; }
  const ColorTransfer& colors() const { return colors_; }

 private:
  // Rejects the side matches behind what the memory holds (with the memory off, behind the
  // past view's depth).
  // The steps of Process, in its order.
  // Throws InputError naming every view (and the past view) that does not fit the rig.
  void CheckFrame(const Triplet& frame, const RgbdView& past) const;
  // result->arm and foreground_px: the given masks, or the robot model rasterized.
  void FindArmAreas(const Triplet& frame, HalfDrResult* result);
  // result->hidden from the side cameras (and notes for a missing or empty one).
  void SearchHiddenArea(const Triplet& frame, HalfDrResult* result);
  // The side cameras' colors mapped to the center's, in result->hidden (when enabled).
  void MatchColors(const Triplet& frame, HalfDrResult* result);
  // The deficient pixels filled from the memory or the past image, the blend, the class
  // map and the ages.
  void FillAndBlendCover(const RgbdView& center, const cv::Mat& past_bgr, double t_s, HalfDrResult* result);
  // result->class_bgr: the class map's colors over the center image, darkened.
  void DrawClassImage(const cv::Mat& center_bgr, HalfDrResult* result) const;
  void RejectBehindMemory(const Triplet& frame, const cv::Mat& past_depth_mm, HalfDrResult* result);

  Rig rig_;
  cv::Mat center_rays_;  // the center camera's ImageRays(), for the visibility test
  cv::Mat near_change_;  // where the memory saw a change near the arm's box (a buffer)
  cv::Mat remembered_depth_mm_;  // the memory's depth in the arm's box (a buffer)
  cv::Mat seen_gone_;  // where a side camera saw the remembered surface gone (a buffer)
  const RobotModel* robot_;
  Eigen::Isometry3d X_WBase_;
  HalfDrParams params_;
  std::unique_ptr<ArmRasterizer> rasterizer_;
  std::vector<std::string> warnings_;
  std::array<double, 2> side_baselines_m_{};  // left, right: along the center's rows
  RigRectification rectification_;             // how the rig is served
  BackgroundMemory memory_;
  ColorTransfer colors_;
  cv::Mat memory_bgr_;    // the memory's image of the frame, inside the arm's box
  cv::Mat memory_known_;  // where it holds something

  // The age map, and the fills older than the memory's limit marked stale; returns how
  // many filled pixels were not known (inpainted).
  int MarkAges(const cv::Mat& arm_mask, bool no_past, double t_s, HalfDrResult* result) const;
};

// Takes out of the arm area the pixels where the camera's measured depth is nearer than
// the nearest arm depth within two pixels by more than margin_mm (something stands in
// front of the arm; the neighbourhood absorbs a sensor's lateral jitter), and marks them
// in area->foreground; returns how many. Does nothing without depth or arm depth, or with
// a margin of 0.
int KeepForeground(const cv::Mat& depth_mm, double margin_mm, ArmArea* area);

// The cover image completed from the past image (or the memory's image) and blended
// (eq. 7) with the center image. Deficient pixels the past image does not know (`known`
// 0; empty: it knows every pixel), or all of them without a past image, are inpainted.
void FillAndBlend(const cv::Mat& center_bgr, const cv::Mat& arm_mask, const cv::Mat& past_bgr, double alpha,
                  HiddenArea* hidden, cv::Mat* half_dr_bgr, const cv::Mat& known = cv::Mat());

}  // namespace halfdr
