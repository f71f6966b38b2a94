// halfdr eval: the pipeline against the simulator's ground truth and the baselines.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "frame_range.h"
#include "halfdr/common/error.h"
#include "halfdr/method/half_dr.h"
#include "halfdr/sim/truth/evaluation.h"
#include "halfdr/sim/truth/simulated_dataset.h"
#include "halfdr/sim/render/simulator_frame_source.h"
#include "progress.h"
#include "report.h"

namespace halfdr::cli {

namespace {

std::string Db(const nlohmann::json& value) {
  if (value.is_null()) return "  n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%5.1f", value.get<double>());
  return text;
}

// The truth classes in colors over the dimmed center view.
cv::Mat TrueClassImage(const sim::SimulatedFrame& truth) {
  const cv::Vec3b palette[6] = {{0, 0, 0}, {0, 200, 0}, {230, 60, 0}, {220, 200, 0}, {0, 0, 230}, {128, 128, 128}};
  cv::Mat out(truth.truth_class.size(), CV_8UC3);
  for (int v = 0; v < out.rows; ++v) {
    for (int u = 0; u < out.cols; ++u) {
      const int c = truth.truth_class.at<std::uint8_t>(v, u);
      out.at<cv::Vec3b>(v, u) = c != 0 ? palette[std::min(c, 5)] : truth.views.center().color_bgr.at<cv::Vec3b>(v, u) / 3;
    }
  }
  return out;
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand(
      "eval", "Run the pipeline on a simulated scene and score it against the ground truth and the baselines");
  auto* scene = eval->add_option("--scene", options->scene, "Scene file, simulated in-process");
  auto* dataset = eval->add_option("--dataset", options->dataset, "A dataset rendered by halfdr render, instead of --scene");
  scene->excludes(dataset);
  eval->add_option("--frames", options->frames, "Frames A:B (A to B-1), A: or A; default all");
  eval->add_option("--every", options->every, "Keep every N-th frame")->check(CLI::PositiveNumber);
  AddPipelineOptions(eval, &options->pipeline, "paper, zero-crossing or all (default all, or the parameters file's mode)");
  eval->add_option("--json", options->json, "Write the figures to this JSON file")->required();
  eval->add_option("--report", options->report, "Write an HTML report with pictures and plots into this directory");
  eval->add_option("--report-frames", options->report_frames, "How many frames the report shows")
      ->capture_default_str()
      ->check(CLI::Range(1, 50));
  eval->add_option("--sensor", options->sensor, "With --scene: use this sensor model instead of the scene's (perfect or xtion)")
      ->check(CLI::IsMember({"perfect", "xtion"}));
  eval->add_option("--noise-level", options->noise_level, "With --scene: scale the sensor noise's random parts (1: as the model says)")
      ->check(CLI::Range(0.0, 100.0));
  eval->add_option("--seed", options->seed, "With --scene: the noise seed instead of the scene's (the debris stays where it settled)");
  eval->callback([options] { RunEval(*options); });
}

namespace {

// The evaluation, and the frames the report shows.
nlohmann::json EvaluateFrames(const EvalOptions& opts, std::vector<ReportFrame>* report_frames);

}  // namespace

nlohmann::json Evaluate(const EvalOptions& options) { return EvaluateFrames(options, nullptr); }

void RunEval(const EvalOptions& options) {
  std::vector<ReportFrame> report_frames;
  nlohmann::json out = EvaluateFrames(options, options.report.empty() ? nullptr : &report_frames);
  std::ofstream file(options.json);
  if (!file) throw InputError(options.json + ": cannot open the file for writing");
  file << out.dump(2) << "\n";

  std::printf("scene \"%s\", %d frames\n", out["scene"].get<std::string>().c_str(), out["frames"].get<int>());
  std::printf("%-14s %9s %7s %11s   %s\n", "mode", "precision", "recall", "class c det", "cover PSNR dB");
  // The pipeline's mode first, as given.
  std::vector<std::string> order = {out["mode"].get<std::string>()};
  for (const auto& [mode, j] : out["modes"].items()) {
    if (mode != order[0]) order.push_back(mode);
  }
  for (const std::string& mode : order) {
    const nlohmann::json& j = out["modes"][mode];
    std::printf("%-14s %9.4f %7.4f %11.4f   %s\n", mode.c_str(), j["precision"].get<double>(), j["recall"].get<double>(),
                j["class_c_detection"].get<double>(), Db(j["psnr_db"]["pipeline"]).c_str());
  }
  std::printf("baselines (cover PSNR dB): past only %s, homography %s, inpaint %s\n", Db(out["psnr_db"]["past_only"]).c_str(),
              Db(out["psnr_db"]["homography"]).c_str(), Db(out["psnr_db"]["inpaint"]).c_str());
  if (out.contains("changed")) {
    const nlohmann::json& c = out["changed"];
    std::printf("changed since the past image: %lld arm pixels; cover PSNR dB pipeline %s, past only %s; pipeline filled %.1f %% of them from the past image\n",
                static_cast<long long>(c["pixels"].get<std::int64_t>()), Db(c["psnr_db"]["pipeline"]).c_str(),
                Db(c["psnr_db"]["past_only"]).c_str(), 100 * c["pipeline_from_past"].get<double>());
  }
  std::printf("wrote %s\n", options.json.c_str());
  if (!options.report.empty()) {
    WriteReport(options.report, out, report_frames);
    std::printf("wrote %s/index.html\n", options.report.c_str());
  }
}

namespace {

nlohmann::json EvaluateFrames(const EvalOptions& opts, std::vector<ReportFrame>* report_frames) {
  const EvalOptions* options = &opts;
  if (options->scene.empty() == options->dataset.empty()) throw InputError("eval: give --scene FILE or --dataset DIR");
  if (options->scene.empty() && (!options->sensor.empty() || options->noise_level || options->seed)) {
    throw InputError("eval --dataset: --sensor, --noise-level and --seed change a simulated scene; the dataset's images are fixed");
  }
  // The truth comes from the simulator in-process, or from a dataset written by render.
  std::unique_ptr<sim::Scene> scene;
  std::unique_ptr<sim::SimulatorFrameSource> simulated;
  std::unique_ptr<DatasetFrameSource> recorded;
  std::unique_ptr<RobotModel> robot;
  FrameSource* source = nullptr;
  std::string name;
  if (!options->scene.empty()) {
    scene = std::make_unique<sim::Scene>(sim::Scene::Load(options->scene));
    if (!options->sensor.empty()) scene->sensor = sim::SensorPreset(options->sensor);
    if (options->noise_level) sim::ScaleNoise(*options->noise_level, &scene->sensor.noise);
    if (options->seed) scene->seed = *options->seed;
    const FrameRange range = ParseFrames(options->frames, scene->orbit.num_frames());
    simulated = std::make_unique<sim::SimulatorFrameSource>(*scene, range.begin, range.end, options->every);
    source = simulated.get();
    name = scene->name;
  } else {
    recorded = std::make_unique<DatasetFrameSource>(options->dataset);
    if (!options->frames.empty() || options->every != 1) {
      throw InputError("eval --dataset: evaluates every frame of the dataset; render the frames you want with --frames/--every");
    }
    robot = std::make_unique<RobotModel>(RobotModel::Load(recorded->urdf_path()));
    source = recorded.get();
    name = recorded->reader().info().scene;
  }
  const RobotModel& model = scene ? scene->robot : *robot;
  const Rig& rig = source->rig();
  const ResolvedParams resolved = ResolvePipelineParams(options->pipeline);
  std::vector<HiddenAreaMode> modes;
  if (resolved.mode_given && options->pipeline.mode != "all") {
    modes = {resolved.params.hidden.mode};
  } else {
    modes = {HiddenAreaMode::kZeroCrossing, HiddenAreaMode::kPaper};
  }
  const cv::Mat past = source->PastImage();
  if (past.empty()) throw InputError(options->dataset + ": has no past image (past_center_color.png)");
  std::vector<std::unique_ptr<HalfDrPipeline>> pipelines;
  for (HiddenAreaMode mode : modes) {
    HalfDrParams params = resolved.params;
    params.hidden.mode = mode;
    pipelines.push_back(std::make_unique<HalfDrPipeline>(rig, &model, source->X_WBase(), params));
  }
  for (const std::string& warning : pipelines[0]->warnings()) std::fprintf(stderr, "halfdr: warning: %s\n", warning.c_str());
  const double focal = rig.center().intrinsics().fx;
  const ParallelViewReport alignment = rig.ParallelView();
  const double baseline = 0.5e-3 * (std::abs(alignment.left.offset_C_mm.x()) + std::abs(alignment.right.offset_C_mm.x()));

  std::vector<sim::Scores> totals(modes.size());
  nlohmann::json per_frame = nlohmann::json::array();
  std::optional<Progress> progress;
  if (options->progress) progress.emplace("eval", source->num_frames());
  Triplet triplet;
  HalfDrResult result;
  int done = 0;
  const int report_every = std::max(1, source->num_frames() / options->report_frames);
  sim::SimulatedFrame recorded_truth;
  int read = 0;
  while (source->Next(&triplet)) {
    if (recorded) sim::ReadSimulatedFrame(recorded->reader(), read, triplet, &recorded_truth);
    ++read;
    const sim::SimulatedFrame& truth = recorded ? recorded_truth : simulated->last();
    const sim::Baselines baselines = sim::ComputeBaselines(truth, truth.arm_mask.center(), past);
    nlohmann::json frame = {{"frame", triplet.index}, {"t_s", truth.t_s}};
    for (std::size_t m = 0; m < modes.size(); ++m) {
      pipelines[m]->Process(triplet, past, &result);
      const sim::Scores scores = sim::ScoreFrame(truth, result, baselines, focal, baseline);
      totals[m].Add(scores);
      frame[ToString(modes[m])] = scores.ToJson();
      frame[ToString(modes[m])].erase("frames");
      if (m == 0 && report_frames != nullptr && done % report_every == report_every / 2 &&
          static_cast<int>(report_frames->size()) < options->report_frames) {
        ReportFrame shown;
        shown.index = triplet.index;
        shown.t_s = truth.t_s;
        shown.images = {{"left input", triplet.views.left().color_bgr.clone()},
                        {"center input", triplet.views.center().color_bgr.clone()},
                        {"right input", triplet.views.right().color_bgr.clone()},
                        {"half-DR (" + std::string(ToString(modes[0])) + ")", result.half_dr_bgr.clone()},
                        {"pipeline classes", result.class_bgr.clone()},
                        {"true classes: a green, b blue, both cyan, c red", TrueClassImage(truth)},
                        {"cover error |cover - arm-free| (x4)",
                         ErrorHeatMap(result.cover_bgr, truth.arm_free.center().color_bgr, result.class_map != 0)}};
        report_frames->push_back(std::move(shown));
      }
    }
    per_frame.push_back(frame);
    ++done;
    if (progress) progress->Update(done);
  }
  if (progress) progress->Finish();

  // The first mode is "the pipeline"; every mode's PSNR is also listed by name.
  nlohmann::json out = totals[0].ToJson();
  out["scene"] = name;
  out["mode"] = ToString(modes[0]);
  for (std::size_t m = 0; m < modes.size(); ++m) {
    out["psnr_db"][std::string("pipeline_") + ToString(modes[m])] = totals[m].ToJson()["psnr_db"]["pipeline"];
    out["modes"][ToString(modes[m])] = totals[m].ToJson();
  }
  out["per_frame"] = per_frame;
  out["sensor"] = scene ? nlohmann::json(scene->sensor.name) : nlohmann::json(nullptr);
  out["seed"] = scene ? nlohmann::json(scene->seed) : nlohmann::json(nullptr);
  out["noise_level"] = options->noise_level.value_or(1.0);
  return out;
}

}  // namespace

}  // namespace halfdr::cli
