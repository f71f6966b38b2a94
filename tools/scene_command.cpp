// halfdr scene check: what a scene file sets up, after the debris has settled.

#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "halfdr/geometry.h"
#include "halfdr/sim/scene.h"

namespace halfdr::cli {

void AddSceneCommand(CLI::App& app) {
  CLI::App* scene_app = app.add_subcommand("scene", "Inspect scene files");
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
      std::printf("body   %-12s at (%.3f, %.3f, %.3f) m, %s\n", body.name.c_str(), p.x(), p.y(), p.z(),
                  body.box_size_m ? "box" : body.mesh_path.c_str());
    }
    const Eigen::Vector3d base = scene.X_WBase.translation();
    for (const sim::Cuboid& block : scene.debris) {
      const Eigen::Vector3d p = block.X_WO.translation();
      double nearest = INFINITY;
      for (CameraRole role : kCameraRoles) nearest = std::min(nearest, (p - scene.rig.camera(role).p_WCo()).norm());
      const Eigen::Vector3d rpy = RpyFromRotation(block.X_WO.linear());
      std::printf("debris %-12s at (%.3f, %.3f, %.3f) m, rpy (%.1f, %.1f, %.1f) deg, %.3f m from the robot's "
                  "axis, %.2f m from the nearest sensor\n",
                  block.name.c_str(), p.x(), p.y(), p.z(), RadToDeg(rpy.x()), RadToDeg(rpy.y()), RadToDeg(rpy.z()),
                  std::hypot(p.x() - base.x(), p.y() - base.y()), nearest);
    }
  });
}

}  // namespace halfdr::cli
