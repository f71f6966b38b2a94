#include "embree_scene.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "halfdr/common/error.h"

namespace halfdr::sim {

namespace {

void ReportEmbreeError(void*, RTCError code, const char* message) {
  // Errors here are programming errors (bad buffers, wrong call order), not user input.
  ThrowCheckFailure((std::string("Embree error ") + std::to_string(static_cast<int>(code)) + ": " +
                     (message != nullptr ? message : "")).c_str(),
                    __FILE__, __LINE__);
}

// One Embree device for the process. Its configuration can be overridden with
// HALFDR_EMBREE_CONFIG (for example "isa=avx2" to pin the instruction set).
RTCDevice Device() {
  static RTCDevice device = [] {
    const char* config = std::getenv("HALFDR_EMBREE_CONFIG");
    RTCDevice d = rtcNewDevice(config != nullptr ? config : "");
    HALFDR_CHECK(d != nullptr);
    rtcSetDeviceErrorFunction(d, ReportEmbreeError, nullptr);
    return d;
  }();
  return device;
}

}  // namespace

RayScene::RayScene(bool dynamic) : scene_(rtcNewScene(Device())) {
  rtcSetSceneFlags(scene_, dynamic ? RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC
                                   : RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, dynamic ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_HIGH);
}

RayScene::~RayScene() { rtcReleaseScene(scene_); }

unsigned RayScene::AddMesh(const TriangleMesh& mesh_W) {
  HALFDR_CHECK(!mesh_W.triangles.empty());
  RTCGeometry geometry = rtcNewGeometry(Device(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
      mesh_W.vertices.size()));
  for (std::size_t i = 0; i < mesh_W.vertices.size(); ++i) {
    vertices[3 * i + 0] = mesh_W.vertices[i].x();
    vertices[3 * i + 1] = mesh_W.vertices[i].y();
    vertices[3 * i + 2] = mesh_W.vertices[i].z();
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
      mesh_W.triangles.size()));
  for (std::size_t i = 0; i < mesh_W.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh_W.triangles[i][k]);
  }
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  HALFDR_CHECK(id == meshes_.size());
  meshes_.push_back(mesh_W);
  return id;
}

void RayScene::UpdateVertices(unsigned id, const TriangleMesh& mesh_W) {
  HALFDR_CHECK(id < meshes_.size() && mesh_W.vertices.size() == meshes_[id].vertices.size());
  meshes_[id].vertices = mesh_W.vertices;
  RTCGeometry geometry = rtcGetGeometry(scene_, id);
  auto* vertices = static_cast<float*>(rtcGetGeometryBufferData(geometry, RTC_BUFFER_TYPE_VERTEX, 0));
  for (std::size_t i = 0; i < mesh_W.vertices.size(); ++i) {
    vertices[3 * i + 0] = mesh_W.vertices[i].x();
    vertices[3 * i + 1] = mesh_W.vertices[i].y();
    vertices[3 * i + 2] = mesh_W.vertices[i].z();
  }
  rtcUpdateGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(geometry);
}

void RayScene::Commit() { rtcCommitScene(scene_); }

void RayScene::Intersect(const LaneMask& valid, RayHitPacket* packet) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid.data(), scene_, &context, packet);
  for (int i = 0; i < kPacketSize; ++i) {
    const unsigned geometry = packet->hit.geomID[i];
    if (!valid[i] || geometry == kNoGeometry) continue;
    const TriangleMesh& mesh = meshes_[geometry];
    const Eigen::Vector3i& triangle = mesh.triangles[packet->hit.primID[i]];
    float t = packet->ray.tfar[i];
    Eigen::Vector3f Ng(packet->hit.Ng_x[i], packet->hit.Ng_y[i], packet->hit.Ng_z[i]);
    ExactHit(Eigen::Vector3f(packet->ray.org_x[i], packet->ray.org_y[i], packet->ray.org_z[i]),
             Eigen::Vector3f(packet->ray.dir_x[i], packet->ray.dir_y[i], packet->ray.dir_z[i]),
             mesh.vertices[triangle[0]], mesh.vertices[triangle[1]], mesh.vertices[triangle[2]], &t, &Ng);
    packet->ray.tfar[i] = t;
    packet->hit.Ng_x[i] = Ng.x();
    packet->hit.Ng_y[i] = Ng.y();
    packet->hit.Ng_z[i] = Ng.z();
  }
}

bool ExactHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, const Eigen::Vector3f& v0,
              const Eigen::Vector3f& v1, const Eigen::Vector3f& v2, float* t, Eigen::Vector3f* Ng) {
  // Each product and sum below is one IEEE double operation (halfdr is compiled without
  // contraction into fused multiply-adds), so the result does not depend on the processor.
  const Eigen::Vector3d a = v0.cast<double>();
  const Eigen::Vector3d e1 = v1.cast<double>() - a;
  const Eigen::Vector3d e2 = v2.cast<double>() - a;
  const Eigen::Vector3d n(e1.y() * e2.z() - e1.z() * e2.y(), e1.z() * e2.x() - e1.x() * e2.z(),
                          e1.x() * e2.y() - e1.y() * e2.x());
  const Eigen::Vector3d d = direction.cast<double>();
  const Eigen::Vector3d to_plane = a - origin.cast<double>();
  const double denominator = d.x() * n.x() + d.y() * n.y() + d.z() * n.z();
  if (denominator == 0.0 || !std::isfinite(denominator)) return false;
  const double numerator = to_plane.x() * n.x() + to_plane.y() * n.y() + to_plane.z() * n.z();
  *t = static_cast<float>(numerator / denominator);
  *Ng = n.cast<float>();
  return true;
}

void RayScene::Occluded(const LaneMask& valid, RayPacket* packet) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded16(valid.data(), scene_, &context, packet);
}

void PrepareRays(RayPacket* rays) {
  for (int i = 0; i < kPacketSize; ++i) {
    rays->time[i] = 0.0f;
    rays->mask[i] = 0xFFFFFFFFu;
    rays->id[i] = static_cast<unsigned>(i);
    rays->flags[i] = 0;
  }
}

void PrepareRayHits(RayHitPacket* packet) {
  PrepareRays(&packet->ray);
  for (int i = 0; i < kPacketSize; ++i) {
    packet->hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet->hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
}

}  // namespace halfdr::sim
