// hp3j_meshes OUT_DIR
//
// Builds the link meshes of the YASKAWA MOTOMAN-HP3J model (robots/hp3j/hp3j.urdf) from
// boxes and cylinders and writes one binary STL per link into OUT_DIR: base_link.stl,
// link_s.stl, link_l.stl, link_u.stl, link_r.stl, link_b.stl, link_t.stl and tool0.stl
// (the gripper). Every mesh is in its link's own frame as the URDF defines it (REP-103:
// x forward, y left, z up at the zero pose; metres). No CAD model of the HP3J is public,
// so the shapes only approximate the arm's outline; robots/hp3j/README.md lists the
// dimensions and where they come from.
//
// Each primitive is a closed shell with counter-clockwise winding seen from outside.
// Primitives of one link may overlap; the union is what the ray caster and rasterizer see.
// The output is deterministic: same bytes on every run.

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include "halfdr/geometry/pose.h"

namespace {

// Segments around every cylinder: round enough in a 640x480 image, cheap to ray cast.
constexpr int kSegments = 32;

struct Vec3 {
  double x = 0;
  double y = 0;
  double z = 0;
};

Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 operator*(double s, const Vec3& v) { return {s * v.x, s * v.y, s * v.z}; }

// A rigid transform from a primitive's local frame into the link frame:
// p_link = x_axis * p.x + y_axis * p.y + z_axis * p.z + origin. The axes stay a
// right-handed orthonormal set, so transformed shells keep their outward winding.
struct Transform {
  Vec3 x_axis{1, 0, 0};
  Vec3 y_axis{0, 1, 0};
  Vec3 z_axis{0, 0, 1};
  Vec3 origin;

  Vec3 Apply(const Vec3& p) const { return p.x * x_axis + p.y * y_axis + p.z * z_axis + origin; }
};

// Cylinders are built along their local z; these place that z on a link axis through `at`.
// The axis permutations are cyclic, hence proper rotations.
Transform AlongX(const Vec3& at) { return {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, at}; }
Transform AlongY(const Vec3& at) { return {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, at}; }
Transform AlongZ(const Vec3& at) { return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, at}; }

// A triangle soup: every triangle has its own three corners, counter-clockwise seen from
// outside.
class Mesh {
 public:
  std::size_t num_triangles() const { return corners_.size() / 3; }
  const std::vector<Vec3>& corners() const { return corners_; }

  void AddTriangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    corners_.push_back(a);
    corners_.push_back(b);
    corners_.push_back(c);
  }
  // A planar quad a-b-c-d, counter-clockwise seen from outside.
  void AddQuad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    AddTriangle(a, b, c);
    AddTriangle(a, c, d);
  }

 private:
  std::vector<Vec3> corners_;
};

