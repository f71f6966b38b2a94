#include "halfdr/sim/truth/open_truth.h"

#include <utility>

#include "halfdr/common/error.h"
#include "halfdr/eval/dataset_truth.h"
#include "halfdr/sim/scene/frame_range.h"

namespace halfdr::sim {

std::unique_ptr<TruthSource> OpenTruthSource(const TruthRequest& request, std::vector<std::string>* warnings) {
  if (request.scene.empty() == request.dataset.empty()) throw InputError("eval: give --scene FILE or --dataset DIR");
  if (request.scene.empty()) {
    const SceneVariation& v = request.variation;
    if (!v.sensor.empty() || v.noise_level || v.seed || !request.rig.empty()) {
      throw InputError("eval --dataset: --sensor, --noise-level, --seed and --rig change a simulated scene; the dataset's images "
                       "are fixed (--pipeline-rig gives the pipeline another rig)");
    }
    if (!request.frames.empty() || request.every != 1) {
      throw InputError("eval --dataset: evaluates every frame of the dataset; render the frames you want with --frames/--every");
    }
    DatasetTruthOptions truth;
    truth.use_masks = request.use_masks;
    truth.recompute_classes = request.recompute_classes;
    truth.tolerance_px = request.tolerance_px;
    auto source = std::make_unique<DatasetTruthSource>(request.dataset, truth);
    if (warnings != nullptr) {
      for (const std::string& warning : source->reader().warnings()) warnings->push_back(warning);
    }
    return source;
  }
  if (request.use_masks || request.recompute_classes) {
    throw InputError("eval --scene: --use-masks and --recompute-classes go with --dataset (the simulator's truth is exact)");
  }
  Scene scene = Scene::Load(request.scene);
  if (!request.rig.empty()) scene.rig = Rig::Load(request.rig);
  const FrameRange range = ParseFrames(request.frames, scene.orbit.num_frames());
  return std::make_unique<SimulatorTruthSource>(std::move(scene), request.variation, range.begin, range.end, request.every);
}

}  // namespace halfdr::sim
