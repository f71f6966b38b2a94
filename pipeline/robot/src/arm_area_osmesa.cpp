// The OSMesa (offscreen OpenGL) arm rasterizer. Built only with HALFDR_WITH_OSMESA.

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "halfdr/robot/arm_area.h"
#include "halfdr/common/error.h"

namespace halfdr {

namespace {

// OpenGL's entry points as OSMesa implements them. Called by name, a gl* function binds to
// the first library of the process that exports it; in a program that loads GLVND's
// libOpenGL ahead of OSMesa (OpenCV's highgui brings it, and a program linking highgui
// before halfdr loads it first) that is GLVND's dispatcher, which has no current context
// here and silently draws nothing. OSMesaGetProcAddress gives OSMesa's own, whatever the
// order of the libraries.
struct OsMesaGl {
  template <typename F>
  static F Get(const char* name) {
    const OSMESAproc address = OSMesaGetProcAddress(name);
    if (address == nullptr) throw InputError(std::string("OSMesa: it has no ") + name);
    return reinterpret_cast<F>(address);
  }
  decltype(&glViewport) Viewport = Get<decltype(&glViewport)>("glViewport");
  decltype(&glEnable) Enable = Get<decltype(&glEnable)>("glEnable");
  decltype(&glDisable) Disable = Get<decltype(&glDisable)>("glDisable");
  decltype(&glScissor) Scissor = Get<decltype(&glScissor)>("glScissor");
  decltype(&glColorMask) ColorMask = Get<decltype(&glColorMask)>("glColorMask");
  decltype(&glDepthFunc) DepthFunc = Get<decltype(&glDepthFunc)>("glDepthFunc");
  decltype(&glClearDepth) ClearDepth = Get<decltype(&glClearDepth)>("glClearDepth");
  decltype(&glClear) Clear = Get<decltype(&glClear)>("glClear");
  decltype(&glMatrixMode) MatrixMode = Get<decltype(&glMatrixMode)>("glMatrixMode");
  decltype(&glLoadMatrixd) LoadMatrixd = Get<decltype(&glLoadMatrixd)>("glLoadMatrixd");
  decltype(&glLoadIdentity) LoadIdentity = Get<decltype(&glLoadIdentity)>("glLoadIdentity");
  decltype(&glEnableClientState) EnableClientState = Get<decltype(&glEnableClientState)>("glEnableClientState");
  decltype(&glDisableClientState) DisableClientState = Get<decltype(&glDisableClientState)>("glDisableClientState");
  decltype(&glVertexPointer) VertexPointer = Get<decltype(&glVertexPointer)>("glVertexPointer");
  decltype(&glDrawElements) DrawElements = Get<decltype(&glDrawElements)>("glDrawElements");
  decltype(&glPixelStorei) PixelStorei = Get<decltype(&glPixelStorei)>("glPixelStorei");
  decltype(&glReadPixels) ReadPixels = Get<decltype(&glReadPixels)>("glReadPixels");
  decltype(&glFinish) Finish = Get<decltype(&glFinish)>("glFinish");
};

// Depth range of the rasterizer: arm surfaces nearer or farther are clipped away.
constexpr double kNear_m = 0.05;
constexpr double kFar_m = 20.0;

// The mesh's vertices in the camera frame, each moved along its image plane to where the
// camera's lens shows it: (x_d z, y_d z, z) with (x_d, y_d) the distorted image point of
// (x / z, y / z). Vertices far outside the view (beyond 1.5 times the image corners'
// radius, where a lens polynomial is not fitted) keep the distortion of that radius.
void LensVertices(const PinholeCamera& camera, const TriangleMesh& mesh_W, std::vector<Eigen::Vector3f>* out) {
  const CameraIntrinsics& k = camera.intrinsics();
  double max_r = 0;
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(k.width - 0.5, -0.5),
                                       Eigen::Vector2d(-0.5, k.height - 0.5), Eigen::Vector2d(k.width - 0.5, k.height - 0.5)}) {
    const Eigen::Vector2d ray = camera.ImageRay(corner);
    max_r = std::max(max_r, ray.norm());
  }
  const double limit = 1.5 * max_r;
  out->resize(mesh_W.vertices.size());
  const Eigen::Isometry3d& X_CW = camera.X_CW();
  for (std::size_t i = 0; i < mesh_W.vertices.size(); ++i) {
    const Eigen::Vector3d p = X_CW * mesh_W.vertices[i].cast<double>();
    if (!(p.z() > 1e-6)) {
      (*out)[i] = p.cast<float>();
      continue;
    }
    Eigen::Vector2d xy(p.x() / p.z(), p.y() / p.z());
    const double r = xy.norm();
    const double shrink = r > limit ? limit / r : 1.0;
    const Eigen::Vector2d uv = camera.ImagePointFromCamera(Eigen::Vector3d(xy.x() * shrink, xy.y() * shrink, 1.0));
    const Eigen::Vector2d xy_d((uv.x() - k.cx) / k.fx / shrink, (uv.y() - k.cy) / k.fy / shrink);
    (*out)[i] = Eigen::Vector3f(static_cast<float>(xy_d.x() * p.z()), static_cast<float>(xy_d.y() * p.z()),
                                static_cast<float>(p.z()));
  }
}

