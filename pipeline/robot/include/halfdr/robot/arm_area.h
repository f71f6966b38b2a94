#pragma once

// The arm area (eq. 1 of the paper, m ~ P w): the posed robot model projected into a
// camera with P = K [R | t], as a mask and the arm's depth.
//
// Images (conventions in camera.h):
//   mask     CV_8UC1, 255 where the arm is, 0 elsewhere
//   depth_m  CV_32FC1, z of the arm's nearest surface in metres, 0 where there is no arm
//
// Pixels are covered when their center is inside a projected triangle (OpenGL's rule),
// the same sampling as ray casting through pixel centers.

#include <memory>

#include <opencv2/core.hpp>

#include "halfdr/geometry/camera.h"
#include "halfdr/robot/robot_model.h"

namespace halfdr {

struct ArmArea {
  cv::Mat mask;
  cv::Mat depth_m;
  cv::Mat foreground;  // CV_8UC1, 255 where the model's arm is hidden by a nearer surface; may be empty
  // A rectangle that holds every arm pixel (mask != 0), so that work on the arm can skip
  // the rest of the image; empty for no arm. ArmBox gives it for a mask that came without.
  cv::Rect box;
};

// area.box if it was set, else the bounding box of the mask's pixels.
cv::Rect ArmBox(const ArmArea& area);

class ArmRasterizer {
 public:
  virtual ~ArmRasterizer() = default;
  // Rasterizes a mesh given in the world frame into the camera's image.
  virtual void Rasterize(const PinholeCamera& camera, const TriangleMesh& mesh_W, ArmArea* area) = 0;
};

// Offscreen OpenGL through OSMesa: no display needed. Throws InputError when halfdr was
// built without it, saying how to enable it.
std::unique_ptr<ArmRasterizer> MakeOsMesaRasterizer();

// 1 / z of the nearest arm surface under the kernel around each pixel (0 where no arm
// pixel is under it), for an arm depth image (0 = no arm).
cv::Mat NearestArmInverseDepth(const cv::Mat& depth_m, const cv::Mat& kernel);

// Grows a mask by `margin_px` pixels (a disc), for calibration error; the depth of added
// pixels is the nearest arm depth around them.
void DilateArmArea(int margin_px, ArmArea* area);

}  // namespace halfdr
