// halfdr run: the half-DR pipeline over a dataset directory (or a scene simulated
// in-process), writing the half-DR image, the cover image and the class map per frame.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_checks.h"
#include "commands.h"
#include "halfdr/common/files.h"
#include "halfdr/common/error.h"
#include "halfdr/common/version.h"
#include "halfdr/eval/metrics.h"
#include "halfdr/method/half_dr.h"
#include "halfdr/method/params.h"
#include "halfdr/input/prefetch.h"
#include "image_writer.h"
#include "live_view.h"
#include "run_input.h"
#include "video_out.h"
#include "progress.h"
#include "stop_signals.h"

namespace halfdr::cli {

void AddRunCommand(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Run the half-DR pipeline over a dataset, a scene simulated in-process, or live sensors (--driver)");
  AddRunInputOptions(run, options.get());
  run->add_flag("--view", options->view, "Show the half-DR image in a window (keys: + - alpha, c class map, q quit)");
  run->add_option("--out", options->out, "Output directory")->required();
  run->add_option("--video", options->video,
                  "Also write the half-DR images as a video at the data's frame rate: .mp4 (H.264, which "
                  "browsers play) or .avi (Motion JPEG)");
  run->callback([options] { RunHalfDr(*options); });
}

// The combinations of options `halfdr run` refuses.
void CheckRunOptions(const RunOptions& options) {
  CheckRunInputOptions(options, "run");
  CheckOutputDirectory(options.out, "--out");
  if (!options.video.empty()) VideoOut::CheckPath(options.video, "--video");
}

// The recovered depth (metres, 0 where none) as a 16-bit millimetre image, 0 = none.
void RecoveredDepthMm(const cv::Mat& depth_m, cv::Mat* depth_mm) {
  depth_mm->create(depth_m.size(), CV_16UC1);
  for (int v = 0; v < depth_m.rows; ++v) {
    const auto* in = depth_m.ptr<float>(v);
    auto* out = depth_mm->ptr<std::uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u) out[u] = DepthMToMm(in[u]);  // 0 stays kNoDepth
  }
}

// What summary.json and the last lines of `halfdr run` say: class shares, the age of the
// filled pixels and stage times.
struct RunTally {
  std::array<std::int64_t, 7> class_pixels{};  // by CoverClass
  AgeHistogram filled_age;
  StageTimes total;
  std::int64_t rejected_behind = 0;  // side matches the visibility test rejected
  int frames = 0;
  std::vector<std::string> notes_seen;
  nlohmann::json per_frame = nlohmann::json::array();
  nlohmann::json video;  // the --video file and its frame rate, null without one

  static std::int64_t ArmPixels(const std::array<std::int64_t, 7>& counts) {
    return counts[1] + counts[2] + counts[3] + counts[4] + counts[6];
  }

  void Add(const Triplet& triplet, const HalfDrResult& result) {
    std::array<std::int64_t, 7> counts{};
    for (int v = 0; v < result.class_map.rows; ++v) {
      const auto* cls = result.class_map.ptr<std::uint8_t>(v);
      const auto* age = result.age_s.ptr<float>(v);
      for (int u = 0; u < result.class_map.cols; ++u) {
        ++counts[std::min<std::size_t>(cls[u], counts.size() - 1)];
        if (IsFilled(static_cast<CoverClass>(cls[u]))) filled_age.Add(age[u]);
      }
    }
    for (std::size_t k = 0; k < counts.size(); ++k) class_pixels[k] += counts[k];
    rejected_behind += result.rejected_behind_px;
    total += result.times;
    for (const std::string& note : result.notes) {
      if (std::find(notes_seen.begin(), notes_seen.end(), note) == notes_seen.end()) {
        notes_seen.push_back(note);
        std::fprintf(stderr, "halfdr: note: frame %d: %s\n", triplet.index, note.c_str());
      }
    }
    per_frame.push_back({{"frame", triplet.index},
                         {"timestamp_us", triplet.timestamp_us},
                         {"arm_pixels", ArmPixels(counts)},
                         {"green", counts[1]}, {"red", counts[2]}, {"blue", counts[3]}, {"yellow", counts[4]},
                         {"orange", counts[6]},
                         {"foreground_kept", counts[5]},
                         {"rejected_behind", result.rejected_behind_px},
                         {"ms", result.times.total_ms()}});
    ++frames;
  }

