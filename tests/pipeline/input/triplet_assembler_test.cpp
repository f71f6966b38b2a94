#include "halfdr/input/triplet_assembler.h"

#include "test_support.h"

namespace halfdr {
namespace {

// A frame whose one pixel carries the timestamp's millisecond, so that the test can see
// which frame went where.
StreamFrame Frame(CameraRole role, StreamKind kind, std::int64_t t_us, int index = 0) {
  StreamFrame f;
  f.stream = StreamId(role, kind);
  f.timestamp_us = t_us;
  f.frame_index = index;
  f.image = cv::Mat(1, 1, CV_32SC1, cv::Scalar(static_cast<double>(t_us / 1000)));
  return f;
}

void PushAll(TripletAssembler* a, std::int64_t t_us, int index = 0, PerCamera<std::int64_t> offsets_us = {}) {
  for (CameraRole role : kCameraRoles) {
    for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
      a->Push(Frame(role, kind, t_us + offsets_us[role], index));
    }
  }
}

int Ms(const cv::Mat& image) { return image.at<int>(0, 0); }

TEST(TripletAssemblerTest, MatchesFramesWithinTheSkewAndKeepsTheCenterClock) {
  TripletAssembler a(17000);
  PushAll(&a, 100000, 3, {5000, 0, -4000});
  PushAll(&a, 133000, 4, {5000, 0, -4000});
  AssembledTriplet t;
  ASSERT_TRUE(a.Pop(&t));
  EXPECT_EQ(t.timestamp_us, 100000);
  EXPECT_EQ(t.frame_index, 3);
  EXPECT_EQ(t.max_skew_us, 5000);
  EXPECT_EQ(Ms(t.images[StreamId(CameraRole::kLeft, StreamKind::kColor)]), 105);
  EXPECT_EQ(Ms(t.images[StreamId(CameraRole::kRight, StreamKind::kDepth)]), 96);
  ASSERT_TRUE(a.Pop(&t));
  EXPECT_EQ(t.frame_index, 4);
  EXPECT_FALSE(a.Pop(&t));
  EXPECT_EQ(a.stats().triplets, 2);
  EXPECT_EQ(a.stats().ToString(), "no frames dropped\n");
}

TEST(TripletAssemblerTest, WaitsForTheLastStreamAndTakesTheNearestFrame) {
  TripletAssembler a(17000);
  for (CameraRole role : kCameraRoles) a.Push(Frame(role, StreamKind::kDepth, 100000));
  a.Push(Frame(CameraRole::kLeft, StreamKind::kColor, 100000));
  a.Push(Frame(CameraRole::kCenter, StreamKind::kColor, 100000));
  AssembledTriplet t;
  EXPECT_FALSE(a.Pop(&t));  // right color has not come
  // Two right color frames in the window: the nearer one is taken, the other dropped.
  a.Push(Frame(CameraRole::kRight, StreamKind::kColor, 88000));
  a.Push(Frame(CameraRole::kRight, StreamKind::kColor, 99000));
  ASSERT_TRUE(a.Pop(&t));
  EXPECT_EQ(Ms(t.images[StreamId(CameraRole::kRight, StreamKind::kColor)]), 99);
  EXPECT_EQ(a.stats().unmatched[StreamId(CameraRole::kRight, StreamKind::kColor)], 1);
}

TEST(TripletAssemblerTest, DropsAndCountsWhatCannotBeMatchedNeverMixingFrames) {
  TripletAssembler a(10000);
  // The right sensor runs 50 ms late: no center frame ever has a right partner within
  // 10 ms; the nearest right frame is 50 - 33.3 = 16.7 ms away.
  for (int k = 0; k < 5; ++k) PushAll(&a, 100000 + 33333 * k, k, {0, 0, 50000});
  AssembledTriplet t;
  EXPECT_FALSE(a.Pop(&t));
  EXPECT_EQ(a.stats().triplets, 0);
  EXPECT_GE(a.consecutive_unmatched(), 3);
  EXPECT_EQ(a.last_mismatch(), "right depth is 16.7 ms from center depth");
  EXPECT_THAT(a.stats().ToString(), ::testing::HasSubstr("center depth: "));
}

TEST(TripletAssemblerTest, DropsFramesOutOfOrder) {
  TripletAssembler a(17000);
  PushAll(&a, 100000);
  a.Push(Frame(CameraRole::kLeft, StreamKind::kDepth, 90000));
  EXPECT_EQ(a.stats().out_of_order[StreamId(CameraRole::kLeft, StreamKind::kDepth)], 1);
  AssembledTriplet t;
  ASSERT_TRUE(a.Pop(&t));
  EXPECT_EQ(Ms(t.images[StreamId(CameraRole::kLeft, StreamKind::kDepth)]), 100);
}

TEST(TripletAssemblerTest, AGoneSideIsNoLongerWaitedFor) {
  TripletAssembler a(17000);
  a.SetActive(CameraRole::kRight, false);
  for (CameraRole role : {CameraRole::kLeft, CameraRole::kCenter}) {
    for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) a.Push(Frame(role, kind, 100000));
  }
  a.Push(Frame(CameraRole::kRight, StreamKind::kDepth, 100000));  // ignored
  AssembledTriplet t;
  ASSERT_TRUE(a.Pop(&t));
  EXPECT_TRUE(t.images[StreamId(CameraRole::kRight, StreamKind::kDepth)].empty());
  EXPECT_FALSE(t.images[StreamId(CameraRole::kLeft, StreamKind::kDepth)].empty());
}

TEST(TripletAssemblerTest, FlushDecidesOnWhatIsThere) {
  TripletAssembler a(17000);
  PushAll(&a, 100000);
  a.Push(Frame(CameraRole::kCenter, StreamKind::kDepth, 133000));  // its partners never come
  AssembledTriplet t;
  ASSERT_TRUE(a.Pop(&t));
  EXPECT_FALSE(a.Pop(&t));
  EXPECT_FALSE(a.Pop(&t, /*flush=*/true));
  EXPECT_EQ(a.queued(), 0u);
  EXPECT_EQ(a.stats().unmatched[StreamId(CameraRole::kCenter, StreamKind::kDepth)], 1);
}

}  // namespace
}  // namespace halfdr