// The pixels the triangles drawn from these camera-frame vertices can cover (u0, v0, width,
// height), with a pixel of margin: the whole image when a vertex is not in front of the
// near plane, where the drawing is clipped rather than projected. Empty for no vertex.
cv::Rect DrawnBox(const CameraIntrinsics& k, const std::vector<Eigen::Vector3f>& vertices_C) {
  const cv::Rect image(0, 0, k.width, k.height);
  if (vertices_C.empty()) return {};
  float lo_x = std::numeric_limits<float>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const Eigen::Vector3f& p : vertices_C) {
    if (!(p.z() > static_cast<float>(kNear_m))) return image;
    const float x = p.x() / p.z();
    const float y = p.y() / p.z();
    lo_x = std::min(lo_x, x);
    hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y);
    hi_y = std::max(hi_y, y);
  }
  const double u0 = std::floor(k.fx * lo_x + k.cx) - 1;
  const double u1 = std::ceil(k.fx * hi_x + k.cx) + 1;
  const double v0 = std::floor(k.fy * lo_y + k.cy) - 1;
  const double v1 = std::ceil(k.fy * hi_y + k.cy) + 1;
  if (!(u1 >= 0 && v1 >= 0 && u0 < k.width && v0 < k.height)) return {};
  const int left = static_cast<int>(std::max(0.0, u0));
  const int top = static_cast<int>(std::max(0.0, v0));
  const int right = static_cast<int>(std::min<double>(k.width - 1, u1));
  const int bottom = static_cast<int>(std::min<double>(k.height - 1, v1));
  return cv::Rect(left, top, right - left + 1, bottom - top + 1);
}

class OsMesaRasterizer final : public ArmRasterizer {
 public:
  OsMesaRasterizer() {
    context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (context_ == nullptr) throw InputError("OSMesa: cannot create an offscreen OpenGL context");
  }
  ~OsMesaRasterizer() override { OSMesaDestroyContext(context_); }
  OsMesaRasterizer(const OsMesaRasterizer&) = delete;
  OsMesaRasterizer& operator=(const OsMesaRasterizer&) = delete;

  void Rasterize(const PinholeCamera& camera, const TriangleMesh& mesh_W, ArmArea* area) override {
    HALFDR_CHECK(area != nullptr);
    const int w = camera.width();
    const int h = camera.height();
    color_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    if (!OSMesaMakeCurrent(context_, color_.data(), GL_UNSIGNED_BYTE, w, h)) {
      throw InputError("OSMesa: cannot bind a " + std::to_string(w) + "x" + std::to_string(h) + " buffer");
    }
    // Rows from the top, like images, so no flip is needed when reading back.
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    const CameraIntrinsics& k = camera.intrinsics();
    // The vertices as drawn, in the camera frame: through a lens, each moved to where the
    // lens shows it, at its own depth, so that K puts it on its pixel of the real image;
    // the triangles between are drawn straight, which for the arm's small triangles follows
    // the lens closely.
    if (k.distorted()) {
      LensVertices(camera, mesh_W, &vertices_C_);
    } else {
      const Eigen::Isometry3f X_CW = camera.X_CW().cast<float>();
      vertices_C_.resize(mesh_W.vertices.size());
      for (std::size_t i = 0; i < mesh_W.vertices.size(); ++i) vertices_C_[i] = X_CW * mesh_W.vertices[i];
    }
    // Only the arm's box is cleared, drawn and read back (window y is v, see below).
    const cv::Rect box = DrawnBox(k, vertices_C_);
    area->mask.create(h, w, CV_8UC1);
    area->depth_m.create(h, w, CV_32FC1);
    area->mask.setTo(0);
    area->depth_m.setTo(0.0f);
    area->box = box;
    if (box.empty()) return;
    gl_.Viewport(0, 0, w, h);
    gl_.Enable(GL_SCISSOR_TEST);
    gl_.Scissor(box.x, box.y, box.width, box.height);
    gl_.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);  // depth alone is read
    gl_.Disable(GL_CULL_FACE);
    gl_.Disable(GL_LIGHTING);
    gl_.Enable(GL_DEPTH_TEST);
    gl_.DepthFunc(GL_LESS);
    gl_.ClearDepth(1.0);
    gl_.Clear(GL_DEPTH_BUFFER_BIT);