  void WriteSummary(const HalfDrParams& params, const std::string& out_dir) const {
    const std::int64_t arm = ArmPixels(class_pixels);
    const auto share = [&](int k) { return arm > 0 ? static_cast<double>(class_pixels[k]) / static_cast<double>(arm) : 0.0; };
    const auto mean = [&](double ms) { return frames > 0 ? ms / frames : 0.0; };
    nlohmann::json summary = {
        {"frames", frames},
        {"mode", ToString(params.hidden.mode)},
        {"alpha", params.alpha},
        {"params", ParamsToJson(params)},
        {"class_fractions", {{"green", share(1)}, {"red", share(2)}, {"blue", share(3)}, {"yellow", share(4)}, {"orange", share(6)}}},
        // Arm-model pixels where the center saw a surface in front of the arm: kept live.
        {"foreground_kept_pixels", class_pixels[5]},
        // Side matches behind the remembered surface that no sensor saw gone: filled
        // from the memory (yellow) instead.
        {"rejected_behind_pixels", rejected_behind},
        {"filled_age", filled_age.ToJson()},
        {"ms_per_frame", {{"arm_area", mean(total.arm_area_ms)}, {"hidden_area", mean(total.hidden_area_ms)},
                          {"fill_blend", mean(total.fill_blend_ms)}, {"class_image", mean(total.class_image_ms)},
                          {"memory", mean(total.memory_ms)}, {"color_transfer", mean(total.color_ms)},
                          {"total", mean(total.total_ms())}}},
        {"video", video},
        {"per_frame", per_frame}};
    StampVersion(&summary);
    const std::string summary_path = (std::filesystem::path(out_dir) / "summary.json").string();
    WriteTextFile(summary_path, summary.dump(2) + "\n", "the summary");
    std::printf("%d frames, mode %s: arm pixels green %.1f%%, red %.1f%%, blue %.1f%%, yellow %.1f%%, orange (stale) %.1f%%\n",
                frames, ToString(params.hidden.mode), 100 * share(1), 100 * share(2), 100 * share(3), 100 * share(4),
                100 * share(6));
    std::printf("side matches behind the remembered surface, rejected (shown yellow): %lld pixels\n",
                static_cast<long long>(rejected_behind));
    std::printf("ms per frame: arm area %.2f, hidden area %.2f, fill and blend %.2f, class image %.2f, memory %.2f, "
                "color transfer %.2f\n",
                mean(total.arm_area_ms), mean(total.hidden_area_ms), mean(total.fill_blend_ms),
                mean(total.class_image_ms), mean(total.memory_ms), mean(total.color_ms));
    std::printf("wrote %s\n", summary_path.c_str());
  }
};

// The age map as a 16-bit image: 0 where nothing was filled (not arm, recovered live,
// inpainted), 1 + the age in milliseconds up to 65534, and 65535 for the past image's own
// pixels (unknown age) and anything older.
void AgeMapMs(const cv::Mat& age_s, const cv::Mat& class_map, cv::Mat* age_ms) {
  age_ms->create(age_s.size(), CV_16UC1);
  for (int v = 0; v < age_s.rows; ++v) {
    const auto* age = age_s.ptr<float>(v);
    const auto* cls = class_map.ptr<std::uint8_t>(v);
    auto* out = age_ms->ptr<std::uint16_t>(v);
    for (int u = 0; u < age_s.cols; ++u) {
      const double ms = 1.0 + 1e3 * static_cast<double>(age[u]);
      out[u] = !IsFilled(static_cast<CoverClass>(cls[u])) || age[u] < 0 ? 0
               : ms >= 65535.0                                           ? 65535
                                                                         : static_cast<std::uint16_t>(std::lround(ms));
    }
  }
}

