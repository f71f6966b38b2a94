// Benchmarks of the simulator (Google Benchmark; run them with `halfdr bench`).
//
// BM_RenderSet: one full set per frame of the paper scene at 640x480: the three views with
// the arm, the three arm-free views, and the ground truth of the center arm pixels; with
// and without the Xtion preset's sensor noise.
// BM_RawPacketTracing: the same primary rays (three cameras, one ray per pixel) traced with
// Embree's 16-wide packets against the same geometry in one scene, nothing else: the
// reference the renderer is compared with.

#include <benchmark/benchmark.h>

#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "../src/render/embree_scene.h"
#include "halfdr/common/benchmark_main.h"
#include "halfdr/sim/sensor/sensor_noise.h"
#include "halfdr/sim/render/simulator.h"

namespace halfdr::sim {
namespace {

const Scene& PaperScene() {
  static const Scene scene = Scene::Load(std::filesystem::path(HALFDR_SOURCE_DIR) / "scenes/paper_debris.yaml");
  return scene;
}

// Frames where the arm is in front of the debris, as in the paper's figures.
int BottomFrame(const Scene& scene) { return static_cast<int>(4.5 * scene.orbit.rate_hz()); }

// The paper scene with the Xtion preset (sensor_noise.h and the unsynchronized sensors).
const Scene& NoisyPaperScene() {
  static const Scene scene = [] {
    Scene s = PaperScene();
    s.sensor = SensorPreset("xtion");
    return s;
  }();
  return scene;
}

// range(0) = 1 keeps the arm-free views between frames (the default), 0 renders every
// pixel of every view again; range(1) = 1 adds the Xtion preset's noise.
void BM_RenderSet(benchmark::State& state) {
  const Scene& scene = state.range(1) != 0 ? NoisyPaperScene() : PaperScene();
  Simulator simulator(scene, SimulatorOptions{state.range(0) != 0});
  int frame = BottomFrame(scene) - 30;
  SimulatedFrame set;
  for (auto _ : state) {
    simulator.Render(frame, &set);
    benchmark::DoNotOptimize(set.truth_class.data);
    frame = frame + 1 < scene.orbit.num_frames() ? frame + 1 : 0;
  }
  state.counters["sets_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderSet)
    ->ArgNames({"reuse_static_views", "xtion_noise"})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The noise alone on one rendered set of the paper scene, by part: 0 all of the Xtion
// preset, 1 axial (Nguyen) and quantization, 2 lateral jitter, 3 projector shadows,
// 4 edge dropout, 5 interference, 6 color, 7 none (the benchmark's own copying of the
// six images, to subtract).
void BM_SensorNoise(benchmark::State& state) {
  const Scene& scene = PaperScene();
  Simulator simulator(scene);
  const SimulatedFrame perfect = simulator.Render(BottomFrame(scene));
  const SensorNoise xtion = XtionNoise();
  SensorNoise noise;
  switch (state.range(0)) {
    case 0: noise = xtion; break;
    case 1: noise.axial = xtion.axial; noise.disparity_step_px = xtion.disparity_step_px; break;
    case 2: noise.lateral_jitter = true; break;
    case 3: noise.projector_shadows = true; break;
    case 4: noise.edge_dropout = xtion.edge_dropout; break;
    case 5: noise.interference_dropout = xtion.interference_dropout; break;
    case 6: noise.color_noise_sigma = xtion.color_noise_sigma; noise.color_gain_sigma = xtion.color_gain_sigma; break;
    default: break;
  }
  PerCamera<cv::Mat> depth, color;
  int frame = 0;
  for (auto _ : state) {
    SensorImages images;
    for (CameraRole role : kCameraRoles) {
      perfect.views[role].depth_mm.copyTo(depth[role]);
      perfect.views[role].color_bgr.copyTo(color[role]);
      images.camera[role] = &scene.rig.camera(role);
      images.depth_mm[role] = &depth[role];
      images.color_bgr[role] = &color[role];
    }
    ApplySensorNoise(noise, scene.seed, frame++, images);
    benchmark::DoNotOptimize(depth.left().data);
  }
}
BENCHMARK(BM_SensorNoise)->ArgName("part")->DenseRange(0, 7)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RawPacketTracing(benchmark::State& state) {
  const Scene& scene = PaperScene();
  RayScene combined;
  if (scene.floor_material) {
    const float h = static_cast<float>(scene.floor_half_size_m);
    TriangleMesh floor;
    floor.vertices = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    floor.triangles = {{0, 1, 2}, {0, 2, 3}};
    combined.AddMesh(floor);
  }
  for (const StaticBody& body : scene.bodies) {
    combined.AddMesh(body.box_size_m ? BoxMesh(*body.box_size_m).Transformed(body.X_WO) : body.mesh.Transformed(body.X_WO));
  }
  for (const Cuboid& block : scene.debris) combined.AddMesh(BoxMesh(block.size_m).Transformed(block.X_WO));
  const double t = scene.orbit.FrameTime(BottomFrame(scene));
  const auto X_WL = scene.robot.ForwardKinematics(scene.orbit.RobotPositions(scene.robot, t), scene.X_WBase);
  for (std::size_t i = 0; i < X_WL.size(); ++i) {
    const TriangleMesh& mesh = scene.robot.links()[i].mesh;
    if (!mesh.triangles.empty()) combined.AddMesh(mesh.Transformed(X_WL[i]));
  }
  combined.Commit();

  // Both cores, rows of 4x4 tiles shared out as the renderer does.
  for (auto _ : state) {
    for (CameraRole role : kCameraRoles) {
      const PinholeCamera& camera = scene.rig.camera(role);
      const Eigen::Vector3f origin = camera.p_WCo().cast<float>();
      const Eigen::Matrix3f R_WC = camera.X_WC().linear().cast<float>();
      const CameraIntrinsics& k = camera.intrinsics();
      tbb::parallel_for(tbb::blocked_range<int>(0, camera.height() / 4), [&](const tbb::blocked_range<int>& rows) {
        alignas(64) RayHitPacket packet{};
        LaneMask valid;
        valid.fill(-1);
        for (int row = rows.begin(); row != rows.end(); ++row) {
          const int v0 = 4 * row;
          for (int u0 = 0; u0 < camera.width(); u0 += 4) {
            PrepareRayHits(&packet);
            for (int i = 0; i < kPacketSize; ++i) {
              const Eigen::Vector3f d = R_WC * Eigen::Vector3f(static_cast<float>((u0 + i % 4 - k.cx) / k.fx),
                                                               static_cast<float>((v0 + i / 4 - k.cy) / k.fy), 1.0f);
              SetRay(&packet.ray, i, origin, d, 0.0f, std::numeric_limits<float>::infinity());
            }
            combined.Intersect(valid, &packet);
            benchmark::DoNotOptimize(packet.hit.geomID[0]);
          }
        }
      });
    }
  }
  state.counters["sets_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawPacketTracing)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace halfdr::sim

HALFDR_BENCHMARK_MAIN()
