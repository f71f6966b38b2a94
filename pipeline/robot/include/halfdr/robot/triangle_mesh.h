#pragma once

// Triangle meshes: the robot's links and the scene's bodies, as loaded from mesh files
// (assimp) or built from simple shapes. Lengths in metres.

#include <filesystem>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace halfdr {

// Triangles with counter-clockwise winding seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;

  std::size_t num_triangles() const { return triangles.size(); }
  void Append(const TriangleMesh& other, const Eigen::Isometry3d& X = Eigen::Isometry3d::Identity());
  TriangleMesh Transformed(const Eigen::Isometry3d& X) const;
  // Axis-aligned bounds; both zero for an empty mesh.
  Eigen::AlignedBox3d Bounds() const;
};

// A box of the given edge lengths centered on the origin, 12 triangles.
TriangleMesh BoxMesh(const Eigen::Vector3d& size);

// Closed shapes for URDF <cylinder> (along z) and <sphere> visuals, centered on the origin.
TriangleMesh CylinderMesh(double radius, double length, int segments = 32);
TriangleMesh SphereMesh(double radius, int rings = 12, int segments = 24);

// Loads every mesh of a file into one TriangleMesh (node transforms applied), scaled per
// axis. Throws InputError naming the file when assimp cannot read it, it has no triangles, the
// scale is not finite and non-zero, or it passes limits::kMaxTriangles or kMaxExtentM.
TriangleMesh LoadMesh(const std::filesystem::path& path, const Eigen::Vector3d& scale = {1, 1, 1});

}  // namespace halfdr
