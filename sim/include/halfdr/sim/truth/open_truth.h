#pragma once

// The truth source a user names: a scene simulated in-process (with a sensor preset, noise
// level, seed or rig of its own) or a dataset with truth images (halfdr eval's --scene and
// --dataset, and any program that scores the pipeline the same way).

#include <memory>
#include <string>
#include <vector>

#include "halfdr/eval/truth.h"
#include "halfdr/sim/truth/simulator_truth_source.h"

namespace halfdr::sim {

struct TruthRequest {
  std::string scene;    // a scene file to simulate, or
  std::string dataset;  // a dataset directory, exactly one of them
  // With a scene: its frames (A:B), every N-th, and what changes its simulation.
  std::string frames;
  int every = 1;
  SceneVariation variation;
  std::string rig;  // a rig file to simulate with instead of the scene's
  // With a dataset: the pipeline takes its arm masks; its classes are recomputed by
  // reprojection within tolerance_px of disparity.
  bool use_masks = false;
  bool recompute_classes = false;
  double tolerance_px = 1.0;
};

// The source, or InputError naming the options that do not go together. The dataset's
// warnings (parts it lacks) go to *warnings.
std::unique_ptr<TruthSource> OpenTruthSource(const TruthRequest& request, std::vector<std::string>* warnings);

}  // namespace halfdr::sim
