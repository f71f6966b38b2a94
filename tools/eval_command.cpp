// halfdr eval: the pipeline against a truth source (the simulator in-process, or a dataset
// that carries truth images) and the baselines; the library does the work
// (halfdr/eval/evaluation.h), this file the options, the table and the report.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli_checks.h"
#include "commands.h"
#include "frame_range.h"
#include "halfdr/common/files.h"
#include "halfdr/common/error.h"
#include "halfdr/eval/dataset_truth.h"
#include "halfdr/eval/evaluation.h"
#include "halfdr/eval/figure_text.h"
#include "halfdr/sim/truth/open_truth.h"
#include "halfdr/sim/truth/simulator_truth_source.h"
#include "progress.h"
#include "stop_signals.h"
#include "halfdr/report/report.h"
#include "video_out.h"

namespace halfdr::cli {

namespace {

// The report's video, in its directory.
constexpr const char* kReportVideo = "half_dr.mp4";

// A figure of the console table, right-aligned: "exact" or "n/a" without a value.
std::string Shown(const nlohmann::json& figures, const std::string& path, int digits, int width) {
  char text[48];
  std::snprintf(text, sizeof text, "%*s", width, TableText(LookUpFigure(figures, path), digits).c_str());
  return text;
}

// A camera image in the report: no key.
ColoredMap Picture(const cv::Mat& bgr) { return {bgr.clone(), {}}; }

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand(
      "eval", "Score the pipeline against the ground truth and the baselines: a scene simulated in-process, or a dataset with truth images");
  auto* scene = eval->add_option("--scene", options->scene, "Scene file, simulated in-process");
  auto* dataset = eval->add_option("--dataset", options->dataset,
                                   "A dataset with truth images (rendered by halfdr render, imported, or your own), instead of --scene");
  scene->excludes(dataset);
  eval->add_option("--frames", options->frames, "With --scene: frames A:B (A to B-1), A: or A; default all");
  eval->add_option("--every", options->every, "With --scene: keep every N-th frame")->check(AtLeast(1, true));
  AddPipelineOptions(eval, &options->pipeline, "paper, zero-crossing or all (default all, or the parameters file's mode)");
  eval->add_option("--json", options->json, "Write the figures to this JSON file")->required();
  eval->add_option("--report", options->report, "Write an HTML report with pictures and plots into this directory");
  eval->add_option("--report-frames", options->report_frames, "How many frames the report shows")
      ->capture_default_str()
      ->check(InRange(1, 50, true));
  eval->add_option("--sensor", options->sensor, "With --scene: use this sensor model instead of the scene's (perfect, xtion or xtion_stacked)")
      ->check(CLI::IsMember(sim::SensorPresets()));
  eval->add_option("--noise-level", options->noise_level, "With --scene: scale the sensor noise's random parts (1: as the model says)")
      ->check(InRange(0, 100));
  eval->add_option("--seed", options->seed, "With --scene: the noise seed instead of the scene's (the debris stays where it settled)");
  eval->add_option("--rig", options->rig, "With --scene: simulate with this rig file instead of the scene's");
  eval->add_option("--pipeline-rig", options->pipeline_rig,
                   "Give the pipeline this rig file (a calibration to test) while the images and the truth come from the true rig");
  eval->add_flag("--use-masks", options->use_masks, "With --dataset: the pipeline takes the dataset's arm masks instead of the robot model");
  eval->add_flag("--recompute-classes", options->recompute_classes,
                 "With --dataset: ignore truth_class images; compute the true classes by reprojection of the arm-free depth");
  eval->add_option("--truth-tolerance-px", options->truth_tolerance_px,
                   "With --dataset: reprojection tolerance in pixels of disparity, (0, 100]")
      ->capture_default_str();
  eval->add_flag("--no-baselines{false}", options->baselines,
                 "Skip the homography and inpainting baselines (most of eval's time); their figures are null");
  AddGateOptions(eval, &options->gates, false, kEvalBaselineHelp);
  eval->callback([options] { RunEval(*options); });
}

namespace {

// The truth source the options name, checked (sim::OpenTruthSource).
std::unique_ptr<TruthSource> OpenTruthSource(const EvalOptions& options) {
  sim::TruthRequest request;
  request.scene = options.scene;
  request.dataset = options.dataset;
  request.frames = options.frames;
  request.every = options.every;
  request.variation = {options.sensor, options.noise_level, options.seed};
  request.rig = options.rig;
  request.use_masks = options.use_masks;
  request.recompute_classes = options.recompute_classes;
  request.tolerance_px = options.truth_tolerance_px;
  std::vector<std::string> warnings;
  std::unique_ptr<TruthSource> source = sim::OpenTruthSource(request, &warnings);
  for (const std::string& warning : warnings) std::fprintf(stderr, "halfdr: warning: %s\n", warning.c_str());
  return source;
}

// The evaluation, the frames the report shows and the half-DR video (of the first mode,
// when video_path is given).
nlohmann::json EvaluateFrames(const EvalOptions& options, std::unique_ptr<TruthSource> source,
                              std::vector<ReportFrame>* report_frames, const std::string& video_path) {
  std::unique_ptr<RobotModel> loaded;
  const RobotModel* robot = SourceRobot(*source, options.use_masks, options.dataset, &loaded);
  const ResolvedParams resolved = ResolvePipelineParams(options.pipeline);
  EvaluationOptions evaluation;
  evaluation.params = resolved.params;
  if (resolved.mode_given && options.pipeline.mode != "all") evaluation.modes = {resolved.params.hidden.mode};
  if (!options.pipeline_rig.empty()) evaluation.pipeline_rig = Rig::Load(options.pipeline_rig);
  evaluation.baselines = options.baselines;

  std::optional<Progress> progress;
  if (options.progress) progress.emplace("eval", source->num_frames());
  int seen = 0;
  const int report_every = std::max(1, source->num_frames() / options.report_frames);
  std::optional<VideoOut> video;
  const auto on_frame = [&](const EvaluatedFrame& f) {
    if (f.mode != evaluation.modes[0]) return;
    if (!video_path.empty()) {
      if (!video) video.emplace(video_path, "--report", f.result.half_dr_bgr.size());
      video->Write(f.result.half_dr_bgr, f.triplet.timestamp_us);
    }
    const int k = seen++;
    if (report_frames == nullptr || k % report_every != report_every / 2 ||
        static_cast<int>(report_frames->size()) >= options.report_frames) {
      return;
    }
    ReportFrame shown;
    shown.index = f.triplet.index;
    shown.t_s = f.truth.t_s;
    const cv::Mat& center = f.triplet.views.center().color_bgr;
    for (CameraRole role : kCameraRoles) {
      if (f.triplet.views[role].present()) {
        shown.images.emplace_back(std::string(ToString(role)) + " input", Picture(f.triplet.views[role].color_bgr));
      }
    }
    shown.images.emplace_back("half-DR (" + std::string(ToString(f.mode)) + ")", Picture(f.result.half_dr_bgr));
    shown.images.emplace_back("pipeline classes", ColorizeCoverClasses(f.result.class_map, center));
    if (!f.truth.truth_class.empty()) shown.images.emplace_back("true classes", ColorizeTruthClasses(f.truth.truth_class, center));
    shown.images.emplace_back("cover error |cover - arm-free|",
                              ColorizeError(f.result.cover_bgr, f.truth.arm_free_bgr, f.result.class_map != 0));
    if (!f.result.age_s.empty()) shown.images.emplace_back("age of the filled cover", ColorizeAge(f.result.age_s));
    report_frames->push_back(std::move(shown));
  };
  // A signal stops the evaluation after the frame in hand; nothing is written then.
  const StopOnSignals stop_on_signals;
  const int frames = source->num_frames();
  const EvaluationResult result = Evaluate(*source, robot, evaluation, on_frame, [&](int done) {
    if (progress) progress->Update(done);
    if (done < frames) ThrowIfStopped(std::to_string(done) + " of " + std::to_string(frames) + " frames evaluated; nothing written");
  });
  if (progress) progress->Finish();
  if (video) video->Finish();
  for (const std::string& warning : result.warnings) std::fprintf(stderr, "halfdr: warning: %s\n", warning.c_str());
  return result.ToJson();
}

}  // namespace

void RunEval(const EvalOptions& options) {
  std::unique_ptr<TruthSource> source = OpenTruthSource(options);
  // The gates are read and fitted to the run before it starts.
  std::optional<EvalGates> gates;
  if (!options.gates.gate.empty()) {
    RunFacts run;
    run.scene = source->name();
    const nlohmann::json described = source->Describe();
    run.sensor = described.contains("sensor") && described["sensor"].is_string() ? described["sensor"].get<std::string>() : "";
    run.frames = source->num_frames();
    run.changes = source->MayChange();
    const ResolvedParams resolved = ResolvePipelineParams(options.pipeline);
    if (resolved.mode_given && options.pipeline.mode != "all") {
      run.modes = {ToString(resolved.params.hidden.mode)};
    } else {
      run.modes = Names(kHiddenAreaModeNames);
    }
    gates = LoadEvalGates(options.gates, run);
  }
  std::vector<ReportFrame> report_frames;
  // The report's video is written as the frames come; a stopped evaluation removes it.
  const std::string video = options.report.empty() ? "" : (std::filesystem::path(options.report) / kReportVideo).string();
  if (!video.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options.report, error);
    if (error) throw InputError(options.report + ": cannot create the report directory: " + error.message());
  }
  nlohmann::json out;
  try {
    out = EvaluateFrames(options, std::move(source), options.report.empty() ? nullptr : &report_frames, video);
  } catch (...) {
    if (!video.empty()) {
      std::error_code ignored;
      std::filesystem::remove(video, ignored);
    }
    throw;
  }
  WriteTextFile(options.json, out.dump(2) + "\n", "the eval JSON");

