#include "embree_scene.h"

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
  HALFDR_CHECK(id == num_meshes_);
  ++num_meshes_;
  vertex_counts_.push_back(static_cast<unsigned>(mesh_W.vertices.size()));
  return id;
}

void RayScene::UpdateVertices(unsigned id, const TriangleMesh& mesh_W) {
  HALFDR_CHECK(id < num_meshes_ && mesh_W.vertices.size() == vertex_counts_[id]);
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
