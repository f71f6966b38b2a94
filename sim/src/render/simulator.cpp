#include "halfdr/sim/render/simulator.h"

#include "halfdr/sim/sensor/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "camera_rays.h"
#include "embree_scene.h"
#include "shading.h"
#include "tile_tracer.h"
#include "halfdr/common/error.h"

namespace halfdr::sim {

struct Simulator::Impl {
  const Scene& scene;
  RayScene statics;
  RayScene arm{/*dynamic=*/true};
  std::vector<Surface> static_surfaces;
  std::vector<Surface> arm_surfaces;
  std::vector<int> arm_links;             // arm geometry id -> link index
  std::vector<unsigned> debris_geometry;  // debris index -> static geometry id
  Material default_material;
  TriangleMesh arm_W;                     // the posed arm, for its bounding boxes
  std::unique_ptr<PhysicsWorld> physics;
  int physics_frame = -1;                 // the frame the physics state is at
  // The arm-free views of the last full render and the distance t of each pixel's static
  // hit (+inf for none), valid while nothing static moves.
  PerCamera<View> cached_views;
  PerCamera<cv::Mat> cached_t;
  bool cache_valid = false;
  std::vector<Cuboid> placed_debris;  // the debris poses the static scene holds
  std::vector<TriangleMesh> static_meshes;  // per static surface, in W (lighting changes)
  Shader shader;
  PerCamera<double> frame_offsets{};  // per CameraRole, the sensor's frame time after the frame's
  PerCamera<std::optional<CameraRays>> camera_rays;  // per camera of the rig, its primary rays

  // One camera's views, arm mask and (center) ground truth of the frame.
  void RenderCamera(CameraRole role, bool from_cache, SimulatedFrame* frame);

  explicit Impl(const Scene& s)
      : scene(s), shader(s), frame_offsets(FrameOffsets(s.sensor, s.seed, s.orbit.rate_hz())) {
    for (CameraRole role : kCameraRoles) {
      if (s.rig.has(role)) camera_rays[role].emplace(s.rig.camera(role));
    }
  }

  const Material& MaterialAt(int index) const {
    return index >= 0 && index < static_cast<int>(scene.materials.size()) ? scene.materials[index] : default_material;
  }

  // A lighting change: every surface's light tables again, and no cached views.
  void SetLightScale(float scale) {
    if (scale == shader.light_scale()) return;
    shader.set_light_scale(scale);
    cache_valid = false;
    for (std::size_t g = 0; g < static_surfaces.size(); ++g) {
      shader.ComputeTriangleTables(&static_surfaces[g], static_meshes[g]);
    }
  }

  void AddStatic(const TriangleMesh& mesh_W, Surface surface) {
    statics.AddMesh(mesh_W);
    static_meshes.push_back(mesh_W);
    shader.ComputeTriangleTables(&surface, mesh_W);
    static_surfaces.push_back(std::move(surface));
  }

  void BuildStatics(std::map<std::uint16_t, std::string>* labels) {
    std::uint16_t next = 1;
    if (scene.floor_material) {
      const float h = static_cast<float>(scene.floor_half_size_m);
      TriangleMesh floor;
      floor.vertices = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
      floor.triangles = {{0, 1, 2}, {0, 2, 3}};
      AddStatic(floor, MakeSurface(SurfaceKind::kFloor, next, MaterialAt(*scene.floor_material)));
      (*labels)[next++] = "floor";
    } else {
      next = 2;  // label 1 stays the floor's
    }
    for (const StaticBody& body : scene.bodies) {
      Surface surface = MakeSurface(body.box_size_m ? SurfaceKind::kBox : SurfaceKind::kMesh, next,
                                    MaterialAt(body.material));
      surface.X_OW = body.X_WO.inverse().cast<float>();
      if (body.box_size_m) surface.half_size = (*body.box_size_m / 2).cast<float>();
      AddStatic(body.box_size_m ? BoxMesh(*body.box_size_m).Transformed(body.X_WO) : body.mesh.Transformed(body.X_WO),
                std::move(surface));
      (*labels)[next++] = body.name;
    }
    placed_debris = scene.debris;
    for (const Cuboid& block : scene.debris) {
      Surface surface = MakeSurface(SurfaceKind::kBox, next, MaterialAt(scene.debris_material));
      surface.X_OW = block.X_WO.inverse().cast<float>();
      surface.half_size = (block.size_m / 2).cast<float>();
      debris_geometry.push_back(static_cast<unsigned>(static_surfaces.size()));
      AddStatic(BoxMesh(block.size_m).Transformed(block.X_WO), std::move(surface));
      (*labels)[next++] = block.name;
    }
    statics.Commit();
  }

