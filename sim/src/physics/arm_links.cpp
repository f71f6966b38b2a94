#include "bullet_world.h"

#include <algorithm>
#include <array>
#include <map>
#include <numeric>

#include <LinearMath/btConvexHullComputer.h>

namespace halfdr::sim {
namespace {

// The connected pieces of a mesh, each as the positions of its vertices, in the order of
// their first vertex. The link meshes are unions of closed boxes and cylinders
// (robots/hp3j/README.md), so hulling each piece keeps the arm's concave outline, such as
// the gap between the gripper's open fingers, which one hull of the whole link would fill.
// Vertices are joined by exact position: STL files repeat a corner once per facet (and
// assimp keeps facets with different normals apart), while the copies of a corner agree bit
// for bit. A mesh whose copies do not agree only falls into more, smaller hulls.
std::vector<std::vector<Eigen::Vector3f>> ConnectedPieces(const TriangleMesh& mesh) {
  std::map<std::array<float, 3>, int> index_of_position;
  std::vector<int> joined(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3f& p = mesh.vertices[v];
    joined[v] = index_of_position.try_emplace({p.x(), p.y(), p.z()}, static_cast<int>(v)).first->second;
  }
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&parent](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const Eigen::Vector3i& triangle : mesh.triangles) {
    for (int corner = 0; corner < 3; ++corner) {
      used[joined[triangle[corner]]] = true;
      const int a = root(joined[triangle[0]]);
      const int b = root(joined[triangle[corner]]);
      parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<std::vector<Eigen::Vector3f>> pieces;
  std::vector<int> piece_of_root(mesh.vertices.size(), -1);
  for (int v = 0; v < static_cast<int>(mesh.vertices.size()); ++v) {
    if (!used[v]) continue;
    const int r = root(v);
    if (piece_of_root[r] < 0) {
      piece_of_root[r] = static_cast<int>(pieces.size());
      pieces.emplace_back();
    }
    pieces[piece_of_root[r]].push_back(mesh.vertices[v]);
  }
  return pieces;
}

}  // namespace

btRigidBody* BulletWorld::MakeArmLink(const TriangleMesh& mesh) {
  auto compound = std::make_unique<btCompoundShape>();
  for (const std::vector<Eigen::Vector3f>& piece : ConnectedPieces(mesh)) {
    // Shrunk by the margin that Bullet then adds back, so that the collision surface is the
    // mesh's (with its edges rounded by the margin) and not a margin larger.
    const auto count = static_cast<int>(piece.size());
    btConvexHullComputer hull;
    btScalar margin_m = hull.compute(piece[0].data(), static_cast<int>(sizeof(Eigen::Vector3f)), count,
                                     static_cast<btScalar>(kMargin_m), btScalar(0.25));
    if (margin_m <= 0) {
      // A flat piece cannot shrink: it becomes a plate one margin thick on each side.
      margin_m = static_cast<btScalar>(kMargin_m);
      hull.compute(piece[0].data(), static_cast<int>(sizeof(Eigen::Vector3f)), count, 0, 0);
    }
    if (hull.vertices.size() < 3) continue;
    auto shape = std::make_unique<btConvexHullShape>(&hull.vertices[0].getX(), hull.vertices.size(),
                                                     static_cast<int>(sizeof(btVector3)));
    shape->setMargin(margin_m);
    compound->addChildShape(btTransform::getIdentity(), shape.get());
    Own(std::move(shape));
  }
  if (compound->getNumChildShapes() == 0) return nullptr;
  btCollisionShape& shape = Own(std::move(compound));
  motion_states_.push_back(std::make_unique<btDefaultMotionState>());
  btRigidBody* body = MakeBody(shape, 0, btTransform::getIdentity(), motion_states_.back().get());
  body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  body->setActivationState(DISABLE_DEACTIVATION);
  return body;
}

}  // namespace halfdr::sim