// The box lo..hi given in the frame `pose` (12 triangles).
void AddBox(Mesh& mesh, const Transform& pose, const Vec3& lo, const Vec3& hi) {
  // Corner i has x from bit 0, y from bit 1, z from bit 2 (0 = lo, 1 = hi).
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    c[i] = pose.Apply({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  }
  mesh.AddQuad(c[0], c[4], c[6], c[2]);  // -x
  mesh.AddQuad(c[1], c[3], c[7], c[5]);  // +x
  mesh.AddQuad(c[0], c[1], c[5], c[4]);  // -y
  mesh.AddQuad(c[2], c[6], c[7], c[3]);  // +y
  mesh.AddQuad(c[0], c[2], c[3], c[1]);  // -z
  mesh.AddQuad(c[4], c[5], c[7], c[6]);  // +z
}

// The box lo..hi in the link frame.
void AddBox(Mesh& mesh, const Vec3& lo, const Vec3& hi) { AddBox(mesh, AlongZ({}), lo, hi); }

// A closed frustum along the local z of `pose`, radius r0 at z0 and r1 at z1 (z0 < z1),
// with fan caps around the axis (4 * kSegments triangles).
void AddFrustum(Mesh& mesh, const Transform& pose, double r0, double r1, double z0, double z1) {
  // The rings are computed once so neighbouring quads share bit-identical corners and the
  // shell is watertight.
  std::array<Vec3, kSegments> bottom;
  std::array<Vec3, kSegments> top;
  for (int i = 0; i < kSegments; ++i) {
    const double a = 2 * halfdr::kPi * i / kSegments;
    bottom[i] = pose.Apply({r0 * std::cos(a), r0 * std::sin(a), z0});
    top[i] = pose.Apply({r1 * std::cos(a), r1 * std::sin(a), z1});
  }
  const Vec3 bottom_center = pose.Apply({0, 0, z0});
  const Vec3 top_center = pose.Apply({0, 0, z1});
  for (int i = 0; i < kSegments; ++i) {
    const int j = (i + 1) % kSegments;
    mesh.AddQuad(bottom[i], bottom[j], top[j], top[i]);
    mesh.AddTriangle(top_center, top[i], top[j]);
    mesh.AddTriangle(bottom_center, bottom[j], bottom[i]);
  }
}

// A closed cylinder of radius r along the local z of `pose`, from z0 to z1.
void AddCylinder(Mesh& mesh, const Transform& pose, double r, double z0, double z1) {
  AddFrustum(mesh, pose, r, r, z0, z1);
}

// base_link: frame on the floor at the S axis; the S joint is 0.100 m up.
Mesh BaseLink() {
  Mesh mesh;
  // Square foot plate bolted to the floor, wider than the pedestal so the arm stands.
  AddBox(mesh, {-0.125, -0.125, 0.0}, {0.125, 0.125, 0.015});
  // Round pedestal up to the S joint; the turning body of link_s sits on top.
  AddCylinder(mesh, AlongZ({}), 0.105, 0.0, 0.100);
  // Cable connector box at the back of the base.
  AddBox(mesh, {-0.140, -0.045, 0.015}, {-0.090, 0.045, 0.075});
  return mesh;
}

// link_s: frame at the S joint (0.100 m above the floor); the L axis is at (0.020, 0, 0.192).
Mesh LinkS() {
  Mesh mesh;
  // Turning body: starts 5 mm inside the pedestal so no slit shows at the S joint.
  AddFrustum(mesh, AlongZ({}), 0.100, 0.090, -0.005, 0.070);
  // Column from the turning body up to the L axis carrying the shoulder; its front and
  // back faces are tangent to the shoulder housing.
  AddBox(mesh, {-0.050, -0.075, 0.050}, {0.090, 0.075, 0.192});
  // Shoulder housing around the L axis; the lower arm's rounded foot turns inside it.
  AddCylinder(mesh, AlongY({0.020, 0.0, 0.192}), 0.070, -0.085, 0.085);
  // L-axis motor cover on the right (-y) side of the shoulder.
  AddCylinder(mesh, AlongY({0.020, 0.0, 0.192}), 0.048, -0.115, -0.080);
  return mesh;
}

// link_l: frame at the L axis; the lower arm runs up +z to the U axis at z = 0.260.
Mesh LinkL() {
  Mesh mesh;
  constexpr double kHalfDepth = 0.045;  // along x: 90 mm deep, rounded to a stadium
  constexpr double kHalfWidth = 0.040;  // along y: 80 mm wide
  AddBox(mesh, {-kHalfDepth, -kHalfWidth, 0.0}, {kHalfDepth, kHalfWidth, 0.260});
  // Rounded ends on both joint axes so the arm looks closed at any L and U angle.
  AddCylinder(mesh, AlongY({0.0, 0.0, 0.0}), kHalfDepth, -kHalfWidth, kHalfWidth);
  AddCylinder(mesh, AlongY({0.0, 0.0, 0.260}), kHalfDepth, -kHalfWidth, kHalfWidth);
  return mesh;
}

// link_u: frame at the U axis; the upper arm points +x, the R joint is at x = 0.100.
Mesh LinkU() {
  Mesh mesh;
  // Elbow housing around the U axis, wider than the lower arm it covers.
  AddCylinder(mesh, AlongY({}), 0.060, -0.065, 0.065);
  // Upper arm casing from behind the elbow to the R bearing.
  AddBox(mesh, {-0.095, -0.055, -0.050}, {0.070, 0.055, 0.050});
  // U/R/B/T motor housing behind the elbow, the counterweight of the forearm.
  AddCylinder(mesh, AlongX({0.0, 0.0, 0.0}), 0.045, -0.160, -0.090);
  // R bearing housing: the forearm tube of link_r turns inside it from x = 0.095.
  AddCylinder(mesh, AlongX({0.0, 0.0, 0.0}), 0.050, 0.060, 0.105);
  return mesh;
}

// link_r: frame at the R joint; the wrist point P (B axis) is at x = 0.152.
Mesh LinkR() {
  Mesh mesh;
  constexpr double kBx = 0.152;
  // Forearm tube, starting 5 mm inside the R bearing housing of link_u.
  AddCylinder(mesh, AlongX({}), 0.040, -0.005, 0.105);
  // Fork root joining the tube to the two cheeks.
  AddBox(mesh, {0.095, -0.045, -0.035}, {0.120, 0.045, 0.035});
  // Fork cheeks on both sides of the wrist body, rounded about the B axis.
  for (const auto& [y0, y1] : {std::pair{-0.045, -0.032}, std::pair{0.032, 0.045}}) {
    AddBox(mesh, {0.115, y0, -0.035}, {kBx, y1, 0.035});
    AddCylinder(mesh, AlongY({kBx, 0.0, 0.0}), 0.035, y0, y1);
  }
  return mesh;
}

// link_b: frame at the wrist point P on the B axis; the flange face is at x = 0.072.
Mesh LinkB() {
  Mesh mesh;
  // Hub turning between the fork cheeks; 1 mm into each cheek so no slit shows.
  AddCylinder(mesh, AlongY({}), 0.033, -0.033, 0.033);
  // Wrist body from the hub to the T bearing, ending 4 mm inside the flange disc.
  AddCylinder(mesh, AlongX({}), 0.030, 0.0, 0.068);
  return mesh;
}

// link_t: frame on the flange face, x out of the flange.
Mesh LinkT() {
  Mesh mesh;
  // Tool flange disc behind the flange face.
  AddCylinder(mesh, AlongX({}), 0.025, -0.008, 0.0);
  return mesh;
}

// tool0: frame on the flange face; a parallel two-finger gripper for debris removal,
// 100 mm long along +x.
Mesh Tool0() {
  Mesh mesh;
  // Adapter plate, starting 1 mm inside the flange disc so no slit shows.
  AddCylinder(mesh, AlongX({}), 0.025, -0.001, 0.008);
  // Palm with the finger actuator; the fingers close along y.
  AddBox(mesh, {0.008, -0.040, -0.020}, {0.045, 0.040, 0.020});
  // Two fingers, half open (30 mm apart), from inside the palm to the tips at x = 0.100.
  for (const auto& [y0, y1] : {std::pair{-0.025, -0.015}, std::pair{0.015, 0.025}}) {
    AddBox(mesh, {0.040, y0, -0.012}, {0.100, y1, 0.012});
  }
  return mesh;
}

// Writes `mesh` as binary STL with assimp. Returns false (and prints why) on failure.
bool WriteStl(const Mesh& mesh, const std::string& name, const std::filesystem::path& path) {
  // The aiScene destructor frees everything allocated here.
  aiScene scene;
  scene.mRootNode = new aiNode(name);
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned int[1]{0};
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh*[1]{new aiMesh()};

  aiMesh& out = *scene.mMeshes[0];
  out.mName = name;
  out.mMaterialIndex = 0;
  out.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  const std::vector<Vec3>& corners = mesh.corners();
  out.mNumVertices = static_cast<unsigned int>(corners.size());
  out.mVertices = new aiVector3D[corners.size()];
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Vec3& p = corners[i];
    out.mVertices[i] =
        aiVector3D(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
  }
  out.mNumFaces = static_cast<unsigned int>(mesh.num_triangles());
  out.mFaces = new aiFace[mesh.num_triangles()];
  for (unsigned int f = 0; f < out.mNumFaces; ++f) {
    out.mFaces[f].mNumIndices = 3;
    out.mFaces[f].mIndices = new unsigned int[3]{3 * f, 3 * f + 1, 3 * f + 2};
  }

  Assimp::Exporter exporter;
  if (exporter.Export(&scene, "stlb", path.string()) != aiReturn_SUCCESS) {
    std::fprintf(stderr, "hp3j_meshes: cannot write %s: %s\n", path.string().c_str(),
                 exporter.GetErrorString());
    return false;
  }
  return true;
}

struct LinkMesh {
  const char* name;
  Mesh (*build)();
};

constexpr std::array<LinkMesh, 8> kLinkMeshes{{
    {"base_link", BaseLink},
    {"link_s", LinkS},
    {"link_l", LinkL},
    {"link_u", LinkU},
    {"link_r", LinkR},
    {"link_b", LinkB},
    {"link_t", LinkT},
    {"tool0", Tool0},
}};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: hp3j_meshes OUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out_dir = argv[1];
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  if (error) {
    std::fprintf(stderr, "hp3j_meshes: cannot create %s: %s\n", out_dir.string().c_str(),
                 error.message().c_str());
    return 1;
  }
  std::size_t total = 0;
  for (const LinkMesh& link : kLinkMeshes) {
    const Mesh mesh = link.build();
    const std::filesystem::path path = out_dir / (std::string(link.name) + ".stl");
    if (!WriteStl(mesh, link.name, path)) return 1;
    std::printf("%-10s %5zu triangles  %s\n", link.name, mesh.num_triangles(),
                path.string().c_str());
    total += mesh.num_triangles();
  }
  std::printf("%-10s %5zu triangles\n", "total", total);
  return 0;
}