    // Projection from K for points in the optical frame (x right, y down, z forward),
    // with pixel centers at integer (u, v): u + 0.5 is the window x of a pixel center.
    // With OSMESA_Y_UP off, window y grows downward like v.
    const double A = (kFar_m + kNear_m) / (kFar_m - kNear_m);
    const double B = -2.0 * kFar_m * kNear_m / (kFar_m - kNear_m);
    // Column-major 4x4 for OpenGL.
    const GLdouble projection[16] = {2 * k.fx / w, 0, 0, 0,
                                     0, 2 * k.fy / h, 0, 0,
                                     (2 * k.cx + 1) / w - 1, (2 * k.cy + 1) / h - 1, A, 1,
                                     0, 0, B, 0};
    gl_.MatrixMode(GL_PROJECTION);
    gl_.LoadMatrixd(projection);
    gl_.MatrixMode(GL_MODELVIEW);
    gl_.EnableClientState(GL_VERTEX_ARRAY);
    if (k.distorted()) {
      gl_.LoadIdentity();
      gl_.VertexPointer(3, GL_FLOAT, 0, vertices_C_.data());
    } else {
      // OpenGL moves the vertices itself (vertices_C_ only bounds the box).
      const Eigen::Matrix4d X_CW = camera.X_CW().matrix();
      gl_.LoadMatrixd(X_CW.data());
      gl_.VertexPointer(3, GL_FLOAT, 0, mesh_W.vertices.data());
    }
    gl_.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(3 * mesh_W.triangles.size()), GL_UNSIGNED_INT,
                   mesh_W.triangles.data());
    gl_.DisableClientState(GL_VERTEX_ARRAY);

    depth_.create(box.height, box.width, CV_32FC1);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl_.ReadPixels(box.x, box.y, box.width, box.height, GL_DEPTH_COMPONENT, GL_FLOAT, depth_.data);
    gl_.Finish();
    ReadBack(box, A, B, area);
  }

 private:
  // The depth read back (depth_, the box's window depths) into the arm area: the mask where
  // something was drawn, its depth from the window depth (z_ndc = 2 z_w - 1 = A + B / z).
  void ReadBack(const cv::Rect& box, double A, double B, ArmArea* area) const {
    for (int r = 0; r < box.height; ++r) {
      const float* window_z = depth_.ptr<float>(r);
      std::uint8_t* mask = area->mask.ptr<std::uint8_t>(box.y + r) + box.x;
      float* depth = area->depth_m.ptr<float>(box.y + r) + box.x;
      for (int c = 0; c < box.width; ++c) {
        if (window_z[c] >= 1.0f) continue;
        const double z_ndc = 2.0 * window_z[c] - 1.0;
        mask[c] = 255;
        depth[c] = static_cast<float>(B / (z_ndc - A));
      }
    }
  }

  OSMesaContext context_ = nullptr;
  OsMesaGl gl_;  // OSMesa's entry points (looked up by name; no context is needed for it)
  std::vector<std::uint8_t> color_;
  std::vector<Eigen::Vector3f> vertices_C_;  // the mesh's vertices as drawn, camera frame
  cv::Mat depth_;
};

}  // namespace

std::unique_ptr<ArmRasterizer> MakeOsMesaRasterizer() { return std::make_unique<OsMesaRasterizer>(); }

}  // namespace halfdr
