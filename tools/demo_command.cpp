// halfdr demo: the main job. The paper's experiment simulated in-process (the scene, the
// HP3J on its debris-removal orbit, three perfect sensors): evaluated against the ground
// truth and the baselines with a report, then run through the half-DR pipeline for the
// half-DR images, the class maps and a video.

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_checks.h"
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
  demo->add_option("--frames", options->frames, "Frames A:B (A to B-1), A: or A of the orbit; default all");
  demo->add_option("--mode", options->pipeline.mode, "Hidden-area mode of the run: paper or zero-crossing (default zero-crossing)");
  demo->callback([options] {
    EvalOptions eval;
    eval.scene = options->scene;
    eval.frames = options->frames;
    eval.json = options->out + "/eval.json";
    eval.report = options->out + "/report";
    MakeOutputDirectory(options->out, "--out");
    RunEval(eval);
    RunOptions run = *options;
    run.video = options->out + "/half_dr.mp4";
    RunHalfDr(run);
    std::printf("the report is %s/index.html; the half-DR video is %s\n", eval.report.c_str(), run.video.c_str());
  });
}

}  // namespace halfdr::cli
