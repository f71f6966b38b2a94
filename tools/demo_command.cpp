// halfdr demo: the main job. For now: the paper's experiment simulated in-process (the
// scene, the HP3J on its debris-removal orbit, three perfect sensors) and run through the
// half-DR pipeline, writing the half-DR images, the class maps, a video and a summary.

#include <cstdio>
#include <memory>

#include "commands.h"

namespace halfdr::cli {

void AddDemoCommand(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  options->scene = DataPath("scenes/paper_debris.yaml").string();
  options->out = "halfdr_demo";
  CLI::App* demo = app.add_subcommand(
      "demo", "The main job: the paper's experiment simulated and run through the half-DR pipeline");
  demo->add_option("--out", options->out, "Output directory")->capture_default_str();
  demo->add_option("--scene", options->scene, "Scene file")->capture_default_str();
  demo->add_option("--mode", options->mode, "Hidden-area mode: paper or zero-crossing")->capture_default_str();
  demo->callback([options] {
    RunOptions run = *options;
    run.video = options->out + "/half_dr.avi";
    RunHalfDr(run);
    std::printf("the half-DR video is %s\n", run.video.c_str());
  });
}

}  // namespace halfdr::cli
