#include "halfdr/eval/evaluation.h"

#include <memory>

#include "halfdr/common/error.h"
#include "halfdr/method/params.h"

namespace halfdr {

std::array<double, 2> SideFocalBaselines(const Rig& rig) {
  const ParallelViewReport alignment = rig.ParallelView();
  std::array<double, 2> fb{};
  for (CameraRole side : kSideRoles) {
    const SideAlignment& a = side == CameraRole::kLeft ? alignment.left : alignment.right;
    if (rig.has(side)) fb[side == CameraRole::kLeft ? 0 : 1] = rig.camera(side).intrinsics().fx * a.baseline_mm;
  }
  return fb;
}

EvaluationResult Evaluate(TruthSource& source, const RobotModel* robot, const EvaluationOptions& options,
                          const std::function<void(const EvaluatedFrame&)>& on_frame,
                          const std::function<void(int)>& on_progress) {
  HALFDR_CHECK(!options.modes.empty());
  ProblemList problems;
  for (const std::string& problem : ParamProblems(options.params)) problems.Add(problem);
  problems.ThrowIfAny();
  EvaluationResult out;
  out.modes = options.modes;
  out.totals.resize(options.modes.size());
  out.name = source.name();
  out.described = source.Describe();
  out.params = options.params;
  const cv::Mat past = source.PastImage();
  std::vector<std::unique_ptr<HalfDrPipeline>> pipelines;
  for (HiddenAreaMode mode : options.modes) {
    HalfDrParams params = options.params;
    params.hidden.mode = mode;
    pipelines.push_back(std::make_unique<HalfDrPipeline>(options.pipeline_rig ? *options.pipeline_rig : source.rig(),
                                                         robot, source.X_WBase(), params));
  }
  out.warnings = pipelines[0]->warnings();
  const std::array<double, 2> fb = SideFocalBaselines(source.rig());
  Triplet triplet;
  TruthFrame truth;
  HalfDrResult result;
  int done = 0;
  while (source.Next(&triplet, &truth)) {
    const Baselines baselines = ComputeBaselines(triplet, truth, past);
    nlohmann::json frame = {{"frame", triplet.index}, {"t_s", truth.t_s}};
    for (std::size_t m = 0; m < options.modes.size(); ++m) {
      pipelines[m]->Process(triplet, past, &result);
      const Scores scores = ScoreFrame(truth, result, baselines, fb);
      out.totals[m].Add(scores);
      nlohmann::json figures = scores.ToJson();
      figures.erase("frames");
      frame[ToString(options.modes[m])] = std::move(figures);
      if (on_frame) on_frame(EvaluatedFrame{triplet, truth, baselines, options.modes[m], result});
    }
    out.per_frame.push_back(std::move(frame));
    ++done;
    if (on_progress) on_progress(done);
  }
  return out;
}

nlohmann::json EvaluationResult::ToJson() const {
  HALFDR_CHECK(!modes.empty());
  nlohmann::json out = totals[0].ToJson();
  out["scene"] = name;
  out["mode"] = ToString(modes[0]);
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const nlohmann::json figures = totals[m].ToJson();
    out["psnr_db"][std::string("pipeline_") + ToString(modes[m])] = figures["psnr_db"]["pipeline"];
    out["modes"][ToString(modes[m])] = figures;
  }
  out["params"] = ParamsToJson(params);
  out["params"].erase("mode");  // each mode is listed under "modes"
  for (const auto& [key, value] : described.items()) out[key] = value;
  out["per_frame"] = per_frame;
  return out;
}

}  // namespace halfdr
