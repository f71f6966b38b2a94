// Run in a program whose first OpenGL library is GLVND's libOpenGL, linked ahead of
// halfdr_pipeline (as in a program that links OpenCV's highgui first), together with
// arm_area_test.cpp: the rasterizer must draw with OSMesa's functions, not with the
// dispatcher's, which have no context there (arm_area_osmesa.cpp).

#include <dlfcn.h>

#include <string>

#include <GL/gl.h>

#include "test_support.h"

namespace halfdr {
namespace {

TEST(ArmAreaOpenGlFirstTest, ThisProgramCallsGlvndByName) {
  // Otherwise the tests beside this one show nothing about the order of the libraries.
  Dl_info info{};
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&glClear), &info), 0);
  EXPECT_NE(std::string(info.dli_fname).find("libOpenGL"), std::string::npos) << info.dli_fname;
}

}  // namespace
}  // namespace halfdr
