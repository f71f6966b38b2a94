#include "halfdr/robot/triangle_mesh.h"

#include <cmath>
#include <cstdint>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "halfdr/common/limits.h"
#include "halfdr/geometry/pose.h"

namespace halfdr {

namespace fs = std::filesystem;

void TriangleMesh::Append(const TriangleMesh& other, const Eigen::Isometry3d& X) {
  const int offset = static_cast<int>(vertices.size());
  const Eigen::Isometry3f Xf = X.cast<float>();
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const Eigen::Vector3f& v : other.vertices) vertices.push_back(Xf * v);
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Eigen::Vector3i& t : other.triangles) triangles.push_back(t.array() + offset);
}

TriangleMesh TriangleMesh::Transformed(const Eigen::Isometry3d& X) const {
  TriangleMesh result;
  result.Append(*this, X);
  return result;
}

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  if (vertices.empty()) return Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& v : vertices) box.extend(v.cast<double>());
  return box;
}

TriangleMesh BoxMesh(const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  const Eigen::Vector3d h = size / 2;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(static_cast<float>((i & 1) ? h.x() : -h.x()),
                               static_cast<float>((i & 2) ? h.y() : -h.y()),
                               static_cast<float>((i & 4) ? h.z() : -h.z()));
  }
  // Two counter-clockwise triangles per face, seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

TriangleMesh LoadMesh(const fs::path& path, const Eigen::Vector3d& scale) {
  if (!fs::is_regular_file(path)) {
    throw InputError(path.string() + ": mesh file not found");
  }
  if (!(scale.allFinite() && (scale.array() != 0).all())) {
    throw InputError(path.string() + ": scale (" + FormatNumber(scale.x()) + " " + FormatNumber(scale.y()) + " " +
                     FormatNumber(scale.z()) + ") should be three finite, non-zero numbers");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError(path.string() + ": cannot read the mesh: " + importer.GetErrorString());
  }
  std::int64_t faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) faces += scene->mMeshes[m]->mNumFaces;
  if (faces > limits::kMaxTriangles) {
    throw InputError(path.string() + ": " + std::to_string(faces) + " faces; a scene holds at most " +
                     std::to_string(limits::kMaxTriangles) + " triangles (docs/formats.md, \"Limits\")");
  }
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh.vertices.emplace_back(static_cast<float>(p.x * scale.x()),
                                 static_cast<float>(p.y * scale.y()),
                                 static_cast<float>(p.z * scale.z()));
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                  offset + static_cast<int>(face.mIndices[1]),
                                  offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) {
    throw InputError(path.string() + ": the mesh has no triangles");
  }
  for (const Eigen::Vector3f& v : mesh.vertices) {
    if (!(v.allFinite() && v.cwiseAbs().maxCoeff() <= limits::kMaxExtentM)) {
      throw InputError(path.string() + ": a vertex at (" + FormatNumber(v.x()) + " " + FormatNumber(v.y()) + " " +
                       FormatNumber(v.z()) + ") m, scaled; expected finite coordinates within " +
                       FormatNumber(limits::kMaxExtentM) + " m (docs/formats.md, \"Limits\")");
    }
  }
  // A mirroring scale turns the winding inside out; flip it back.
  if (scale.x() * scale.y() * scale.z() < 0) {
    for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  return mesh;
}

TriangleMesh CylinderMesh(double radius, double length, int segments) {
  TriangleMesh mesh;
  const float half = static_cast<float>(length / 2);
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * kPi * i / segments;
    const float x = static_cast<float>(radius * std::cos(a));
    const float y = static_cast<float>(radius * std::sin(a));
    mesh.vertices.emplace_back(x, y, -half);
    mesh.vertices.emplace_back(x, y, half);
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.f, 0.f, -half);
  mesh.vertices.emplace_back(0.f, 0.f, half);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    mesh.triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
    mesh.triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
    mesh.triangles.emplace_back(bottom, 2 * j, 2 * i);
    mesh.triangles.emplace_back(bottom + 1, 2 * i + 1, 2 * j + 1);
  }
  return mesh;
}

TriangleMesh SphereMesh(double radius, int rings, int segments) {
  TriangleMesh mesh;
  for (int r = 0; r <= rings; ++r) {
    const double polar = kPi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double a = 2 * kPi * s / segments;
      mesh.vertices.emplace_back(static_cast<float>(radius * std::sin(polar) * std::cos(a)),
                                 static_cast<float>(radius * std::sin(polar) * std::sin(a)),
                                 static_cast<float>(radius * std::cos(polar)));
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s;
      const int b = r * segments + (s + 1) % segments;
      const int c = a + segments;
      const int d = b + segments;
      if (r != 0) mesh.triangles.emplace_back(a, c, b);
      if (r != rings - 1) mesh.triangles.emplace_back(b, c, d);
    }
  }
  return mesh;
}

}  // namespace halfdr
