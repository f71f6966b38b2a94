// --video: what is written plays back with its frames at the data's rate.

#include "video_out.h"

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "test_support.h"

namespace halfdr::cli {
namespace {

using ::halfdr::testing::ScratchDir;

TEST(VideoOutTest, TheVideoHasEveryFrameAtTheTimestampsRate) {
  const ScratchDir dir;
  for (const char* name : {"v.mp4", "v.avi"}) {
    const std::string path = (dir.path() / name).string();
    {
      VideoOut video(path, "--video", {64, 48});
      // Every 10th frame of a 30 Hz orbit: 3 frames per second.
      for (int i = 0; i < 7; ++i) {
        video.Write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(30 * i, 100, 200)), 33333LL * 10 * i);
      }
      EXPECT_EQ(video.frames(), 7);
      EXPECT_NEAR(video.Finish(), 3.0, 1e-3) << name;
    }
    cv::VideoCapture back(path);
    ASSERT_TRUE(back.isOpened()) << name;
    EXPECT_NEAR(back.get(cv::CAP_PROP_FPS), 3.0, 0.01) << name;
    int frames = 0;
    for (cv::Mat frame; back.read(frame);) {
      EXPECT_EQ(frame.size(), cv::Size(64, 48));
      ++frames;
    }
    EXPECT_EQ(frames, 7) << name;
  }
}

TEST(VideoOutTest, OneFramePlaysAtThirtyAndABadPathIsNamed) {
  const ScratchDir dir;
  const std::string path = (dir.path() / "one.mp4").string();
  VideoOut video(path, "--video", {64, 48});
  video.Write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)), 0);
  EXPECT_DOUBLE_EQ(video.Finish(), 30.0);
  EXPECT_NE(::halfdr::testing::InputErrorOf([&] { VideoOut::CheckPath((dir.path() / "x.webm").string(), "--video"); })
                .find("expected a .mp4"),
            std::string::npos);
}

}  // namespace
}  // namespace halfdr::cli
