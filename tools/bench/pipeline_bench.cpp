// Benchmarks of the half-DR pipeline (Google Benchmark; run them with `halfdr bench`), on
// frames of the paper scene rendered in-process at 640x480.
//
// BM_HiddenAreaFillBlend/mode/frame: hidden-area estimation plus the past-image fill and
//   the blend, one core. The frames span the orbit so that the cost can be read against the
//   arm's area (counter arm_pixels).
// BM_LiteralPaperJ/frame: the reference for the speed-up: the paper's J (eq. 4, 5) evaluated
//   at every pixel of the side row for every center arm pixel, with the same rules, then
//   the same fill and blend.
// BM_ArmArea/frame: the arm area of the three cameras rasterized with OSMesa.
// BM_PipelineOnRig/rig/frame: the whole pipeline (HalfDrPipeline::Process, zero-crossing)
//   on a frame rendered with one of the rigs of scenes/rigs: 0 the paper's (served as it
//   is), 1 misaligned, 2 toed in and raised, 3 with lenses (served rectified); the ratio of
//   a rectified rig's time to rig 0's is the cost of rectification.
// BM_PipelineBeyondPaper/memory/colors/side_depth/xtion: the whole pipeline with the parts
//   beyond the paper on and off.
// BM_MemoryAndColors: the memory's update and the color transfer inside the whole pipeline,
//   by the pipeline's own stage timers.
// BM_MemoryObserveCenter/baseline: the background memory's pass over the center view
//   (640x480, an arm in a quarter of it, the memory settled), in the processor's vector
//   build (0) or the baseline's (1, HALFDR_SIMD=baseline).

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>

#include "halfdr/common/benchmark_main.h"
#include "halfdr/method/background_memory.h"
#include "halfdr/robot/arm_area.h"
#include "halfdr/method/half_dr.h"
#include "halfdr/method/hidden_area.h"
#include "halfdr/sim/render/simulator_frame_source.h"
#include "halfdr/sim/sensor/sensor_model.h"

