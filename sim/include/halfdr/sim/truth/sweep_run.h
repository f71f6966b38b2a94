#pragma once

// One run of a sweep's grid (sweep.h) evaluated the way `halfdr eval` evaluates a scene:
// the figures its result line holds.

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "halfdr/sim/truth/sweep.h"

namespace halfdr::sim {

// The run's scene simulated with its sensor preset, noise level and seed, over the grid's
// frames and every N-th, scored for the run's mode with the grid's parameters file and the
// baselines (halfdr eval --scene ... --mode ... --params ...). Returns the figures as
// Figures gives them. on_progress is called with the frames done so far (it may throw to
// stop the run); the pipeline's warnings go to *warnings. Throws InputError for a scene,
// parameters file or frame that does not fit.
nlohmann::json EvaluateRun(const Run& run, const Grid& grid, const std::function<void(int)>& on_progress,
                           std::vector<std::string>* warnings);

}  // namespace halfdr::sim
