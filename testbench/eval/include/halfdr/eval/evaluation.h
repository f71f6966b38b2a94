#pragma once

// The evaluation loop (docs/method.md#metrics): the pipeline in one or more modes over a
// truth source's frames, each frame scored against its truth and the baselines, the
// scores accumulated per mode. What `halfdr eval` and `halfdr sweep` run.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "halfdr/eval/baselines.h"
#include "halfdr/eval/metrics.h"
#include "halfdr/eval/truth.h"
#include "halfdr/method/half_dr.h"
#include "halfdr/robot/robot_model.h"

namespace halfdr {

struct EvaluationOptions {
  std::vector<HiddenAreaMode> modes = {HiddenAreaMode::kZeroCrossing, HiddenAreaMode::kPaper};
  HalfDrParams params;  // its mode is replaced by each of `modes`
  // The rig the pipeline is given (a calibration under test); the truth source's own when
  // empty. The images and the truth always come from the truth source's rig.
  std::optional<Rig> pipeline_rig;
  // Off: only the past-only baseline (a copy of the past image) is made; the homography and
  // inpainting ones, which take most of an evaluation's time, are left out and their figures
  // null, with the reason under "absent".
  bool baselines = true;
};

// What a frame callback sees: the frame, its truth and baselines, and each mode's result.
struct EvaluatedFrame {
  const Triplet& triplet;
  const TruthFrame& truth;
  const Baselines& baselines;
  HiddenAreaMode mode;
  const HalfDrResult& result;
};

struct EvaluationResult {
  std::vector<HiddenAreaMode> modes;
  std::vector<Scores> totals;  // by mode, in the order of `modes`
  nlohmann::json per_frame = nlohmann::json::array();
  std::vector<std::string> warnings;  // the rig's deviations from parallel-view
  std::string name;                   // the truth source's
  nlohmann::json described;           // the truth source's Describe()
  HalfDrParams params;

  // The eval JSON (docs/commands.md, "halfdr eval"): the first mode's figures at the top level, every
  // mode's under "modes", the parameters, the source, and the per-frame figures.
  nlohmann::json ToJson() const;
};

// robot may be null when the pipeline gets its arm masks from the frames. on_frame is
// called for every frame and mode; on_progress with the frames done so far. Throws
// InputError when a frame does not fit the rig, the robot or its truth.
EvaluationResult Evaluate(TruthSource& source, const RobotModel* robot, const EvaluationOptions& options,
                          const std::function<void(const EvaluatedFrame&)>& on_frame = {},
                          const std::function<void(int)>& on_progress = {});

// The robot a truth source's frames are posed with: its own (TruthSource::robot), else the
// model its URDF names, loaded into *loaded; none (nullptr) with use_masks. Throws InputError
// naming `where` (the dataset) when it has neither (LoadSourceRobot).
const RobotModel* SourceRobot(const TruthSource& source, bool use_masks, const std::string& where,
                              std::unique_ptr<RobotModel>* loaded);

// When the true background last changed at each center pixel (TruthFrame::last_change_s),
// from the frames in order: a pixel of the changed region changes at the first frame it is
// in that region, and again at every frame whose exact arm-free view differs there from
// the previous frame's (BackgroundChanged).
class ChangeClock {
 public:
  void Update(TruthFrame* truth);

 private:
  cv::Mat last_change_s_;  // CV_64FC1
  cv::Mat last_seen_s_;    // CV_64FC1
  cv::Mat previous_changed_;
  cv::Mat previous_bgr_;
  cv::Mat previous_depth_mm_;
};

// Flicker (Scores::flicker_*): per mode, the cover's change from the previous frame where
// neither the truth's background changed nor the pixel left the arm area (true and the
// pipeline's), in 8-bit levels per channel.
class FlickerMeter {
 public:
  void Add(const TruthFrame& truth, const HalfDrResult& result, Scores* scores);

 private:
  cv::Mat previous_cover_;
  cv::Mat previous_arm_;  // true and pipeline's arm area with a background, both
  cv::Mat previous_bgr_;
  cv::Mat previous_depth_mm_;
};

// f b of the left and right camera in mm px (0 for a missing side): the side camera's fx
// times its baseline, the scale of that camera's disparity. ScoreFrame's tolerance and
// the classes by reprojection both use it (the same as the center fx times the x offset
// on a parallel rig).
std::array<double, 2> SideFocalBaselines(const Rig& rig);

}  // namespace halfdr