void RunHalfDr(const RunOptions& opts) {
  // From the start, so that a signal while the input opens stops the run too.
  const StopOnSignals stop_early;
  const RunOptions* options = &opts;
  CheckRunOptions(opts);
  const HalfDrParams params = ResolvePipelineParams(options->pipeline).params;
  RunInput in = OpenRunInput(opts);
  // Frames that are not live are read (a dataset) or simulated (a scene) one ahead, on a
  // thread of their own beside the pipeline.
  std::optional<PrefetchFrameSource> ahead;
  if (in.live == nullptr) ahead.emplace(in.source.get());
  FrameSource* source = ahead ? &*ahead : in.source.get();
  LiveFrameSource* live_source = in.live;
  const RgbdView& past = in.past;
  // A signal stops the run after the frame being written; the summary covers the frames done.
  const StopOnSignals stop_live(live_source);
  std::optional<LiveView> view;
  if (options->view) view.emplace();
  const auto print_messages = [&] {
    if (live_source == nullptr) return;
    for (const std::string& m : live_source->TakeMessages()) std::fprintf(stderr, "halfdr: %s\n", m.c_str());
  };
  HalfDrPipeline pipeline(source->rig(), in.robot.get(), source->X_WBase(), params);
  for (const std::string& warning : pipeline.warnings()) std::fprintf(stderr, "halfdr: warning: %s\n", warning.c_str());

  MakeOutputDirectory(options->out, "--out");
  std::optional<VideoOut> video;
  if (!options->video.empty()) {
    video.emplace(options->video, "--video", cv::Size(source->rig().center().width(), source->rig().center().height()));
  }

  const int total_frames = source->num_frames();
  Progress progress("run", total_frames);
  Triplet triplet;
  HalfDrResult result;
  RunTally tally;
  // The images are encoded on a thread of their own while the next frame runs.
  ImageWriter writer;
  cv::Mat depth_mm;
  cv::Mat age_ms;
  while (!StopOnSignals::stopped() && source->Next(&triplet)) {
    print_messages();
    pipeline.Process(triplet, past, &result);
    if (view && !view->Show(result, &pipeline)) break;
    char name[32];
    std::snprintf(name, sizeof name, "%06d", triplet.index);
    const std::filesystem::path base = std::filesystem::path(options->out) / name;
    // The raw outputs beside the display images: class codes, source camera, depth in mm.
    RecoveredDepthMm(result.hidden.depth_m, &depth_mm);
    AgeMapMs(result.age_s, result.class_map, &age_ms);
    for (const auto& [suffix, image] : {std::pair<const char*, const cv::Mat*>{"_half_dr.png", &result.half_dr_bgr},
                                        {"_cover.png", &result.cover_bgr},
                                        {"_class.png", &result.class_bgr},
                                        {"_class_codes.png", &result.class_map},
                                        {"_source.png", &result.hidden.source},
                                        {"_depth.png", &depth_mm},
                                        {"_age.png", &age_ms}}) {
      writer.Write(base.string() + suffix, *image);
    }
    if (video) video->Write(result.half_dr_bgr, triplet.timestamp_us);
    tally.Add(triplet, result);
    progress.Update(tally.frames);
  }
  writer.Finish();
  progress.Finish();
  // The rate to 0.01 frames per second: timestamps in microseconds give 3.000003 for 3.
  if (video) {
    const double rate_hz = video->Finish();
    tally.video = {{"file", options->video}, {"frames", video->frames()}, {"frames_per_s", std::round(100 * rate_hz) / 100}};
  }
  print_messages();
  if (live_source != nullptr) std::fprintf(stderr, "%s", live_source->Report().c_str());
  tally.WriteSummary(params, options->out);
  // Live input ends when the operator stops it; a dataset or a scene was cut short.
  if (live_source == nullptr) {
    ThrowIfStopped(std::to_string(tally.frames) + " of " + std::to_string(total_frames) + " frames run; " +
                   options->out + " holds their images and the summary of them");
  }
}

}  // namespace halfdr::cli
