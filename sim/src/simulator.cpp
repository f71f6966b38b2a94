#include "halfdr/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "embree_scene.h"
#include "halfdr/error.h"

namespace halfdr::sim {

const char* ToString(OcclusionClass c) {
  switch (c) {
    case OcclusionClass::kNotArm:
      return "not_arm";
    case OcclusionClass::kLeftOnly:
      return "a_left_only";
    case OcclusionClass::kRightOnly:
      return "b_right_only";
    case OcclusionClass::kBoth:
      return "both";
    case OcclusionClass::kNeither:
      return "c_neither";
    case OcclusionClass::kNoBackground:
      return "no_background";
  }
  return "?";
}

namespace {

constexpr int kTile = 4;  // 4 x 4 pixels = one packet of 16 rays
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// Primary rays have a direction whose z in the camera frame is 1, so the ray parameter of
// a hit is its depth z (metres), not its range.
double DepthFromRayParameter(float t) { return static_cast<double>(t); }

enum class SurfaceKind { kFloor, kBox, kMesh, kArm };

// What a geometry id stands for.
struct Surface {
  SurfaceKind kind = SurfaceKind::kMesh;
  std::uint16_t label = 0;
  const Material* material = nullptr;
  Eigen::Isometry3f X_OW = Eigen::Isometry3f::Identity();  // boxes: world to body
  Eigen::Vector3f half_size = Eigen::Vector3f::Ones();     // boxes
};

Surface MakeSurface(SurfaceKind kind, std::uint16_t label, const Material& material) {
  Surface surface;
  surface.kind = kind;
  surface.label = label;
  surface.material = &material;
  return surface;
}

// Texture coordinates on a box face, the picture upright for a viewer facing the face:
// "up" is the body's z axis (its x axis on the top and bottom faces).
Eigen::Vector2f BoxFaceUv(const Eigen::Vector3f& p_O, const Eigen::Vector3f& half, Eigen::Vector2f* face_size) {
  const Eigen::Vector3f r = p_O.cwiseQuotient(half).cwiseAbs();
  int axis = 0;
  if (r.y() > r[axis]) axis = 1;
  if (r.z() > r[axis]) axis = 2;
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  n[axis] = p_O[axis] >= 0 ? 1.0f : -1.0f;
  const Eigen::Vector3f up = axis == 2 ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ();
  const Eigen::Vector3f right = up.cross(n);
  const float width = 2 * std::abs(right.dot(half));
  const float height = 2 * std::abs(up.dot(half));
  *face_size = Eigen::Vector2f(width, height);
  return {0.5f + right.dot(p_O) / width, 0.5f - up.dot(p_O) / height};
}

struct CameraRays {
  Eigen::Vector3f origin;
  Eigen::Matrix3f R_WC;
  float fx, fy, cx, cy;
  int width, height;
  explicit CameraRays(const PinholeCamera& camera)
      : origin(camera.p_WCo().cast<float>()),
        R_WC(camera.X_WC().linear().cast<float>()),
        fx(static_cast<float>(camera.intrinsics().fx)),
        fy(static_cast<float>(camera.intrinsics().fy)),
        cx(static_cast<float>(camera.intrinsics().cx)),
        cy(static_cast<float>(camera.intrinsics().cy)),
        width(camera.width()),
        height(camera.height()) {}
  Eigen::Vector3f Direction(int u, int v) const {
    return R_WC * Eigen::Vector3f((static_cast<float>(u) - cx) / fx, (static_cast<float>(v) - cy) / fy, 1.0f);
  }
};

struct PixelBox {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  // inclusive
  bool Overlaps(int u, int v) const { return u + kTile - 1 >= u0 && u <= u1 && v + kTile - 1 >= v0 && v <= v1; }
};

}  // namespace

struct Simulator::Impl {
  const Scene& scene;
  RayScene statics;
  RayScene arm{/*dynamic=*/true};
  std::vector<Surface> static_surfaces;
  std::vector<Surface> arm_surfaces;
  std::vector<int> arm_links;           // arm geometry id -> link index
  std::vector<unsigned> debris_geometry;  // debris index -> static geometry id
  Material default_material;
  TriangleMesh arm_W;                   // the posed arm, for its bounding boxes
  std::unique_ptr<PhysicsWorld> physics;
  int physics_frame = -1;               // the frame the physics state is at

  explicit Impl(const Scene& s) : scene(s) {}

  const Material& MaterialAt(int index) const {
    return index >= 0 && index < static_cast<int>(scene.materials.size()) ? scene.materials[index] : default_material;
  }

