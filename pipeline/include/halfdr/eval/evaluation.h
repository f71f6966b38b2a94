#pragma once

// The evaluation loop (docs/method.md#metrics): the pipeline in one or more modes over a
// truth source's frames, each frame scored against its truth and the baselines, the
// scores accumulated per mode. What `halfdr eval` and `halfdr sweep` run.

#include <functional>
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

  // The eval JSON (README.md, "eval JSON"): the first mode's figures at the top level, every
  // mode's under "modes", the parameters, the source, and the per-frame figures.
  nlohmann::json ToJson() const;
};

// robot may be null when the pipeline gets its arm masks from the frames. on_frame is
// called for every frame and mode; on_progress with the frames done so far. Throws
// InputError when a frame does not fit the rig, the robot or its truth.
EvaluationResult Evaluate(TruthSource& source, const RobotModel* robot, const EvaluationOptions& options,
                          const std::function<void(const EvaluatedFrame&)>& on_frame = {},
                          const std::function<void(int)>& on_progress = {});

// f b of the left and right camera in mm px (0 for a missing side): the side camera's fx
// times its baseline, the scale of that camera's disparity. ScoreFrame's tolerance and
// the classes by reprojection both use it (the same as the center fx times the x offset
// on a parallel rig).
std::array<double, 2> SideFocalBaselines(const Rig& rig);

}  // namespace halfdr