namespace halfdr {
namespace {

struct Prepared {
  HiddenAreaInput input;
  cv::Mat center_bgr;
  cv::Mat past_bgr;
  int arm_pixels = 0;
  TriangleMesh arm_W;
};

const sim::Scene& PaperScene() {
  static const sim::Scene scene = sim::Scene::Load(std::filesystem::path(HALFDR_SOURCE_DIR) / "scenes/paper_debris.yaml");
  return scene;
}

// The inputs of the hidden-area stage for one frame, computed once.
const Prepared& Frame(int index) {
  static std::map<int, Prepared> cache;
  auto found = cache.find(index);
  if (found != cache.end()) return found->second;
  const sim::Scene& scene = PaperScene();
  sim::SimulatorFrameSource source(scene, index, index + 1);
  Triplet triplet;
  source.Next(&triplet);
  Prepared p;
  p.arm_W = scene.robot.PosedMesh(scene.robot.ForwardKinematics(triplet.q, scene.X_WBase));
  auto rasterizer = MakeOsMesaRasterizer();
  PerCamera<ArmArea> areas;
  for (CameraRole role : kCameraRoles) rasterizer->Rasterize(scene.rig.camera(role), p.arm_W, &areas[role]);
  p.input.center_arm_mask = areas.center().mask;
  p.input.center_arm_depth_m = areas.center().depth_m;
  p.input.center_depth_mm = triplet.views.center().depth_mm;
  p.input.focal_px = scene.rig.center().intrinsics().fx;
  p.input.left = {triplet.views.left().color_bgr.clone(), triplet.views.left().depth_mm.clone(), areas.left().mask, 0.2};
  p.input.right = {triplet.views.right().color_bgr.clone(), triplet.views.right().depth_mm.clone(), areas.right().mask, 0.2};
  p.center_bgr = triplet.views.center().color_bgr.clone();
  p.past_bgr = source.PastView().color_bgr.clone();
  p.arm_pixels = cv::countNonZero(areas.center().mask);
  return cache.emplace(index, std::move(p)).first->second;
}

void BM_HiddenAreaFillBlend(benchmark::State& state) {
  const Prepared& p = Frame(static_cast<int>(state.range(1)));
  HiddenAreaParams params;
  params.mode = state.range(0) == 0 ? HiddenAreaMode::kZeroCrossing : HiddenAreaMode::kPaper;
  HiddenArea out;
  cv::Mat half_dr;
  for (auto _ : state) {
    EstimateHiddenArea(p.input, params, &out);
    FillAndBlend(p.center_bgr, p.input.center_arm_mask, p.past_bgr, 0.5, &out, &half_dr);
    benchmark::DoNotOptimize(half_dr.data);
  }
  state.counters["arm_pixels"] = p.arm_pixels;
  state.SetLabel(ToString(params.mode));
}

// The literal reference: J at every pixel i of the side row for every arm pixel.
void LiteralPaperJ(const Prepared& p, const HiddenAreaParams& params, HiddenArea* out) {
  const cv::Mat& mask = p.input.center_arm_mask;
  const int w = mask.cols;
  out->cover_class = cv::Mat::zeros(mask.size(), CV_8UC1);
  out->cover_bgr = cv::Mat::zeros(mask.size(), CV_8UC3);
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < w; ++u) {
      if (mask.at<std::uint8_t>(v, u) == 0) continue;
      const double arm_mm = 1e3 * p.input.center_arm_depth_m.at<float>(v, u);
      bool found = false;
      for (int side = 0; side < 2 && !found; ++side) {
        const SideImages& s = side == 0 ? p.input.left : p.input.right;
        const int sign = side == 0 ? 1 : -1;
        const double fb = p.input.focal_px * s.baseline_m * 1e3;
        std::vector<double> J(static_cast<std::size_t>(w), std::numeric_limits<double>::infinity());
        for (int i = 0; i < w; ++i) {
          const int delta = sign * (i - u);
          const std::uint16_t z = s.depth_mm.at<std::uint16_t>(v, i);
          if (delta <= 0 || z == 0 || s.arm_mask.at<std::uint8_t>(v, i) != 0) continue;
          if (delta >= fb / arm_mm || (params.max_depth_m > 0 && delta <= fb / (1e3 * params.max_depth_m))) continue;
          J[static_cast<std::size_t>(i)] = std::abs(fb / z - delta);
        }
        int best = -1;
        for (int i = 0; i < w; ++i) {
          if (J[static_cast<std::size_t>(i)] < params.max_e_px &&
              (best < 0 || sign * (i - u) > sign * (best - u))) {
            best = i;
          }
        }
        if (best < 0) continue;
        found = true;
        out->cover_class.at<std::uint8_t>(v, u) = 1;
        out->cover_bgr.at<cv::Vec3b>(v, u) = s.color_bgr.at<cv::Vec3b>(v, best);
      }
      if (!found) out->cover_class.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(CoverClass::kPast);
    }
  }
}

void BM_LiteralPaperJ(benchmark::State& state) {
  const Prepared& p = Frame(static_cast<int>(state.range(0)));
  HiddenAreaParams params;
  params.mode = HiddenAreaMode::kPaper;
  HiddenArea out;
  cv::Mat half_dr;
  for (auto _ : state) {
    LiteralPaperJ(p, params, &out);
    FillAndBlend(p.center_bgr, p.input.center_arm_mask, p.past_bgr, 0.5, &out, &half_dr);
    benchmark::DoNotOptimize(half_dr.data);
  }
  state.counters["arm_pixels"] = p.arm_pixels;
}

void BM_ArmArea(benchmark::State& state) {
  const Prepared& p = Frame(static_cast<int>(state.range(0)));
  auto rasterizer = MakeOsMesaRasterizer();
  ArmArea area;
  for (auto _ : state) {
    for (CameraRole role : kCameraRoles) rasterizer->Rasterize(PaperScene().rig.camera(role), p.arm_W, &area);
    benchmark::DoNotOptimize(area.mask.data);
  }
  state.counters["arm_pixels"] = p.arm_pixels;
}

const char* const kBenchRigs[] = {"paper_rig", "misaligned_rig", "toed_in_rig", "distorted_rig"};