  void BuildStatics(std::map<std::uint16_t, std::string>* labels) {
    std::uint16_t next = 1;
    if (scene.floor_material) {
      const float h = static_cast<float>(scene.floor_half_size_m);
      TriangleMesh floor;
      floor.vertices = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
      floor.triangles = {{0, 1, 2}, {0, 2, 3}};
      statics.AddMesh(floor);
      static_surfaces.push_back(MakeSurface(SurfaceKind::kFloor, next, MaterialAt(*scene.floor_material)));
      (*labels)[next++] = "floor";
    } else {
      next = 2;  // label 1 stays the floor's
    }
    for (const StaticBody& body : scene.bodies) {
      Surface surface = MakeSurface(body.box_size_m ? SurfaceKind::kBox : SurfaceKind::kMesh, next,
                                    MaterialAt(body.material));
      surface.X_OW = body.X_WO.inverse().cast<float>();
      if (body.box_size_m) {
        surface.half_size = (*body.box_size_m / 2).cast<float>();
        statics.AddMesh(BoxMesh(*body.box_size_m).Transformed(body.X_WO));
      } else {
        statics.AddMesh(body.mesh.Transformed(body.X_WO));
      }
      static_surfaces.push_back(surface);
      (*labels)[next++] = body.name;
    }
    for (const Cuboid& block : scene.debris) {
      debris_geometry.push_back(statics.AddMesh(BoxMesh(block.size_m).Transformed(block.X_WO)));
      Surface surface = MakeSurface(SurfaceKind::kBox, next, MaterialAt(scene.debris_material));
      surface.X_OW = block.X_WO.inverse().cast<float>();
      surface.half_size = (block.size_m / 2).cast<float>();
      static_surfaces.push_back(surface);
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
      arm_W.Append(posed);
    }
    arm.Commit();
  }

  void PlaceDebris(const std::vector<Cuboid>& debris) {
    for (std::size_t i = 0; i < debris.size(); ++i) {
      statics.UpdateVertices(debris_geometry[i], BoxMesh(debris[i].size_m).Transformed(debris[i].X_WO));
      static_surfaces[debris_geometry[i]].X_OW = debris[i].X_WO.inverse().cast<float>();
    }
    statics.Commit();
  }

  // The pixels the posed arm can cover in a camera, with a pixel of margin.
  PixelBox ArmBox(const PinholeCamera& camera) const {
    PixelBox box{camera.width(), camera.height(), -1, -1};
    if (arm_W.vertices.empty()) return box;
    double lo_u = kInfinity, lo_v = kInfinity, hi_u = -kInfinity, hi_v = -kInfinity;
    for (const Eigen::Vector3f& p : arm_W.vertices) {
      double z = 0;
      const Eigen::Vector2d uv = camera.Project(p.cast<double>(), &z);
      if (!(z > 1e-3)) return PixelBox{0, 0, camera.width() - 1, camera.height() - 1};
      lo_u = std::min(lo_u, uv.x());
      hi_u = std::max(hi_u, uv.x());
      lo_v = std::min(lo_v, uv.y());
      hi_v = std::max(hi_v, uv.y());
    }
    box.u0 = std::max(0, static_cast<int>(std::floor(lo_u)) - 1);
    box.v0 = std::max(0, static_cast<int>(std::floor(lo_v)) - 1);
    box.u1 = std::min(camera.width() - 1, static_cast<int>(std::ceil(hi_u)) + 1);
    box.v1 = std::min(camera.height() - 1, static_cast<int>(std::ceil(hi_v)) + 1);
    return box;
  }

  Eigen::Vector3f Albedo(const Surface& surface, const Eigen::Vector3f& p_W, float depth_m, float fx,
                         float cos_incidence) const {
    const Material& m = *surface.material;
    if (!m.texture) return Eigen::Vector3f(m.albedo_rgb.z(), m.albedo_rgb.y(), m.albedo_rgb.x());
    Eigen::Vector2f uv;
    Eigen::Vector2f face_size(1, 1);
    if (surface.kind == SurfaceKind::kBox) {
      uv = BoxFaceUv(surface.X_OW * p_W, surface.half_size, &face_size);
    } else {
      // The floor and meshes without texture coordinates: the texture tiles every metre.
      uv = Eigen::Vector2f(p_W.x() - std::floor(p_W.x()), p_W.y() - std::floor(p_W.y()));
    }
    // The pixel's footprint on the surface, in texels of the full-size texture.
    const float metres_per_pixel = depth_m / fx / std::max(cos_incidence, 0.2f);
    const float texels = metres_per_pixel * static_cast<float>(m.texture->width()) / face_size.x();
    return m.texture->Sample(uv.x(), uv.y(), texels);
  }

