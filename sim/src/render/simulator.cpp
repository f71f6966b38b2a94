#include "halfdr/sim/render/simulator.h"

#include "halfdr/sim/sensor/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "embree_scene.h"
#include "halfdr/common/error.h"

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
  // Per triangle, for scenes lit by directional lights without shadows, where a flat
  // triangle's light does not vary across it: the unit normal (v1 - v0) x (v2 - v0), the
  // light on its front [0] and back [1], and for untextured materials the final color.
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::array<float, 2>> light;
  std::vector<std::array<cv::Vec3b, 2>> color;
  // Per triangle of a textured surface: texture coordinates as an affine map of the world
  // point, uv = A p_W + b (wrapped to [0, 1) when `wrap`), and the texture's density.
  struct UvMap {
    Eigen::Matrix<float, 2, 3> A = Eigen::Matrix<float, 2, 3>::Zero();
    Eigen::Vector2f b = Eigen::Vector2f::Zero();
    float texels_per_metre = 1.0f;
    bool wrap = false;
  };
  std::vector<UvMap> uv;
};

Surface MakeSurface(SurfaceKind kind, std::uint16_t label, const Material& material) {
  Surface surface;
  surface.kind = kind;
  surface.label = label;
  surface.material = &material;
  return surface;
}

// Texture coordinates of a box face, the picture upright for a viewer facing the face:
// "up" is the body's z axis (its x axis on the top and bottom faces). n_O is the face's
// outward normal in the body frame.
Surface::UvMap BoxFaceUvMap(const Eigen::Vector3f& n_O, const Eigen::Vector3f& half, const Eigen::Isometry3f& X_OW,
                            int texture_width) {
  int axis = 0;
  if (std::abs(n_O.y()) > std::abs(n_O[axis])) axis = 1;
  if (std::abs(n_O.z()) > std::abs(n_O[axis])) axis = 2;
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  n[axis] = n_O[axis] >= 0 ? 1.0f : -1.0f;
  const Eigen::Vector3f up = axis == 2 ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ();
  const Eigen::Vector3f right = up.cross(n);
  const float width = 2 * std::abs(right.dot(half));
  const float height = 2 * std::abs(up.dot(half));
  // uv = (0.5 + right . p_O / width, 0.5 - up . p_O / height) with p_O = X_OW p_W.
  Surface::UvMap map;
  map.A.row(0) = right.transpose() * X_OW.linear() / width;
  map.A.row(1) = -up.transpose() * X_OW.linear() / height;
  map.b = Eigen::Vector2f(0.5f + right.dot(X_OW.translation()) / width, 0.5f - up.dot(X_OW.translation()) / height);
  map.texels_per_metre = static_cast<float>(texture_width) / width;
  return map;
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

Eigen::Vector3f AlbedoBgr(const Material& m) { return {m.albedo_rgb.z(), m.albedo_rgb.y(), m.albedo_rgb.x()}; }

}  // namespace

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
  // Directional lights only and no shadows: light is constant across each triangle.
  bool flat_lighting = true;
  // The arm-free views of the last full render and the distance t of each pixel's static
  // hit (+inf for none), valid while nothing static moves.
  PerCamera<View> cached_views;
  PerCamera<cv::Mat> cached_t;
  bool cache_valid = false;
  std::vector<Cuboid> placed_debris;  // the debris poses the static scene holds
  std::vector<TriangleMesh> static_meshes;  // per static surface, in W (lighting changes)
  float light_scale = 1.0f;
  PerCamera<double> frame_offsets{};  // per CameraRole, the sensor's frame time after the frame's

  void RenderCamera(CameraRole role, bool from_cache, SimulatedFrame* frame);

  explicit Impl(const Scene& s) : scene(s), frame_offsets(FrameOffsets(s.sensor, s.seed, s.orbit.rate_hz())) {
    flat_lighting = !scene.shadows;
    for (const Light& light : scene.lights) flat_lighting = flat_lighting && !light.position_m;
  }

  const Material& MaterialAt(int index) const {
    return index >= 0 && index < static_cast<int>(scene.materials.size()) ? scene.materials[index] : default_material;
  }

  // Ambient plus every directional light on a surface of unit normal n.
  float DirectionalLight(const Eigen::Vector3f& n) const {
    float light = scene.ambient;
    for (const Light& l : scene.lights) light += l.intensity * std::max(0.0f, -n.dot(l.direction.cast<float>()));
    return light * light_scale;
  }

  // A lighting change: every surface's light tables again, and no cached views.
  void SetLightScale(float scale) {
    if (scale == light_scale) return;
    light_scale = scale;
    cache_valid = false;
    for (std::size_t g = 0; g < static_surfaces.size(); ++g) ComputeTriangleTables(&static_surfaces[g], static_meshes[g]);
  }

  // Per-triangle normals, texture maps and (with flat lighting) light and colors.
  void ComputeTriangleTables(Surface* surface, const TriangleMesh& mesh_W) const {
    const std::size_t n = mesh_W.triangles.size();
    const Material& material = *surface->material;
    surface->normals.resize(n);
    if (material.texture) surface->uv.resize(n);
    if (flat_lighting) {
      surface->light.resize(n);
      surface->color.resize(n);
    }
    const Eigen::Vector3f albedo = AlbedoBgr(material);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3i& t = mesh_W.triangles[i];
      const Eigen::Vector3f& a = mesh_W.vertices[t[0]];
      const Eigen::Vector3f normal = (mesh_W.vertices[t[1]] - a).cross(mesh_W.vertices[t[2]] - a).normalized();
      surface->normals[i] = normal;
      if (material.texture) {
        if (surface->kind == SurfaceKind::kBox) {
          surface->uv[i] = BoxFaceUvMap(surface->X_OW.linear() * normal, surface->half_size, surface->X_OW,
                                        material.texture->width());
        } else {
          // The floor and meshes without texture coordinates: the texture tiles every
          // metre of world x and y.
          Surface::UvMap& map = surface->uv[i];
          map.A << 1, 0, 0, 0, 1, 0;
          map.texels_per_metre = static_cast<float>(material.texture->width());
          map.wrap = true;
        }
      }
      if (flat_lighting) {
        surface->light[i] = {DirectionalLight(normal), DirectionalLight(-normal)};
        surface->color[i] = {ToBgr8(albedo * surface->light[i][0]), ToBgr8(albedo * surface->light[i][1])};
      }
    }
  }

  void AddStatic(const TriangleMesh& mesh_W, Surface surface) {
    statics.AddMesh(mesh_W);
    static_meshes.push_back(mesh_W);
    ComputeTriangleTables(&surface, mesh_W);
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
      ComputeTriangleTables(&arm_surfaces[g], posed);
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
      ComputeTriangleTables(&surface, mesh_W);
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

  // BGR reflectance in [0, 1] at a point of triangle `prim`; the depth and the cosine of
  // the incidence angle size the pixel's footprint on the texture.
  Eigen::Vector3f Albedo(const Surface& surface, unsigned prim, const Eigen::Vector3f& p_W, float depth_m, float fx,
                         float cos_incidence) const {
    const Material& m = *surface.material;
    if (!m.texture) return AlbedoBgr(m);
    const Surface::UvMap& map = surface.uv[prim];
    Eigen::Vector2f uv = map.A * p_W + map.b;
    if (map.wrap) uv -= Eigen::Vector2f(std::floor(uv.x()), std::floor(uv.y()));
    const float texels = depth_m / fx / std::max(cos_incidence, 0.2f) * map.texels_per_metre;
    return m.texture->Sample(uv.x(), uv.y(), texels);
  }

  // The color of a hit. `lit` says which lights reach the point (shadows); with flat
  // lighting it is ignored and the per-triangle tables are used.
  cv::Vec3b Shade(const Surface& surface, unsigned prim, const Eigen::Vector3f& p_W, const Eigen::Vector3f& dir,
                  const Eigen::Vector3f& Ng, float depth_m, float fx, const std::array<bool, 8>& lit) const {
    if (flat_lighting) {
      const int side = surface.normals[prim].dot(dir) < 0 ? 0 : 1;
      if (!surface.material->texture) return surface.color[prim][side];
      const float cos_incidence = std::abs(surface.normals[prim].dot(dir)) / dir.norm();
      return ToBgr8(Albedo(surface, prim, p_W, depth_m, fx, cos_incidence) * surface.light[prim][side]);
    }
    Eigen::Vector3f n = Ng.normalized();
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
    return ToBgr8(Albedo(surface, prim, p_W, depth_m, fx, -n.dot(view)) * (light * light_scale));
  }

  // Which lights reach the hits of a packet: for the arm-free view (static occluders) and
  // the view with the arm (static and arm occluders).
  void CastShadows(const LaneMask& valid, const RayHitPacket& statics_hits, const RayHitPacket* arm_hits,
                   std::array<std::array<bool, 8>, kPacketSize>* lit_free,
                   std::array<std::array<bool, 8>, kPacketSize>* lit_arm) const {
    for (auto& l : *lit_free) l.fill(true);
    for (auto& l : *lit_arm) l.fill(true);
    if (!scene.shadows) return;
    const std::size_t num_lights = std::min<std::size_t>(scene.lights.size(), 8);
    alignas(64) RayPacket shadow{};
    for (std::size_t li = 0; li < num_lights; ++li) {
      const Light& light = scene.lights[li];
      for (int pass = 0; pass < (arm_hits != nullptr ? 2 : 1); ++pass) {
        // Pass 0 shadows the static hits, pass 1 the arm's hits.
        const RayHitPacket& source = pass == 0 ? statics_hits : *arm_hits;
        LaneMask shadow_valid{};
        PrepareRays(&shadow);
        for (int i = 0; i < kPacketSize; ++i) {
          const bool hit = valid[i] && source.hit.geomID[i] != kNoGeometry;
          shadow_valid[i] = hit ? -1 : 0;
          if (!hit) continue;
          const float t = source.ray.tfar[i];
          const Eigen::Vector3f p(source.ray.org_x[i] + t * source.ray.dir_x[i], source.ray.org_y[i] + t * source.ray.dir_y[i],
                                  source.ray.org_z[i] + t * source.ray.dir_z[i]);
          const Eigen::Vector3f to = light.position_m ? Eigen::Vector3f(light.position_m->cast<float>() - p)
                                                      : Eigen::Vector3f(-light.direction.cast<float>() * 100.0f);
          // Start a millimetre off the surface so that it does not shadow itself.
          SetRay(&shadow, i, p + to.normalized() * 1e-3f, to, 0.0f, 1.0f);
        }
        RayPacket arm_shadow = shadow;
        statics.Occluded(shadow_valid, &shadow);
        if (!arm.empty()) arm.Occluded(shadow_valid, &arm_shadow);
        for (int i = 0; i < kPacketSize; ++i) {
          if (!shadow_valid[i]) continue;
          const bool blocked_static = shadow.tfar[i] < 0;
          const bool blocked_arm = arm_shadow.tfar[i] < 0;
          if (pass == 0) (*lit_free)[i][li] = !blocked_static;
          (*lit_arm)[i][li] = !blocked_static && !blocked_arm;
        }
      }
    }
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
  // What the sensors make of it (the delivered views only; the arm-free views and the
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
}

void ChangedRegion(const View& then, const View& now, cv::Mat* changed) {
  changed->create(now.depth_mm.size(), CV_8UC1);
  tbb::parallel_for(0, now.depth_mm.rows, [&](int v) {
    const auto* label0 = then.label.ptr<std::uint16_t>(v);
    const auto* label1 = now.label.ptr<std::uint16_t>(v);
    const auto* depth0 = then.depth_mm.ptr<std::uint16_t>(v);
    const auto* depth1 = now.depth_mm.ptr<std::uint16_t>(v);
    const auto* color0 = then.color_bgr.ptr<cv::Vec3b>(v);
    const auto* color1 = now.color_bgr.ptr<cv::Vec3b>(v);
    auto* out = changed->ptr<std::uint8_t>(v);
    for (int u = 0; u < now.depth_mm.cols; ++u) {
      const int dz = std::abs(static_cast<int>(depth1[u]) - static_cast<int>(depth0[u]));
      bool moved = label0[u] != label1[u] || dz > std::max(10, depth0[u] / 100);
      for (int ch = 0; ch < 3 && !moved; ++ch) moved = std::abs(static_cast<int>(color1[u][ch]) - static_cast<int>(color0[u][ch])) > 6;
      out[u] = moved ? 255 : 0;
    }
  });
}

void Simulator::Impl::RenderCamera(CameraRole role, bool from_cache, SimulatedFrame* frame) {
  const Rig& rig = scene.rig;
  const PinholeCamera& camera = rig.camera(role);
  const CameraRays rays(camera);
  const PixelBox arm_box = ArmBox(camera);
  const int w = camera.width();
  const int h = camera.height();
  const double min_depth = scene.sensor.min_depth_m;
  const double max_depth = scene.sensor.max_depth_m;
  const auto to_mm = [&](float t) -> std::uint16_t {
    const double z = DepthFromRayParameter(t);
    return (z >= min_depth && z <= max_depth) ? DepthMToMm(z) : kNoDepth;
  };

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
  const bool center = role == CameraRole::kCenter;
  if (center) frame->truth_class.create(h, w, CV_8UC1);
  if (from_cache) {
    for (View* v : {&view, &free}) {
      cached.color_bgr.copyTo(v->color_bgr);
      cached.depth_mm.copyTo(v->depth_mm);
      cached.label.copyTo(v->label);
    }
    mask_image.setTo(0);
    if (center) frame->truth_class.setTo(static_cast<int>(OcclusionClass::kNotArm));
  }
  auto* view_color = view.color_bgr.ptr<cv::Vec3b>();
  auto* view_depth = view.depth_mm.ptr<std::uint16_t>();
  auto* view_label = view.label.ptr<std::uint16_t>();
  auto* free_color = free.color_bgr.ptr<cv::Vec3b>();
  auto* free_depth = free.depth_mm.ptr<std::uint16_t>();
  auto* free_label = free.label.ptr<std::uint16_t>();
  auto* static_t = cached_t[role].ptr<float>();
  auto* mask = mask_image.ptr<std::uint8_t>();
  auto* truth = center ? frame->truth_class.ptr<std::uint8_t>() : nullptr;
  const PinholeCamera& left = rig.left();

  // From the cache only the tiles the arm can cover need work.
  const int first_row = from_cache ? std::max(0, arm_box.v0 / kTile) : 0;
  const int end_row = from_cache ? std::max(first_row, arm_box.v1 / kTile + 1) : (h + kTile - 1) / kTile;
  const int first_column = from_cache ? std::max(0, arm_box.u0 / kTile * kTile) : 0;
  const int end_column = from_cache ? std::min(w, arm_box.u1 + 1) : w;
  if (from_cache && (arm_box.u1 < arm_box.u0 || arm.empty())) return;

  tbb::parallel_for(tbb::blocked_range<int>(first_row, end_row), [&](const tbb::blocked_range<int>& tile_rows) {
    alignas(64) RayHitPacket hits{};
    alignas(64) RayHitPacket arm_hits{};
    alignas(64) RayPacket visibility{};
    std::array<std::array<bool, 8>, kPacketSize> lit_free{}, lit_arm{};
    std::array<int, kPacketSize> pending_lane{};
    for (int tile_row = tile_rows.begin(); tile_row != tile_rows.end(); ++tile_row) {
      const int v0 = tile_row * kTile;
      for (int u0 = first_column; u0 < end_column; u0 += kTile) {
        LaneMask valid{};
        PrepareRayHits(&hits);
        for (int i = 0; i < kPacketSize; ++i) {
          const int u = u0 + i % kTile;
          const int v = v0 + i / kTile;
          valid[i] = (u < w && v < h) ? -1 : 0;
          const int uc = std::min(u, w - 1);
          const int vc = std::min(v, h - 1);
          SetRay(&hits.ray, i, rays.origin, rays.Direction(uc, vc), 0.0f,
                 from_cache ? static_t[vc * w + uc] : kInfinity);
          // From the cache, a finite distance stands for the static hit.
          if (from_cache && std::isfinite(hits.ray.tfar[i])) hits.hit.geomID[i] = 0;
        }
        if (!from_cache) statics.Intersect(valid, &hits);
        // The arm only where it can be, and only nearer than the static hit (tfar).
        const bool arm_possible = arm_box.Overlaps(u0, v0) && !arm.empty();
        if (arm_possible) {
          arm_hits = hits;
          PrepareRayHits(&arm_hits);
          arm.Intersect(valid, &arm_hits);
        }
        if (!from_cache) CastShadows(valid, hits, arm_possible ? &arm_hits : nullptr, &lit_free, &lit_arm);

        int pending = 0;
        for (int i = 0; i < kPacketSize; ++i) {
          if (!valid[i]) continue;
          const int pixel = (v0 + i / kTile) * w + u0 + i % kTile;
          const Eigen::Vector3f d(hits.ray.dir_x[i], hits.ray.dir_y[i], hits.ray.dir_z[i]);
          const bool static_hit = hits.hit.geomID[i] != kNoGeometry;
          const bool arm_hit = arm_possible && arm_hits.hit.geomID[i] != kNoGeometry;
          if (!from_cache) {
            // The arm-free view, and the view with the arm where the arm is not.
            cv::Vec3b color(0, 0, 0);
            std::uint16_t depth = kNoDepth;
            std::uint16_t label = 0;
            if (static_hit) {
              const Surface& surface = static_surfaces[hits.hit.geomID[i]];
              const float t = hits.ray.tfar[i];
              const Eigen::Vector3f Ng(hits.hit.Ng_x[i], hits.hit.Ng_y[i], hits.hit.Ng_z[i]);
              color = Shade(surface, hits.hit.primID[i], rays.origin + t * d, d, Ng, t, rays.fx, lit_free[i]);
              depth = to_mm(t);
              label = surface.label;
            }
            free_color[pixel] = color;
            free_depth[pixel] = depth;
            free_label[pixel] = label;
            static_t[pixel] = static_hit ? hits.ray.tfar[i] : kInfinity;
            if (!arm_hit) {
              if (static_hit && scene.shadows) {
                const float t = hits.ray.tfar[i];
                const Eigen::Vector3f Ng(hits.hit.Ng_x[i], hits.hit.Ng_y[i], hits.hit.Ng_z[i]);
                color = Shade(static_surfaces[hits.hit.geomID[i]], hits.hit.primID[i], rays.origin + t * d, d, Ng,
                              t, rays.fx, lit_arm[i]);
              }
              view_color[pixel] = color;
              view_depth[pixel] = depth;
              view_label[pixel] = label;
              mask[pixel] = 0;
              if (center) truth[pixel] = static_cast<std::uint8_t>(OcclusionClass::kNotArm);
            }
          }
          if (!arm_hit) continue;
          const Surface& surface = arm_surfaces[arm_hits.hit.geomID[i]];
          const float t = arm_hits.ray.tfar[i];
          const Eigen::Vector3f Ng(arm_hits.hit.Ng_x[i], arm_hits.hit.Ng_y[i], arm_hits.hit.Ng_z[i]);
          view_color[pixel] = Shade(surface, arm_hits.hit.primID[i], rays.origin + t * d, d, Ng, t, rays.fx, lit_arm[i]);
          view_depth[pixel] = to_mm(t);
          view_label[pixel] = surface.label;
          mask[pixel] = 255;
          if (!center) continue;
          const bool measurable = static_hit && free_depth[pixel] != kNoDepth;
          truth[pixel] = static_cast<std::uint8_t>(measurable ? OcclusionClass::kNeither : OcclusionClass::kNoBackground);
          if (measurable) pending_lane[pending++] = i;
        }
        if (pending == 0) continue;

        // Ground truth of this tile's center arm pixels: can each side camera see X_gt?
        for (const PinholeCamera* side : {&left, &rig.right()}) {
          const Eigen::Vector3f o = side->p_WCo().cast<float>();
          LaneMask vis_valid{};
          PrepareRays(&visibility);
          for (int k = 0; k < pending; ++k) {
            const int lane = pending_lane[k];
            const Eigen::Vector3f d(hits.ray.dir_x[lane], hits.ray.dir_y[lane], hits.ray.dir_z[lane]);
            const Eigen::Vector3f x_gt = rays.origin + hits.ray.tfar[lane] * d;
            double z = 0;
            const Eigen::Vector2d uv = side->Project(x_gt.cast<double>(), &z);
            if (!(z >= std::max(min_depth, 1e-6) && z <= max_depth && side->Contains(uv))) continue;
            const Eigen::Vector3f to = x_gt - o;
            vis_valid[k] = -1;
            SetRay(&visibility, k, o, to, 0.0f, 1.0f - static_cast<float>(kVisibilityTolerance_m) / to.norm());
          }
          RayPacket through_arm = visibility;
          statics.Occluded(vis_valid, &visibility);
          arm.Occluded(vis_valid, &through_arm);
          const std::uint8_t bit = side == &left ? 1 : 2;
          for (int k = 0; k < pending; ++k) {
            if (!(vis_valid[k] && visibility.tfar[k] >= 0 && through_arm.tfar[k] >= 0)) continue;
            const int lane = pending_lane[k];
            std::uint8_t& cls = truth[(v0 + lane / kTile) * w + u0 + lane % kTile];
            // kNeither (4) becomes a (1), b (2) or both (3) as visibilities are found.
            cls = static_cast<std::uint8_t>(cls == static_cast<std::uint8_t>(OcclusionClass::kNeither) ? bit : cls | bit);
          }
        }
      }
    }
  });
  if (!from_cache) {
    free.color_bgr.copyTo(cached.color_bgr);
    free.depth_mm.copyTo(cached.depth_mm);
    free.label.copyTo(cached.label);
  }
}

}  // namespace halfdr::sim