  void BuildArm(std::map<std::uint16_t, std::string>* labels) {
    const std::vector<Eigen::Isometry3d> X_WL =
        scene.robot.ForwardKinematics(scene.orbit.RobotPositions(scene.robot, scene.orbit.start_s()), scene.X_WBase);
    for (std::size_t i = 0; i < scene.robot.links().size(); ++i) {
      const Link& link = scene.robot.links()[i];
      const auto label = static_cast<std::uint16_t>(kArmLabelBase + i);
      (*labels)[label] = link.name;
      if (link.mesh.triangles.empty()) continue;
      arm.AddMesh(link.mesh.Transformed(X_WL[i]));
      arm_links.push_back(static_cast<int>(i));
      arm_surfaces.push_back(MakeSurface(SurfaceKind::kArm, label, MaterialAt(scene.arm_material)));
    }
    arm.Commit();
  }

  void PoseArm(const std::vector<Eigen::Isometry3d>& X_WL) {
    arm_W = TriangleMesh{};
    for (std::size_t g = 0; g < arm_links.size(); ++g) {
      const TriangleMesh posed = scene.robot.links()[arm_links[g]].mesh.Transformed(X_WL[arm_links[g]]);
      arm.UpdateVertices(static_cast<unsigned>(g), posed);
      shader.ComputeTriangleTables(&arm_surfaces[g], posed);
      arm_W.Append(posed);
    }
    arm.Commit();
  }

  void PlaceDebris(const std::vector<Cuboid>& debris) {
    placed_debris = debris;
    cache_valid = false;
    for (std::size_t i = 0; i < debris.size(); ++i) {
      const TriangleMesh mesh_W = BoxMesh(debris[i].size_m).Transformed(debris[i].X_WO);
      statics.UpdateVertices(debris_geometry[i], mesh_W);
      static_meshes[debris_geometry[i]] = mesh_W;
      Surface& surface = static_surfaces[debris_geometry[i]];
      surface.X_OW = debris[i].X_WO.inverse().cast<float>();
      shader.ComputeTriangleTables(&surface, mesh_W);
    }
    statics.Commit();
  }
};

namespace {

bool SamePoses(const std::vector<Cuboid>& a, const std::vector<Cuboid>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i].X_WO.matrix() == b[i].X_WO.matrix())) return false;
  }
  return true;
}

}  // namespace

Simulator::Simulator(const Scene& scene, SimulatorOptions options)
    : scene_(scene), options_(options), impl_(std::make_unique<Impl>(scene)) {
  impl_->BuildStatics(&labels_);
  impl_->BuildArm(&labels_);
  // The past image: the arm-free center view before anything moves.
  SimulatedFrame frame;
  Render(0, &frame);
  past_view_ = frame.arm_free[CameraRole::kCenter];
  past_truth_.color_bgr = past_view_.color_bgr.clone();
  past_truth_.depth_mm = past_view_.depth_mm.clone();
  past_truth_.label = past_view_.label.clone();
  // The past image is a sensor's image too (frame -1 of its noise); the other sensors'
  // projectors were on.
  if (scene_.sensor.noise.any()) {
    past_view_.color_bgr = past_view_.color_bgr.clone();
    past_view_.depth_mm = past_view_.depth_mm.clone();
    SensorImages images;
    images.deliver = {false, true, false};
    for (CameraRole role : kCameraRoles) {
      images.camera[role] = &scene_.rig.camera(role);
      images.depth_mm[role] = role == CameraRole::kCenter ? &past_view_.depth_mm : &frame.arm_free[role].depth_mm;
    }
    images.color_bgr.center() = &past_view_.color_bgr;
    ApplySensorNoise(scene_.sensor.noise, scene_.seed, -1, images);
  }
}