  // Lambertian shading; BGR in [0, 1].
  Eigen::Vector3f Shade(const Surface& surface, const Eigen::Vector3f& p_W, const Eigen::Vector3f& dir,
                        Eigen::Vector3f n, float depth_m, float fx, const std::array<bool, 8>& lit) const {
    n.normalize();
    const Eigen::Vector3f view = dir.normalized();
    if (n.dot(view) > 0) n = -n;
    float light = scene.ambient;
    for (std::size_t i = 0; i < scene.lights.size() && i < lit.size(); ++i) {
      if (!lit[i]) continue;
      const Light& l = scene.lights[i];
      const Eigen::Vector3f to_light =
          l.position_m ? (l.position_m->cast<float>() - p_W).normalized() : Eigen::Vector3f(-l.direction.cast<float>());
      light += l.intensity * std::max(0.0f, n.dot(to_light));
    }
    return Albedo(surface, p_W, depth_m, fx, -n.dot(view)) * light;
  }
};

namespace {

// Shading is linear (materials and textures are linear reflectance); 8-bit images are sRGB,
// like a camera's. A table of 4096 steps keeps the encoding exact to the 8-bit step.
constexpr int kSrgbSteps = 4096;

const std::array<std::uint8_t, kSrgbSteps + 1>& SrgbTable() {
  static const std::array<std::uint8_t, kSrgbSteps + 1> table = [] {
    std::array<std::uint8_t, kSrgbSteps + 1> t{};
    for (int i = 0; i <= kSrgbSteps; ++i) {
      const double linear = static_cast<double>(i) / kSrgbSteps;
      const double encoded = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
      t[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(std::lround(encoded * 255.0));
    }
    return t;
  }();
  return table;
}

cv::Vec3b ToBgr8(const Eigen::Vector3f& bgr) {
  const auto& table = SrgbTable();
  auto channel = [&](float c) {
    return table[static_cast<std::size_t>(std::clamp(c, 0.0f, 1.0f) * kSrgbSteps + 0.5f)];
  };
  return {channel(bgr.x()), channel(bgr.y()), channel(bgr.z())};
}

}  // namespace

Simulator::Simulator(const Scene& scene) : scene_(scene), impl_(std::make_unique<Impl>(scene)) {
  impl_->BuildStatics(&labels_);
  impl_->BuildArm(&labels_);
  // The past image: the arm-free center view before anything moves.
  SimulatedFrame frame = Render(0);
  past_view_ = frame.arm_free[static_cast<int>(CameraRole::kCenter)];
}

Simulator::~Simulator() = default;

SimulatedFrame Simulator::Render(int index) {
  HALFDR_CHECK(index >= 0 && index < num_frames());
  Impl& s = *impl_;
  SimulatedFrame frame;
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
    s.PlaceDebris(frame.debris);
  } else {
    frame.debris = scene_.debris;
  }
  frame.contacts = s.physics->ArmContacts(X_WL);
  s.PoseArm(X_WL);

  const Rig& rig = scene_.rig;
  const double min_depth = scene_.sensor.min_depth_m;
  const double max_depth = scene_.sensor.max_depth_m;
  const auto to_mm = [&](float t) -> std::uint16_t {
    const double z = DepthFromRayParameter(t);
    return (z >= min_depth && z <= max_depth) ? DepthMToMm(z) : kNoDepth;
  };

