#include "halfdr/sim/truth/sweep_run.h"

#include <memory>

#include "halfdr/eval/evaluation.h"
#include "halfdr/method/hidden_area.h"
#include "halfdr/method/params.h"
#include "halfdr/sim/truth/open_truth.h"

namespace halfdr::sim {

nlohmann::json EvaluateRun(const Run& run, const Grid& grid, const std::function<void(int)>& on_progress,
                           std::vector<std::string>* warnings) {
  TruthRequest request;
  request.scene = run.scene->path.string();
  request.frames = grid.frames;
  request.every = grid.every;
  request.variation = {run.sensor, run.noise_level, run.seed};
  std::unique_ptr<TruthSource> source = OpenTruthSource(request, warnings);
  EvaluationOptions evaluation;
  if (!grid.parameters_path.empty()) evaluation.params = LoadParams(grid.parameters_path, evaluation.params);
  evaluation.params.hidden.mode = ParseHiddenAreaMode(run.mode);
  evaluation.modes = {evaluation.params.hidden.mode};
  std::unique_ptr<RobotModel> loaded;
  const RobotModel* robot = SourceRobot(*source, /*use_masks=*/false, request.scene, &loaded);
  const EvaluationResult result = Evaluate(*source, robot, evaluation, {}, on_progress);
  warnings->insert(warnings->end(), result.warnings.begin(), result.warnings.end());
  return Figures(result.ToJson());
}

}  // namespace halfdr::sim