Simulator::~Simulator() = default;

SimulatedFrame Simulator::Render(int index) {
  SimulatedFrame frame;
  Render(index, &frame);
  return frame;
}

void Simulator::Render(int index, SimulatedFrame* frame_out) {
  HALFDR_CHECK(index >= 0 && index < num_frames() && frame_out != nullptr);
  Impl& s = *impl_;
  SimulatedFrame& frame = *frame_out;
  frame.index = index;
  frame.t_s = scene_.orbit.FrameTime(index);
  frame.timestamp_us = std::llround(frame.t_s * 1e6);
  frame.q = scene_.orbit.RobotPositions(scene_.robot, frame.t_s);
  const std::vector<Eigen::Isometry3d> X_WL = scene_.robot.ForwardKinematicsUnchecked(frame.q, scene_.X_WBase);

  // Physics: the arm's contacts, and in push mode the debris it moved.
  if (!s.physics || (scene_.arm_physics == ArmPhysics::kPush && index < s.physics_frame)) {
    s.physics = std::make_unique<PhysicsWorld>(scene_.StaticBoxes(), scene_.debris, scene_.robot);
    s.physics_frame = -1;
  }
  if (scene_.arm_physics == ArmPhysics::kPush) {
    for (int f = s.physics_frame + 1; f <= index; ++f) {
      const double t = scene_.orbit.FrameTime(f);
      const auto X = scene_.robot.ForwardKinematicsUnchecked(scene_.orbit.RobotPositions(scene_.robot, t), scene_.X_WBase);
      s.physics->Advance(X, f == 0 ? 0.0 : 1.0 / scene_.orbit.rate_hz());
    }
    s.physics_frame = index;
    frame.debris = s.physics->Debris();
    if (!SamePoses(frame.debris, s.placed_debris)) s.PlaceDebris(frame.debris);
  } else {
    frame.debris = scene_.debris;
  }
  frame.contacts = s.physics->ArmContacts(X_WL);
  s.SetLightScale(scene_.LightScale(frame.t_s));

  // Without shadows the arm-free views change only when debris moves: they are kept from
  // the last full render, and only the pixels the arm can cover are traced again.
  const bool from_cache = s.cache_valid && !scene_.shadows && options_.reuse_static_views;
  // Unsynchronized sensors see the arm where it is at their own frame's time; the center's
  // is the frame's time, which the joint angles and the ground truth belong to.
  std::optional<double> posed_offset;
  for (CameraRole role : kCameraRoles) {
    const double offset = s.frame_offsets[role];
    if (posed_offset != offset) {
      s.PoseArm(offset == 0 ? X_WL
                            : scene_.robot.ForwardKinematicsUnchecked(
                                  scene_.orbit.RobotPositions(scene_.robot, frame.t_s + offset), scene_.X_WBase));
      posed_offset = offset;
    }
    s.RenderCamera(role, from_cache, &frame);
  }
  s.cache_valid = !scene_.shadows;
  // What changed since the past image (nothing static moves before the physics or the light
  // does; the past image itself is being rendered while past_truth_ is empty).
  const bool static_changed = !SamePoses(frame.debris, scene_.debris) || scene_.LightScale(frame.t_s) != 1.0f;
  if (static_changed && !past_truth_.depth_mm.empty()) {
    ChangedRegion(past_truth_, frame.arm_free[CameraRole::kCenter], &frame.changed);
  } else {
    frame.changed.release();
  }
  // What the sensors make of it (the delivered views; the arm-free views' depths and the
  // ground truth stay exact).
  if (scene_.sensor.noise.any()) {
    SensorImages images;
    for (CameraRole role : kCameraRoles) {
      images.camera[role] = &scene_.rig.camera(role);
      images.depth_mm[role] = &frame.views[role].depth_mm;
      images.color_bgr[role] = &frame.views[role].color_bgr;
    }
    ApplySensorNoise(scene_.sensor.noise, scene_.seed, index, images);
  }
  // The arm-free views in each sensor's colors (its gains, not its per-pixel noise): the
  // cover is scored against the picture the center sensor shows around it. The cache and
  // the changed region above keep the exact colors; the past image (rendered while
  // past_truth_ is empty) takes the gains with its noise.
  if (scene_.sensor.noise.color_gain_sigma > 0 && !past_truth_.depth_mm.empty()) {
    for (CameraRole role : kCameraRoles) ApplyColorResponse(scene_.sensor.noise, scene_.seed, role, &frame.arm_free[role].color_bgr);
  }
}