  for (CameraRole role : kCameraRoles) {
    const int c = static_cast<int>(role);
    const PinholeCamera& camera = rig.camera(role);
    const CameraRays rays(camera);
    const PixelBox arm_box = s.ArmBox(camera);
    const int w = camera.width();
    const int h = camera.height();
    View& view = frame.views[c];
    View& free = frame.arm_free[c];
    view.color_bgr.create(h, w, CV_8UC3);
    view.depth_mm.create(h, w, CV_16UC1);
    view.label.create(h, w, CV_16UC1);
    free.color_bgr.create(h, w, CV_8UC3);
    free.depth_mm.create(h, w, CV_16UC1);
    free.label.create(h, w, CV_16UC1);
    cv::Mat& mask = frame.arm_mask[c];
    mask.create(h, w, CV_8UC1);
    const bool center = role == CameraRole::kCenter;
    if (center) frame.truth_class.create(h, w, CV_8UC1);
    const PinholeCamera& left = rig.left();
    const PinholeCamera& right = rig.right();
    const std::size_t num_lights = std::min<std::size_t>(scene_.lights.size(), 8);

    tbb::parallel_for(tbb::blocked_range<int>(0, (h + kTile - 1) / kTile), [&](const tbb::blocked_range<int>& tile_rows) {
      alignas(64) RayHitPacket statics{};
      alignas(64) RayHitPacket arm{};
      alignas(64) RayPacket shadow{};
      alignas(64) RayPacket visibility{};
      std::array<int, kPacketSize> pending_pixel{};
      int pending = 0;
      for (int tile_row = tile_rows.begin(); tile_row != tile_rows.end(); ++tile_row) {
        const int v0 = tile_row * kTile;
        for (int u0 = 0; u0 < w; u0 += kTile) {
          LaneMask valid{};
          PrepareRayHits(&statics);
          for (int i = 0; i < kPacketSize; ++i) {
            const int u = u0 + i % kTile;
            const int v = v0 + i / kTile;
            valid[i] = (u < w && v < h) ? -1 : 0;
            SetRay(&statics.ray, i, rays.origin, rays.Direction(std::min(u, w - 1), std::min(v, h - 1)), 0.0f,
                   kInfinity);
          }
          s.statics.Intersect(valid, &statics);
          const bool arm_possible = arm_box.Overlaps(u0, v0) && !s.arm.empty();
          if (arm_possible) {
            arm = statics;
            PrepareRayHits(&arm);
            s.arm.Intersect(valid, &arm);
          }
          // Shadows: one occlusion packet per light, against the static scene (and the arm
          // in the with-arm view, traced separately so that arm-free views stay arm-free).
          std::array<std::array<bool, 8>, kPacketSize> lit_free{}, lit_arm{};
          for (auto& l : lit_free) l.fill(true);
          for (auto& l : lit_arm) l.fill(true);
          if (scene_.shadows) {
            for (std::size_t li = 0; li < num_lights; ++li) {
              const Light& light = scene_.lights[li];
              for (int pass = 0; pass < (arm_possible ? 2 : 1); ++pass) {
                const RayHitPacket& source = pass == 0 ? statics : arm;
                LaneMask shadow_valid{};
                PrepareRays(&shadow);
                for (int i = 0; i < kPacketSize; ++i) {
                  const bool hit = valid[i] && source.hit.geomID[i] != kNoGeometry;
                  shadow_valid[i] = hit ? -1 : 0;
                  if (!hit) continue;
                  const float t = source.ray.tfar[i];
                  const Eigen::Vector3f p(source.ray.org_x[i] + t * source.ray.dir_x[i],
                                          source.ray.org_y[i] + t * source.ray.dir_y[i],
                                          source.ray.org_z[i] + t * source.ray.dir_z[i]);
                  const Eigen::Vector3f to = light.position_m ? Eigen::Vector3f(light.position_m->cast<float>() - p)
                                                        : Eigen::Vector3f(-light.direction.cast<float>() * 100.0f);
                  // Start a millimetre off the surface so that it does not shadow itself.
                  SetRay(&shadow, i, p + to.normalized() * 1e-3f, to, 0.0f, 1.0f);
                }
                RayPacket arm_shadow = shadow;
                s.statics.Occluded(shadow_valid, &shadow);
                if (!s.arm.empty()) s.arm.Occluded(shadow_valid, &arm_shadow);
                for (int i = 0; i < kPacketSize; ++i) {
                  if (!shadow_valid[i]) continue;
                  const bool blocked_static = shadow.tfar[i] < 0;
                  const bool blocked_arm = arm_shadow.tfar[i] < 0;
                  if (pass == 0) {
                    lit_free[i][li] = !blocked_static;
                    lit_arm[i][li] = !blocked_static && !blocked_arm;
                  } else {
                    lit_arm[i][li] = !blocked_static && !blocked_arm;
                  }
                }
              }
            }
          }

          for (int i = 0; i < kPacketSize; ++i) {
            if (!valid[i]) continue;
            const int u = u0 + i % kTile;
            const int v = v0 + i / kTile;
            const Eigen::Vector3f d(statics.ray.dir_x[i], statics.ray.dir_y[i], statics.ray.dir_z[i]);
            // The arm-free view.
            cv::Vec3b free_color(0, 0, 0);
            std::uint16_t free_depth = kNoDepth;
            std::uint16_t free_label = 0;
            const bool static_hit = statics.hit.geomID[i] != kNoGeometry;
            if (static_hit) {
              const Surface& surface = s.static_surfaces[statics.hit.geomID[i]];
              const float t = statics.ray.tfar[i];
              const Eigen::Vector3f p = rays.origin + t * d;
              const Eigen::Vector3f n(statics.hit.Ng_x[i], statics.hit.Ng_y[i], statics.hit.Ng_z[i]);
              free_color = ToBgr8(s.Shade(surface, p, d, n, t, rays.fx, lit_free[i]));
              free_depth = to_mm(t);
              free_label = surface.label;
            }
            free.color_bgr.at<cv::Vec3b>(v, u) = free_color;
            free.depth_mm.at<std::uint16_t>(v, u) = free_depth;
            free.label.at<std::uint16_t>(v, u) = free_label;
            // The view with the arm: the arm-free pixel unless the arm is nearer.
            const bool arm_hit = arm_possible && arm.hit.geomID[i] != kNoGeometry;
            if (!arm_hit) {
              view.color_bgr.at<cv::Vec3b>(v, u) = static_hit && scene_.shadows
                                                       ? ToBgr8(s.Shade(s.static_surfaces[statics.hit.geomID[i]],
                                                                        rays.origin + statics.ray.tfar[i] * d, d,
                                                                        Eigen::Vector3f(statics.hit.Ng_x[i], statics.hit.Ng_y[i],
                                                                                        statics.hit.Ng_z[i]),
                                                                        statics.ray.tfar[i], rays.fx, lit_arm[i]))
                                                       : free_color;
              view.depth_mm.at<std::uint16_t>(v, u) = free_depth;
              view.label.at<std::uint16_t>(v, u) = free_label;
              mask.at<std::uint8_t>(v, u) = 0;
              if (center) frame.truth_class.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(OcclusionClass::kNotArm);
              continue;
            }
            const Surface& surface = s.arm_surfaces[arm.hit.geomID[i]];
            const float t = arm.ray.tfar[i];
            const Eigen::Vector3f n(arm.hit.Ng_x[i], arm.hit.Ng_y[i], arm.hit.Ng_z[i]);
            view.color_bgr.at<cv::Vec3b>(v, u) = ToBgr8(s.Shade(surface, rays.origin + t * d, d, n, t, rays.fx, lit_arm[i]));
            view.depth_mm.at<std::uint16_t>(v, u) = to_mm(t);
            view.label.at<std::uint16_t>(v, u) = surface.label;
            mask.at<std::uint8_t>(v, u) = 255;
            if (!center) continue;
            const bool measurable = static_hit && free_depth != kNoDepth;
            frame.truth_class.at<std::uint8_t>(v, u) =
                static_cast<std::uint8_t>(measurable ? OcclusionClass::kNeither : OcclusionClass::kNoBackground);
            if (!measurable) continue;
            pending_pixel[pending++] = v * w + u;
          }
          // Ground truth for this tile's center arm pixels.
          if (center && pending > 0) {
            for (const PinholeCamera* side : {&left, &right}) {
              const Eigen::Vector3f o = side->p_WCo().cast<float>();
              LaneMask vis_valid{};
              PrepareRays(&visibility);
              for (int k = 0; k < pending; ++k) {
                const int pixel = pending_pixel[k];
                const int u = pixel % w;
                const int v = pixel / w;
                const int lane = (v - v0) * kTile + (u - u0);
                const Eigen::Vector3f d(statics.ray.dir_x[lane], statics.ray.dir_y[lane], statics.ray.dir_z[lane]);
                const Eigen::Vector3f x_gt = rays.origin + statics.ray.tfar[lane] * d;
                double z = 0;
                const Eigen::Vector2d uv = side->Project(x_gt.cast<double>(), &z);
                if (!(z >= std::max(min_depth, 1e-6) && z <= max_depth && side->Contains(uv))) continue;
                const Eigen::Vector3f to = x_gt - o;
                vis_valid[k] = -1;
                SetRay(&visibility, k, o, to, 0.0f, 1.0f - static_cast<float>(kVisibilityTolerance_m) / to.norm());
              }
              RayPacket through_arm = visibility;
              s.statics.Occluded(vis_valid, &visibility);
              s.arm.Occluded(vis_valid, &through_arm);
              const std::uint8_t bit = side == &left ? 1 : 2;
              for (int k = 0; k < pending; ++k) {
                const bool visible = vis_valid[k] && visibility.tfar[k] >= 0 && through_arm.tfar[k] >= 0;
                if (!visible) continue;
                const int pixel = pending_pixel[k];
                std::uint8_t& cls = frame.truth_class.at<std::uint8_t>(pixel / w, pixel % w);
                // kNeither (4) becomes a (1), b (2) or both (3) as visibilities are found.
                cls = static_cast<std::uint8_t>(cls == static_cast<std::uint8_t>(OcclusionClass::kNeither) ? bit : cls | bit);
              }
            }
            pending = 0;
          }
        }
      }
    });
  }
  return frame;
}

}  // namespace halfdr::sim