  std::printf("scene \"%s\", %d frames\n", out["scene"].get<std::string>().c_str(), out["frames"].get<int>());
  std::printf("%-14s %9s %7s %11s   %s\n", "mode", "precision", "recall", "class c det", "cover PSNR dB");
  // The pipeline's mode first, as given.
  std::vector<std::string> order = {out["mode"].get<std::string>()};
  for (const auto& [mode, j] : out["modes"].items()) {
    if (mode != order[0]) order.push_back(mode);
  }
  for (const std::string& mode : order) {
    const nlohmann::json& j = out["modes"][mode];
    std::printf("%-14s %s %s %s   %s\n", mode.c_str(), Shown(j, "precision", 4, 9).c_str(), Shown(j, "recall", 4, 7).c_str(),
                Shown(j, "class_c_detection", 4, 11).c_str(), Shown(j, "psnr_db.pipeline", 1, 5).c_str());
  }
  if (options.baselines) {
    std::printf("baselines (cover PSNR dB): past only %s, homography %s, inpaint %s\n",
                Shown(out, "psnr_db.past_only", 1, 5).c_str(), Shown(out, "psnr_db.homography", 1, 5).c_str(),
                Shown(out, "psnr_db.inpaint", 1, 5).c_str());
  } else {
    std::printf("baselines (cover PSNR dB): past only %s; homography and inpaint not computed (--no-baselines)\n",
                Shown(out, "psnr_db.past_only", 1, 5).c_str());
  }
  // Why the figures shown as n/a have none (all of them are in the JSON's "absent").
  for (const char* figure : {"precision", "recall", "class_c_detection", "psnr_db.past_only", "psnr_db.homography", "psnr_db.inpaint"}) {
    const FigureValue value = LookUpFigure(out, figure);
    if (!value.defined() && !value.exact && out.contains("absent") && out["absent"].contains(figure)) {
      std::printf("n/a: %s (%s)\n", figure, out["absent"][figure].get<std::string>().c_str());
    }
  }
  if (out.contains("changed")) {
    const nlohmann::json& c = out["changed"];
    std::printf("changed since the past image: %lld arm pixels; cover PSNR dB pipeline %s, past only %s; pipeline filled %.1f %% of them from the past image\n",
                static_cast<long long>(c["pixels"].get<std::int64_t>()), Shown(out, "changed.psnr_db.pipeline", 1, 0).c_str(),
                Shown(out, "changed.psnr_db.past_only", 1, 0).c_str(), 100 * c["pipeline_from_past"].get<double>());
  }
  std::printf("wrote %s\n", options.json.c_str());
  if (!options.report.empty()) {
    WriteReport(options.report, out, report_frames, kReportVideo);
    std::printf("wrote %s/index.html\n", options.report.c_str());
  }
  if (gates) ApplyEvalGates(*gates, options.gates, out);
}

}  // namespace halfdr::cli
