#include "halfdr/robot/arm_area.h"

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/geometry/pose.h"
#include "halfdr/geometry/rig.h"
#include "test_support.h"

namespace halfdr {
namespace {

TEST(ArmAreaTest, ABoxOfKnownPoseCoversThePredictedPixels) {
  SKIP_WITHOUT_OSMESA();
  // A camera at the origin looking along world +x; a box face 2 m ahead, 0.4 m wide
  // (world y in [-0.3, 0.1], right of center) and 0.2 m tall (z in [-0.1, 0.1]). The
  // camera's y and z are within the face's span, so no other face of the box is seen.
  const PinholeCamera camera({320, 240, 400, 400, 159.5, 119.5, {}}, OpticalPose(Eigen::Isometry3d::Identity()));
  const TriangleMesh box = BoxMesh({0.2, 0.4, 0.2}).Transformed(PoseFromXyzRpy({2.1, -0.1, 0.0}, {0, 0, 0}));
  auto rasterizer = MakeOsMesaRasterizer();
  ArmArea area;
  rasterizer->Rasterize(camera, box, &area);
  // Columns: u = cx - f y / 2, so y = 0.1 -> u = 139.5, y = -0.3 -> u = 219.5: pixel centers
  // 140..219. Rows: v = cy - f z / 2: z = 0.1 -> 99.5, z = -0.1 -> 139.5: rows 100..139.
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) {
      const bool inside = u >= 140 && u <= 219 && v >= 100 && v <= 139;
      // Pixel centers on an edge are exactly half a pixel from the edge, never on it.
      ASSERT_EQ(area.mask.at<std::uint8_t>(v, u) == 255, inside) << u << "," << v;
      if (inside) {
        ASSERT_NEAR(area.depth_m.at<float>(v, u), 2.0f, 1e-4f);  // 24-bit depth: micrometres
      }
    }
  }
  // Only the box around the arm was drawn: it holds every arm pixel, with a pixel or two
  // of margin.
  const cv::Rect pixels(140, 100, 80, 40);
  EXPECT_EQ(area.box & pixels, pixels);
  EXPECT_EQ(area.box & (pixels + cv::Size(4, 4) - cv::Point(2, 2)), area.box);
  // The same area again for a box elsewhere: nothing of the first one stays.
  const TriangleMesh moved = BoxMesh({0.2, 0.2, 0.2}).Transformed(PoseFromXyzRpy({2.1, 0.3, 0.2}, {0, 0, 0}));
  rasterizer->Rasterize(camera, moved, &area);
  EXPECT_EQ(cv::countNonZero(area.mask(pixels)), 0);
  EXPECT_EQ(cv::countNonZero(area.depth_m(pixels)), 0);
  EXPECT_EQ(cv::boundingRect(area.mask) & area.box, cv::boundingRect(area.mask));
  EXPECT_GT(cv::countNonZero(area.mask), 0);
  // Behind the camera: nothing, and an empty box.
  rasterizer->Rasterize(camera, BoxMesh({0.2, 0.2, 0.2}).Transformed(PoseFromXyzRpy({-2.0, 0, 0}, {0, 0, 0})), &area);
  EXPECT_EQ(cv::countNonZero(area.mask), 0);
}

#if !HALFDR_TEST_WITH_OSMESA
TEST(ArmAreaTest, WithoutOsMesaTheRasterizerSaysHowToGetIt) {
  EXPECT_INPUT_ERROR(MakeOsMesaRasterizer(), "the arm area needs OSMesa, and this halfdr was built without it");
}
#endif

TEST(ArmAreaTest, DilationGrowsTheMaskAndKeepsTheNearestDepth) {
  ArmArea area;
  area.mask = cv::Mat::zeros(20, 20, CV_8UC1);
  area.depth_m = cv::Mat::zeros(20, 20, CV_32FC1);
  area.mask.at<std::uint8_t>(10, 10) = 255;
  area.depth_m.at<float>(10, 10) = 1.5f;
  area.mask.at<std::uint8_t>(10, 12) = 255;
  area.depth_m.at<float>(10, 12) = 1.0f;
  DilateArmArea(2, &area);
  EXPECT_EQ(area.mask.at<std::uint8_t>(10, 8), 255);
  EXPECT_EQ(area.mask.at<std::uint8_t>(10, 7), 0);
  EXPECT_NEAR(area.depth_m.at<float>(10, 8), 1.5f, 1e-6);
  EXPECT_NEAR(area.depth_m.at<float>(10, 11), 1.0f, 1e-6);  // between both: the nearer
  EXPECT_EQ(area.depth_m.at<float>(0, 0), 0.0f);
  // A known box grows with the mask.
  ArmArea boxed;
  boxed.mask = cv::Mat::zeros(20, 20, CV_8UC1);
  boxed.depth_m = cv::Mat::zeros(20, 20, CV_32FC1);
  boxed.mask.at<std::uint8_t>(1, 10) = 255;
  boxed.depth_m.at<float>(1, 10) = 1.0f;
  boxed.box = cv::Rect(10, 1, 1, 1);
  DilateArmArea(2, &boxed);
  EXPECT_EQ(boxed.box, cv::Rect(8, 0, 5, 4));
  EXPECT_EQ(cv::boundingRect(boxed.mask), boxed.box);
}

}  // namespace
}  // namespace halfdr