void BM_PipelineOnRig(benchmark::State& state) {
  const int rig = static_cast<int>(state.range(0));
  const int index = static_cast<int>(state.range(1));
  sim::Scene scene = PaperScene();
  scene.rig = Rig::Load(std::filesystem::path(HALFDR_SOURCE_DIR) / "scenes/rigs" /
                        (std::string(kBenchRigs[rig]) + ".yaml"));
  sim::SimulatorFrameSource source(scene, index, index + 1);
  Triplet triplet;
  source.Next(&triplet);
  const RgbdView past = source.PastView();
  HalfDrPipeline pipeline(scene.rig, &scene.robot, scene.X_WBase, HalfDrParams{});
  HalfDrResult result;
  for (auto _ : state) {
    pipeline.Process(triplet, past, &result);
    benchmark::DoNotOptimize(result.half_dr_bgr.data);
  }
  state.counters["rectified"] = pipeline.rectification().service == RigService::kRectified ? 1 : 0;
}

// Orbit frames 130 and 131 of a scene, which the benchmarks below take in turn so that the
// memory sees the arm move, and its past view.
struct TwoFrames {
  std::array<Triplet, 2> triplets;
  RgbdView past;
  explicit TwoFrames(const sim::Scene& scene) {
    sim::SimulatorFrameSource source(scene, 130, 132);
    source.Next(&triplets[0]);
    source.Next(&triplets[1]);
    past = source.PastView();
  }
};

// The whole frame on the paper rig with the parts beyond the paper on and off: memory
// (0, 1, with its steady covers and side matches), color transfer (0, 1) and the side
// depths' preparation (0, 1), with perfect (0) or xtion (1) sensors. The frames alternate
// between two orbit frames so that the memory sees the arm move.
void BM_PipelineBeyondPaper(benchmark::State& state) {
  static const sim::Scene xtion = [] {
    sim::Scene scene = PaperScene();
    scene.sensor = sim::SensorPreset("xtion");
    return scene;
  }();
  const sim::Scene& scene = state.range(3) != 0 ? xtion : PaperScene();
  TwoFrames frames(scene);
  std::array<Triplet, 2>& triplets = frames.triplets;
  const RgbdView& past = frames.past;
  HalfDrParams params;
  params.memory.enabled = state.range(0) != 0;
  params.colors.enabled = state.range(1) != 0;
  if (state.range(2) == 0) {
    params.hidden.smooth_depth = 0;
    params.hidden.close_gap_px = 0;
    params.hidden.shadow_fill_px = 0;
  }
  HalfDrPipeline pipeline(scene.rig, &scene.robot, scene.X_WBase, params);
  HalfDrResult result;
  std::int64_t k = 0;
  double hidden_ms = 0;
  for (auto _ : state) {
    Triplet& triplet = triplets[static_cast<std::size_t>(k % 2)];
    triplet.timestamp_us = k * 33333;  // time goes on
    ++k;
    pipeline.Process(triplet, past, &result);
    hidden_ms += result.times.hidden_area_ms;
    benchmark::DoNotOptimize(result.half_dr_bgr.data);
  }
  state.counters["memory_ms"] = result.times.memory_ms;
  state.counters["color_ms"] = result.times.color_ms;
  state.counters["hidden_ms"] = k > 0 ? hidden_ms / static_cast<double>(k) : 0.0;
}

// The background memory's update and the color transfer of a frame, as `halfdr run` times
// them (StageTimes::memory_ms + color_ms): the whole pipeline runs on the paper scene
// (TwoFrames, the default parameters), and only those two stages' time is counted.
void BM_MemoryAndColors(benchmark::State& state) {
  TwoFrames frames(PaperScene());
  const sim::Scene& scene = PaperScene();
  HalfDrPipeline pipeline(scene.rig, &scene.robot, scene.X_WBase, HalfDrParams{});
  HalfDrResult result;
  std::int64_t k = 0;
  double memory_ms = 0, color_ms = 0, arm_area_ms = 0;
  for (auto _ : state) {
    Triplet& triplet = frames.triplets[static_cast<std::size_t>(k % 2)];
    triplet.timestamp_us = k * 33333;
    ++k;
    pipeline.Process(triplet, frames.past, &result);
    state.SetIterationTime(1e-3 * (result.times.memory_ms + result.times.color_ms));
    memory_ms += result.times.memory_ms;
    color_ms += result.times.color_ms;
    arm_area_ms += result.times.arm_area_ms;
    benchmark::DoNotOptimize(result.half_dr_bgr.data);
  }
  // Each stage's share, per frame.
  state.counters["memory_ms"] = k > 0 ? memory_ms / static_cast<double>(k) : 0.0;
  state.counters["color_ms"] = k > 0 ? color_ms / static_cast<double>(k) : 0.0;
  // The arm area stage as the pipeline times it (posing the mesh, the three views, their
  // margins and the foreground test), beside BM_ArmArea's rasterizing alone.
  state.counters["arm_area_ms"] = k > 0 ? arm_area_ms / static_cast<double>(k) : 0.0;
}