void Simulator::Impl::RenderCamera(CameraRole role, bool from_cache, SimulatedFrame* frame) {
  const PinholeCamera& camera = scene.rig.camera(role);
  CameraTrace trace(*camera_rays[role]);
  trace.arm_box = ProjectedBox(camera, arm_W);
  trace.from_cache = from_cache;
  trace.center = role == CameraRole::kCenter;
  trace.min_depth_m = scene.sensor.min_depth_m;
  trace.max_depth_m = scene.sensor.max_depth_m;
  const int w = trace.rays.width;
  const int h = trace.rays.height;

  // create() keeps the buffers of a frame rendered before: no allocation per frame.
  View& view = frame->views[role];
  View& free = frame->arm_free[role];
  View& cached = cached_views[role];
  for (View* v : {&view, &free, &cached}) {
    v->color_bgr.create(h, w, CV_8UC3);
    v->depth_mm.create(h, w, CV_16UC1);
    v->label.create(h, w, CV_16UC1);
  }
  cached_t[role].create(h, w, CV_32FC1);
  cv::Mat& mask_image = frame->arm_mask[role];
  mask_image.create(h, w, CV_8UC1);
  if (trace.center) frame->truth_class.create(h, w, CV_8UC1);
  if (from_cache) {
    for (View* v : {&view, &free}) {
      cached.color_bgr.copyTo(v->color_bgr);
      cached.depth_mm.copyTo(v->depth_mm);
      cached.label.copyTo(v->label);
    }
    mask_image.setTo(0);
    if (trace.center) frame->truth_class.setTo(static_cast<int>(OcclusionClass::kNotArm));
  }
  trace.view_color = view.color_bgr.ptr<cv::Vec3b>();
  trace.view_depth = view.depth_mm.ptr<std::uint16_t>();
  trace.view_label = view.label.ptr<std::uint16_t>();
  trace.free_color = free.color_bgr.ptr<cv::Vec3b>();
  trace.free_depth = free.depth_mm.ptr<std::uint16_t>();
  trace.free_label = free.label.ptr<std::uint16_t>();
  trace.static_t = cached_t[role].ptr<float>();
  trace.mask = mask_image.ptr<std::uint8_t>();
  trace.truth = trace.center ? frame->truth_class.ptr<std::uint8_t>() : nullptr;

  // From the cache only the tiles the arm can cover need work.
  const PixelBox& arm_box = trace.arm_box;
  const int first_row = from_cache ? std::max(0, arm_box.v0 / kTile) : 0;
  const int end_row = from_cache ? std::max(first_row, arm_box.v1 / kTile + 1) : (h + kTile - 1) / kTile;
  const int first_column = from_cache ? std::max(0, arm_box.u0 / kTile * kTile) : 0;
  const int end_column = from_cache ? std::min(w, arm_box.u1 + 1) : w;
  if (from_cache && (arm_box.u1 < arm_box.u0 || arm.empty())) return;

  const TileTracer tracer{scene, statics, arm, static_surfaces, arm_surfaces, shader};
  tbb::parallel_for(tbb::blocked_range<int>(first_row, end_row), [&](const tbb::blocked_range<int>& tile_rows) {
    TileScratch scratch;
    for (int tile_row = tile_rows.begin(); tile_row != tile_rows.end(); ++tile_row) {
      for (int u0 = first_column; u0 < end_column; u0 += kTile) tracer.Trace(trace, u0, tile_row * kTile, &scratch);
    }
  });
  if (!from_cache) {
    free.color_bgr.copyTo(cached.color_bgr);
    free.depth_mm.copyTo(cached.depth_mm);
    free.label.copyTo(cached.label);
  }
}

}  // namespace halfdr::sim
