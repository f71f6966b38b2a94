// halfdr scene check: what a scene file sets up, after the debris has settled.
// halfdr scene generate / kinds: hard scenes from a kind and a seed.

#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "halfdr/common/format.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/sim/scene/scene.h"
#include "halfdr/sim/scene/scene_generator.h"

namespace halfdr::cli {

void AddSceneCommand(CLI::App& app) {
  CLI::App* scene_app = app.add_subcommand("scene", "Inspect and generate scene files");
  scene_app->require_subcommand(1);
  auto file = std::make_shared<std::string>();
  CLI::App* check = scene_app->add_subcommand(
      "check", "Load a scene, settle its debris and report bodies, debris, reach and sensor distances");
  check->add_option("file", *file, "Scene file")->required();
  check->callback([file] {
    const sim::Scene scene = sim::Scene::Load(*file);
    std::printf("scene \"%s\" (%s), seed %llu\n", scene.name.c_str(), file->c_str(),
                static_cast<unsigned long long>(scene.seed));
    std::printf("robot \"%s\", %d joints; orbit %d frames over %.2f s\n", scene.robot.name().c_str(),
                scene.robot.num_positions(), scene.orbit.num_frames(), scene.orbit.end_s() - scene.orbit.start_s());
    for (const sim::StaticBody& body : scene.bodies) {
      const Eigen::Vector3d p = body.X_WO.translation();
      std::printf("body   %-12s at (%s, %s, %s) m, %s\n", body.name.c_str(), FormatFixed(p.x(), 3).c_str(),
                  FormatFixed(p.y(), 3).c_str(), FormatFixed(p.z(), 3).c_str(),
                  body.box_size_m ? "box" : body.mesh_path.c_str());
    }
    const Eigen::Vector3d base = scene.X_WBase.translation();
    for (const sim::Cuboid& block : scene.debris) {
      const Eigen::Vector3d p = block.X_WO.translation();
      double nearest = INFINITY;
      for (CameraRole role : kCameraRoles) nearest = std::min(nearest, (p - scene.rig.camera(role).p_WCo()).norm());
      const Eigen::Vector3d rpy = RpyFromRotation(block.X_WO.linear());
      std::printf("debris %-12s at (%s, %s, %s) m, rpy (%s, %s, %s) deg, %.3f m from the robot's "
                  "axis, %.2f m from the nearest sensor\n",
                  block.name.c_str(), FormatFixed(p.x(), 3).c_str(), FormatFixed(p.y(), 3).c_str(),
                  FormatFixed(p.z(), 3).c_str(), FormatFixed(RadToDeg(rpy.x()), 1).c_str(),
                  FormatFixed(RadToDeg(rpy.y()), 1).c_str(), FormatFixed(RadToDeg(rpy.z()), 1).c_str(),
                  std::hypot(p.x() - base.x(), p.y() - base.y()), nearest);
    }
  });

  struct GenerateOptions {
    std::string kind;
    std::uint64_t seed = 1;
    std::string out;
  };
  auto generate_options = std::make_shared<GenerateOptions>();
  CLI::App* generate = scene_app->add_subcommand(
      "generate", "Write a scene that is hard for the method (a concave or cluttered layout) from a kind and a seed");
  generate->add_option("--kind", generate_options->kind, "What to build (halfdr scene kinds lists them)")->required();
  generate->add_option("--seed", generate_options->seed, "Varies sizes, positions and yaws")->capture_default_str();
  generate->add_option("--out", generate_options->out, "The scene file to write (meshes go beside it)")->required();
  generate->callback([generate_options] {
    const GenerateOptions& o = *generate_options;
    sim::SceneAssets assets;
    // Named in the shipped data, so that the scene keeps working wherever it is copied.
    assets.rig = "halfdr://scenes/rigs/paper_rig.yaml";
    assets.urdf = "halfdr://robots/hp3j/hp3j.urdf";
    assets.orbit = "halfdr://robots/hp3j/debris_removal_orbit.yaml";
    assets.texture = "halfdr://scenes/textures/brick_wall.png";
    const auto written = sim::GenerateScene(o.kind, o.seed, o.out, assets);
    // Loading it settles the debris and checks every path in it; a scene that does not load
    // is not left behind.
    sim::Scene scene;
    try {
      scene = sim::Scene::Load(o.out);
    } catch (...) {
      std::error_code ignored;
      for (const auto& path : written) std::filesystem::remove(path, ignored);
      throw;
    }
    for (const auto& path : written) std::printf("wrote %s\n", path.string().c_str());
    std::printf("scene \"%s\": %zu bodies, %zu debris blocks; %s\n", scene.name.c_str(), scene.bodies.size(),
                scene.debris.size(), sim::KindDescription(o.kind).c_str());
  });

  CLI::App* kinds = scene_app->add_subcommand("kinds", "List the kinds scene generate builds, with what makes each hard");
  kinds->callback([] {
    for (const std::string& kind : sim::SceneKinds()) std::printf("%-18s %s\n", kind.c_str(), sim::KindDescription(kind).c_str());
  });
}

}  // namespace halfdr::cli
