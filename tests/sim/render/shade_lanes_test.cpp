// The lane-parallel shading (sim/src/render/shade_lanes.h) against the scalar shading it
// mirrors, byte for byte, with the best instruction set this CPU has and with the build
// for baseline x86-64.

#include "render/shade_lanes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "halfdr/common/random.h"
#include "render/shading.h"

namespace halfdr::sim {
namespace {

cv::Mat RandomImage(int width, int height, Random& random) {
  cv::Mat bgr(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < 3 * width; ++x) bgr.ptr<std::uint8_t>(y)[x] = static_cast<std::uint8_t>(random.Next() & 0xFF);
  }
  return bgr;
}

Eigen::Vector3f RandomVector(Random& random, double lo, double hi) {
  return Eigen::Vector3d(random.Uniform(lo, hi), random.Uniform(lo, hi), random.Uniform(lo, hi)).cast<float>();
}

struct Case {
  Scene scene;
  Surface mesh;  // texture coordinates wrapped
  Surface box;   // clamped
};

// A textured triangle mesh and a textured box under two directional lights.
void MakeCase(Random& random, Case* c) {
  c->scene.lights = {Light{std::nullopt, Eigen::Vector3d(0.3, -0.2, -1).normalized(), 0.8f},
                     Light{std::nullopt, Eigen::Vector3d(-0.5, 0.4, -0.6).normalized(), 0.4f}};
  Material material;
  material.texture = Texture(RandomImage(97, 61, random));
  c->scene.materials = {material};
  TriangleMesh mesh;
  for (int i = 0; i < 24; ++i) {
    for (int k = 0; k < 3; ++k) mesh.vertices.push_back(RandomVector(random, -1, 1));
    mesh.triangles.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
  }
  const Shader shader(c->scene);
  c->mesh = MakeSurface(SurfaceKind::kMesh, 1, c->scene.materials[0]);
  shader.ComputeTriangleTables(&c->mesh, mesh);
  c->box = MakeSurface(SurfaceKind::kBox, 2, c->scene.materials[0]);
  const Eigen::Vector3d size(0.4, 0.3, 0.2);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(0.1, -0.2, 1.5);
  c->box.X_OW = X_WO.inverse().cast<float>();
  c->box.half_size = (size / 2).cast<float>();
  shader.ComputeTriangleTables(&c->box, BoxMesh(size).Transformed(X_WO));
}

// Packets of random hits, footprints from below a texel to past the coarsest level; each
// lane's bytes as Shader::Shade gives them, and as ShadeTexturedHits gives them.
void ExpectLanesGiveScalarBytes(bool portable) {
  SetShadeLanesPortable(portable);
  Random random(7);
  Case c;
  MakeCase(random, &c);
  const Shader shader(c.scene);
  const Eigen::Vector3f origin(0.05f, -0.1f, 0.2f);
  int compared = 0;
  for (int packet = 0; packet < 400; ++packet) {
    const Surface& surface = packet % 2 == 0 ? c.mesh : c.box;
    const float fx = static_cast<float>(random.Uniform(0.5, 800.0));
    TexturedHits hits;
    std::vector<cv::Vec3b> expected;
    const int count = 1 + packet % kPacketSize;
    for (int k = 0; k < count; ++k) {
      const auto prim = static_cast<unsigned>(random.Next() % surface.normals.size());
      const float t = static_cast<float>(random.Uniform(0.05, 30.0));
      const Eigen::Vector3f dir = RandomVector(random, -1.5, 1.5);
      AppendTexturedHit(surface, prim, t, dir, &hits);
      expected.push_back(shader.Shade(surface, prim, origin + t * dir, dir, Eigen::Vector3f::UnitZ(), t, fx, LitLights{}));
    }
    std::vector<std::uint8_t> bgr(3 * kPacketSize);
    ShadeTexturedHits(hits, shader.LanesConstants(origin, fx, *c.scene.materials[0].texture), bgr.data());
    for (int k = 0; k < count; ++k, ++compared) {
      ASSERT_EQ(cv::Vec3b(bgr[3 * k], bgr[3 * k + 1], bgr[3 * k + 2]), expected[static_cast<std::size_t>(k)])
          << "packet " << packet << " lane " << k << " with " << ShadeLanesTarget();
    }
  }
  EXPECT_EQ(compared, 200 * (kPacketSize + 1));
  SetShadeLanesPortable(false);
}

TEST(ShadeLanesTest, TheBestInstructionSetGivesTheScalarBytes) { ExpectLanesGiveScalarBytes(false); }

TEST(ShadeLanesTest, TheBaselineBuildGivesTheScalarBytes) { ExpectLanesGiveScalarBytes(true); }

}  // namespace
}  // namespace halfdr::sim
