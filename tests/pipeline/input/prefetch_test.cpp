#include "halfdr/input/prefetch.h"

#include <atomic>
#include <optional>
#include <thread>
#include <stdexcept>

#include "halfdr/common/error.h"
#include "test_support.h"

namespace halfdr {
namespace {

// Frames 0..count-1, each a 4x4 center image filled with its index, reusing the images it
// is given as a source that renders in place does; it fails at frame fail_at.
class CountingSource final : public FrameSource {
 public:
  CountingSource(int count, int fail_at = -1) : count_(count), fail_at_(fail_at) {}
  const Rig& rig() const override { throw std::logic_error("not used"); }
  std::filesystem::path urdf_path() const override { return {}; }
  RgbdView PastView() const override { return {}; }
  int num_frames() const override { return count_; }
  bool Next(Triplet* triplet) override {
    if (next_ == fail_at_) throw InputError("frame " + std::to_string(next_) + ": unreadable");
    if (next_ >= count_) return false;
    triplet->index = next_;
    triplet->views.center().color_bgr.create(4, 4, CV_8UC3);
    triplet->views.center().color_bgr.setTo(cv::Scalar::all(next_));
    ++next_;
    ++calls;
    return true;
  }
  int calls = 0;

 private:
  int count_;
  int fail_at_;
  int next_ = 0;
};

TEST(PrefetchFrameSourceTest, GivesTheSourcesFramesInOrderWithTheirImages) {
  CountingSource source(6);
  PrefetchFrameSource ahead(&source);
  EXPECT_EQ(ahead.num_frames(), 6);
  Triplet triplet;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(ahead.Next(&triplet)) << k;
    EXPECT_EQ(triplet.index, k);
    EXPECT_EQ(triplet.views.center().color_bgr.at<cv::Vec3b>(3, 3)[1], k) << k;
  }
  EXPECT_FALSE(ahead.Next(&triplet));
  EXPECT_FALSE(ahead.Next(&triplet));  // the end stays the end
  EXPECT_EQ(source.calls, 6);
}

// Frames whose images are the source's own buffers, overwritten by the next frame, as the
// simulator's are.
class OwnBufferSource final : public FrameSource {
 public:
  const Rig& rig() const override { throw std::logic_error("not used"); }
  std::filesystem::path urdf_path() const override { return {}; }
  RgbdView PastView() const override { return {}; }
  bool Next(Triplet* triplet) override {
    if (next_ >= 5) return false;
    buffer_.setTo(cv::Scalar::all(next_));
    triplet->index = next_++;
    triplet->views.center().color_bgr = buffer_;
    calls.fetch_add(1);
    return true;
  }
  std::atomic<int> calls{0};

 private:
  cv::Mat buffer_{4, 4, CV_8UC3};
  int next_ = 0;
};

TEST(PrefetchFrameSourceTest, AFrameInTheSourcesOwnBuffersIsNotOverwrittenByTheNextRead) {
  OwnBufferSource source;
  PrefetchFrameSource ahead(&source);
  Triplet triplet;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(ahead.Next(&triplet));
    // The next frame has been read into the source's buffer by now.
    while (source.calls.load() < k + 2) std::this_thread::yield();
    EXPECT_EQ(triplet.views.center().color_bgr.at<cv::Vec3b>(0, 0)[0], k) << k;
  }
}

TEST(PrefetchFrameSourceTest, AnErrorReachesTheCallerAtItsFrameAndEndsTheFrames) {
  CountingSource source(6, 3);
  PrefetchFrameSource ahead(&source);
  Triplet triplet;
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(ahead.Next(&triplet));
  EXPECT_EQ(triplet.index, 2);
  EXPECT_INPUT_ERROR(ahead.Next(&triplet), "frame 3: unreadable");
  EXPECT_FALSE(ahead.Next(&triplet));
}

TEST(PrefetchFrameSourceTest, StopsCleanlyWithFramesLeftAndReadsNothingBeforeTheFirst) {
  CountingSource source(100);
  {
    const PrefetchFrameSource unused(&source);
  }
  EXPECT_EQ(source.calls, 0);
  {
    PrefetchFrameSource ahead(&source);
    Triplet triplet;
    ASSERT_TRUE(ahead.Next(&triplet));
  }  // one frame read ahead at most, then the thread ends
  EXPECT_LE(source.calls, 2);
}

}  // namespace
}  // namespace halfdr
