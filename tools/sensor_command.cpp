// halfdr sensor check: a sensor model's depth beside the published measurements of real
// Kinect-class sensors (halfdr/sim/sensor/fidelity.h; docs/method.md#sensor-fidelity).

#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_checks.h"
#include "commands.h"
#include "frame_range.h"
#include "halfdr/common/files.h"
#include "halfdr/common/error.h"
#include "halfdr/common/version.h"
#include "halfdr/geometry/rig.h"
#include "halfdr/sim/render/simulator.h"
#include "halfdr/sim/scene/scene.h"
#include "halfdr/sim/sensor/fidelity.h"

namespace halfdr::cli {

namespace {

struct SensorCheckOptions {
  std::string sensor = "xtion";
  std::string rig;
  std::string scene;
  std::string scene_frames = "0:10";
  std::uint64_t seed = 1;
  int frames = 2;
  std::string json;
};

std::string Percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100 * fraction);
  return text;
}

void PrintPlanes(const char* title, const std::vector<sim::PlaneFigures>& planes, bool by_angle) {
  std::printf("\n%s\n%-10s %9s %10s %6s %9s %8s %10s\n", title, by_angle ? "angle" : "depth", "sigma mm", "Nguyen mm",
              "ratio", "no depth", "step mm", "1/8-px mm");
  for (const sim::PlaneFigures& p : planes) {
    char at[32];
    if (by_angle) {
      std::snprintf(at, sizeof at, "%.0f deg", p.angle_deg);
    } else {
      std::snprintf(at, sizeof at, "%.2f m", p.depth_m);
    }
    std::printf("%-10s %9.2f %10.2f %6.2f %9s", at, p.sigma_mm, p.published_mm, p.ratio(), Percent(p.no_depth).c_str());
    if (!by_angle) std::printf(" %8.0f %10.2f", p.step_mm, p.expected_step_mm);
    std::printf("\n");
  }
}

void RunSensorCheck(const SensorCheckOptions& o) {
  const sim::SensorModel model = sim::SensorPreset(o.sensor);
  std::optional<sim::Scene> scene;
  if (!o.scene.empty()) scene.emplace(sim::Scene::Load(o.scene));
  if (scene && !o.rig.empty()) throw InputError("sensor check: give --rig or --scene (whose rig is used), not both");
  const Rig rig = scene ? scene->rig : Rig::Load(o.rig.empty() ? DataPath("scenes/rigs/paper_rig.yaml") : std::filesystem::path(o.rig));
  const CameraIntrinsics& camera = rig.center().intrinsics();
  // The scene's frames, checked before the planes are measured.
  sim::FrameRange range;
  if (scene) {
    try {
      range = ParseFrames(o.scene_frames, scene->orbit.num_frames());
    } catch (const InputError& e) {
      std::string message = e.what();
      if (message.rfind("--frames", 0) == 0) message.replace(0, 8, "--scene-frames");
      throw InputError(message);
    }
  }

  const sim::FidelityReport report = sim::CheckFidelity(model, camera, o.seed, o.frames);
  nlohmann::ordered_json json = report.ToJson();
  json["composition"] = sim::ToString(model.noise.composition);
  json["seed"] = o.seed;
  json["frames"] = o.frames;
  StampVersion(&json);
  std::printf("sensor %s (parts %s), the center camera's fx %.1f px, seed %llu; the model's total depth sigma beside "
              "Nguyen et al. 2012's (measured on a real sensor)\n",
              model.name.c_str(), sim::ToString(model.noise.composition), camera.fx,
              static_cast<unsigned long long>(o.seed));
  PrintPlanes("frontal planes", report.frontal, false);
  PrintPlanes("planes at 1.5 m, tilted about the vertical axis", report.tilted, true);
  std::printf("\na board 0.5 m before a wall: no depth\n%-10s %22s %14s\n", "depth", "within 2 px of its edge", "inside");
  for (const sim::EdgeFigures& e : report.edges) {
    std::printf("%-10.2f %22s %14s\n", e.depth_m, Percent(e.edge_no_depth).c_str(), Percent(e.interior_no_depth).c_str());
  }

  if (scene) {
    // The scene's center sensor, perfect, through the model: its smooth surfaces by depth.
    sim::Scene perfect = *scene;
    perfect.sensor = sim::SensorPreset("perfect");
    sim::Simulator simulator(perfect);
    std::vector<cv::Mat> depths;
    for (int f = range.begin; f < range.end; ++f) depths.push_back(simulator.Render(f).views.center().depth_mm.clone());
    std::vector<double> edges;
    for (int i = 0; i <= 6; ++i) edges.push_back(1.1 + 0.2 * i);
    const std::vector<sim::DepthBin> bins = sim::CheckSurfaceFidelity(model, camera, scene->seed, depths, edges);
    std::printf("\nscene \"%s\", frames %d:%d, the center sensor's smooth surfaces\n%-12s %9s %9s %10s %6s\n",
                scene->name.c_str(), range.begin, range.end, "depth", "pixels", "sigma mm", "Nguyen mm", "ratio");
    json["scene"] = {{"name", scene->name}, {"frames", std::to_string(range.begin) + ":" + std::to_string(range.end)},
                     {"bins", nlohmann::ordered_json::array()}};
    for (const sim::DepthBin& b : bins) {
      const sim::SurfaceSigma& s = b.figures;
      const double ratio = s.published_mm > 0 ? s.sigma_mm / s.published_mm : 0;
      std::printf("%.1f-%.1f m %9d %9.2f %10.2f %6.2f\n", b.from_m, b.to_m, s.measured, s.sigma_mm, s.published_mm, ratio);
      json["scene"]["bins"].push_back({{"from_m", b.from_m}, {"to_m", b.to_m}, {"pixels", s.pixels}, {"measured", s.measured},
                                       {"sigma_mm", s.sigma_mm}, {"nguyen_mm", s.published_mm}, {"ratio", ratio},
                                       {"no_depth", s.no_depth}});
    }
  }
  if (!o.json.empty()) {
    WriteTextFile(o.json, json.dump(2) + "\n");
    std::printf("\nwrote %s\n", o.json.c_str());
  }
}

}  // namespace

void AddSensorCommand(CLI::App& app) {
  auto options = std::make_shared<SensorCheckOptions>();
  CLI::App* sensor = app.add_subcommand("sensor", "Sensor models against the published measurements of real sensors");
  sensor->require_subcommand(1);
  CLI::App* check = sensor->add_subcommand(
      "check", "Planes at 0.8 to 3.5 m, frontal and tilted, through a sensor model: its total depth sigma beside "
               "Nguyen et al.'s, the pixels without depth, the depth step");
  check->add_option("--sensor", options->sensor, "The sensor preset")
      ->capture_default_str()
      ->check(CLI::IsMember(sim::SensorPresets()));
  check->add_option("--rig", options->rig, "A rig file whose center camera sees the planes (default the paper rig)");
  check->add_option("--scene", options->scene, "Also measure this scene's smooth surfaces (its center sensor, its rig)");
  check->add_option("--scene-frames", options->scene_frames, "With --scene: the frames, A:B")->capture_default_str();
  check->add_option("--seed", options->seed, "The noise seed of the planes")->capture_default_str();
  check->add_option("--frames", options->frames, "Frames of noise draws per plane (the tilted planes take 4 times as many)")
      ->capture_default_str()
      ->check(InRange(1, 100, true));
  check->add_option("--json", options->json, "Write the figures to this JSON file");
  check->callback([options] { RunSensorCheck(*options); });
}

}  // namespace halfdr::cli