// The whole frame on the paper scene (TwoFrames, perfect sensors, the
// past view with its depth) with the visibility test off (0) and on (1); the counter
// hidden_fill_ms is the hidden area (the test included) plus the fill and blend, per frame.
void BM_Visibility(benchmark::State& state) {
  TwoFrames frames(PaperScene());
  std::array<Triplet, 2>& triplets = frames.triplets;
  const RgbdView& past = frames.past;
  HalfDrParams params;
  params.visibility.enabled = state.range(0) != 0;
  HalfDrPipeline pipeline(PaperScene().rig, &PaperScene().robot, PaperScene().X_WBase, params);
  HalfDrResult result;
  std::int64_t k = 0;
  double hidden_fill_ms = 0;
  std::int64_t rejected = 0;
  for (auto _ : state) {
    Triplet& triplet = triplets[static_cast<std::size_t>(k % 2)];
    triplet.timestamp_us = k * 33333;
    ++k;
    pipeline.Process(triplet, past, &result);
    hidden_fill_ms += result.times.hidden_area_ms + result.times.fill_blend_ms;
    rejected += result.rejected_behind_px;
    benchmark::DoNotOptimize(result.half_dr_bgr.data);
  }
  state.counters["hidden_fill_ms"] = k > 0 ? hidden_fill_ms / static_cast<double>(k) : 0.0;
  state.counters["rejected_px"] = k > 0 ? static_cast<double>(rejected) / static_cast<double>(k) : 0.0;
}

void BM_MemoryObserveCenter(benchmark::State& state) {
  if (state.range(0) != 0) {
    ::setenv("HALFDR_SIMD", "baseline", 1);
  } else {
    ::unsetenv("HALFDR_SIMD");
  }
  const cv::Size size(640, 480);
  cv::Mat color(size, CV_8UC3), depth(size, CV_16UC1), arm = cv::Mat::zeros(size, CV_8UC1);
  cv::randu(color, 0, 256);
  cv::randu(depth, 500, 3000);
  arm(cv::Rect(200, 120, 320, 240)).setTo(255);
  BackgroundMemory memory;
  memory.Reset(color, cv::Mat(), size);
  double t = 0;
  for (int k = 0; k < 10; ++k) memory.ObserveCenter(color, depth, arm, t += 0.033);  // settled
  for (auto _ : state) {
    memory.ObserveCenter(color, depth, arm, t += 0.033);
    benchmark::ClobberMemory();
  }
  ::unsetenv("HALFDR_SIMD");
}

// Frames along the orbit: at rest (0), swinging (40, 75), at the debris (135), lifting (200).
void Frames(benchmark::internal::Benchmark* b, bool with_mode) {
  for (int frame : {0, 40, 75, 135, 200}) {
    if (with_mode) {
      b->Args({0, frame});
      b->Args({1, frame});
    } else {
      b->Arg(frame);
    }
  }
}

BENCHMARK(BM_HiddenAreaFillBlend)->ArgNames({"paper_mode", "frame"})->Apply([](auto* b) { Frames(b, true); })->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LiteralPaperJ)->ArgName("frame")->Arg(135)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArmArea)->ArgName("frame")->Arg(135)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineBeyondPaper)
    ->ArgNames({"memory", "colors", "side_depth", "xtion"})
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Visibility)->ArgName("visibility")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemoryAndColors)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MemoryObserveCenter)->ArgName("baseline")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineOnRig)
    ->ArgNames({"rig", "frame"})
    ->ArgsProduct({{0, 1, 2, 3}, {135}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace halfdr

HALFDR_BENCHMARK_MAIN()
