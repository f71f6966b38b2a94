#pragma once

// How the pipeline serves a rig (docs/method.md#calibrated-rigs). The hidden-area search
// of eqs. 2-6 runs along image rows, so it needs each side camera to be a parallel-view
// partner of the center: the same orientation and focal length, the baseline along the
// rows, no lens distortion. A rig like that is served as it is. Any other calibrated rig
// (side cameras rotated or toed in, offset up or forward, other focal lengths, lens
// distortion) is served rectified: for each side camera, the center and that side camera
// are resampled into a pair of ideal cameras that are parallel-view partners, the search
// runs there, and what it finds is taken back to the center's own pixels.
//
// The rectified pair of a side camera S (frames as in camera.h):
//   x_R  along the baseline, from the left camera toward the right one (the center's
//        rows run the same way);
//   z_R  the mean of the two optical axes, made orthogonal to x_R; y_R = z_R x x_R;
//   K_R  the center's fx and fy; its size and principal point are chosen so that the
//        whole center image lands inside the rectified image.
// A rig is not served when a side camera's baseline runs more along the view than across
// it (the epipole would lie near the image), when a camera looks more than 60 degrees
// away from the rectified axis, or when the rectified image would be more than twice the
// center image's size in either direction.

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "halfdr/common/enum_names.h"
#include "halfdr/geometry/rig.h"

namespace halfdr {

enum class RigService { kAsIs, kRectified };
// The names of the values (enum_names.h): ToString, parsing and the listed choices.
inline constexpr std::array<EnumName<RigService>, 2> kRigServiceNames{{
    {RigService::kAsIs, "as it is"},
    {RigService::kRectified, "rectified"},
}};
const char* ToString(RigService service);

// Resampling maps from a rectified image into a camera's real image (lens included).
struct RectifyingMap {
  cv::Mat map_x;        // CV_32FC1, rectified size: u of the real image's pixel to sample
  cv::Mat map_y;        // CV_32FC1, v
  cv::Mat depth_scale;  // CV_32FC1: z in the rectified frame over z in the camera's frame, along that ray
  // The same map in OpenCV's fixed-point form (cv::convertMaps), made once: for bilinear
  // resampling (whole pixels CV_16SC2 and the fraction's table index CV_16UC1) and for
  // nearest (CV_16SC2, rounded).
  cv::Mat fixed_xy, fixed_fraction, nearest_xy;
  // Per rectified pixel, where RectifyDepth reads the real image (width source_width,
  // continuous): the nearest pixel's index (-1: outside the image), the index of the top
  // left of the four around the point (-1: not all four inside) and the point's offsets
  // from it.
  struct DepthTap {
    std::int32_t nearest = -1;
    std::int32_t block = -1;
    float a = 0;  // along u
    float c = 0;  // along v
  };
  std::vector<DepthTap> depth_taps;
  int source_width = 0;
  int source_height = 0;
};

// One side camera and the center as a rectified parallel-view pair.
struct SideRectification {
  bool present = false;
  PinholeCamera real_center;  // the rig's cameras, as they are
  PinholeCamera real_side;
  PinholeCamera center;  // the rectified center camera (ideal pinhole)
  PinholeCamera side;    // the rectified side camera: same orientation and intrinsics
  double baseline_m = 0;
  RectifyingMap center_map;
  RectifyingMap side_map;
  // For every pixel of the real center image, its position in the rectified center image
  // (CV_32FC2, the center image's size).
  cv::Mat center_to_rectified;
  double center_rotation_deg = 0;  // how far each real camera is turned into the rectified one
  double side_rotation_deg = 0;
};

struct RigRectification {
  RigService service = RigService::kAsIs;
  // Why the rig is served this way, one line per reason.
  std::vector<std::string> reasons;
  SideRectification left;
  SideRectification right;
  const SideRectification& side(CameraRole role) const { return role == CameraRole::kLeft ? left : right; }
  // "as it is (a parallel-view rig without lens distortion)", or "rectified: ...".
  std::string Describe() const;
};

// Decides how the rig is served and, when rectified, builds the pairs. Throws InputError
// naming the camera and saying why when no rectification can serve the rig.
RigRectification PlanRectification(const Rig& rig, const ParallelViewTolerance& tolerance = {});

// Resamples a real image into the rectified one: colors bilinear; masks (CV_8UC1) nearest.
// With a region of interest, only its pixels are resampled and the others are 0, or with
// keep_outside left as they were (0 in an image allocated here).
void RectifyImage(const cv::Mat& image, const RectifyingMap& map, cv::Mat* rectified, const cv::Rect& roi = {},
                  bool keep_outside = false);
// Resamples a depth image (CV_16UC1 millimetres, or CV_32FC1 metres) into the rectified
// one with depths in the rectified frame: bilinear among the four nearest pixels when all
// four have depth and lie on one surface (their disparities fb_mm_px / z_mm within
// max_step_px of each other), else the nearest pixel's; max_step_px <= 0 takes the
// nearest always. No depth stays no depth.
void RectifyDepth(const cv::Mat& depth, const RectifyingMap& map, double fb_mm_px, double max_step_px,
                  cv::Mat* rectified, const cv::Rect& roi = {}, bool keep_outside = false);

// A run of pixels of one rectified row, first to last inclusive.
struct RowBand {
  int v = 0;
  int first = 0;
  int last = -1;
};
// The same, resampling only the pixels of the bands (clipped to the image); the other
// pixels are left as they were (the image is allocated when it has not the map's size).
void RectifyImageBands(const cv::Mat& image, const RectifyingMap& map, const std::vector<RowBand>& bands, cv::Mat* rectified);
// With a mask (CV_8UC1 of the real image's size), a pixel whose nearest real pixel is set
// in it gets no depth (a side camera's arm).
void RectifyDepthBands(const cv::Mat& depth, const RectifyingMap& map, double fb_mm_px, double max_step_px,
                       const std::vector<RowBand>& bands, cv::Mat* rectified, const cv::Mat& no_depth_mask = cv::Mat());

}  // namespace halfdr
