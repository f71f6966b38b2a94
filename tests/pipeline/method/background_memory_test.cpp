#include "halfdr/method/background_memory.h"

#include <cmath>
#include <cstdlib>
#include <string>

#include "halfdr/method/half_dr.h"
#include "halfdr/method/hidden_area.h"
#include "test_support.h"

namespace halfdr {
namespace {

const cv::Size kSize(16, 8);

cv::Mat Color(const cv::Scalar& bgr) { return cv::Mat(kSize, CV_8UC3, bgr); }
cv::Mat Depth(int mm) { return cv::Mat(kSize, CV_16UC1, cv::Scalar(mm)); }

// An arm over columns 6 to 9.
cv::Mat ArmMask() {
  cv::Mat mask = cv::Mat::zeros(kSize, CV_8UC1);
  mask(cv::Rect(6, 0, 4, kSize.height)).setTo(255);
  return mask;
}

cv::Vec3b MemoryColor(const BackgroundMemory& memory, int v, int u) {
  cv::Mat image, known;
  memory.Image(&image, &known);
  return image.at<cv::Vec3b>(v, u);
}

TEST(BackgroundMemoryTest, StartsFromThePastImageOfUnknownAge) {
  BackgroundMemory memory;
  memory.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  EXPECT_EQ(MemoryColor(memory, 3, 3), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(memory.SourceAt(3, 3), MemorySource::kPast);
  EXPECT_TRUE(std::isinf(memory.AgeAt(3, 3, 5.0)));
  BackgroundMemory empty;
  empty.Reset(cv::Mat(), cv::Mat(), kSize);
  cv::Mat image, known;
  empty.Image(&image, &known);
  EXPECT_EQ(cv::countNonZero(known), 0);
  EXPECT_EQ(empty.SourceAt(3, 3), MemorySource::kNone);
}

TEST(BackgroundMemoryTest, TheCenterReplacesWhatChangedOutsideTheArmAndItsEdge) {
  BackgroundMemoryParams params;
  params.edge_px = 1;
  BackgroundMemory memory(params);
  memory.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  memory.ObserveCenter(Color({100, 110, 120}), Depth(1500), ArmMask(), 2.0);
  EXPECT_EQ(MemoryColor(memory, 3, 2), cv::Vec3b(100, 110, 120));  // far from the arm
  EXPECT_EQ(memory.SourceAt(3, 2), MemorySource::kCenter);
  EXPECT_EQ(memory.depth_mm().at<std::uint16_t>(3, 2), 1500);
  EXPECT_DOUBLE_EQ(memory.AgeAt(3, 2, 2.5), 0.5);
  EXPECT_EQ(MemoryColor(memory, 3, 5), cv::Vec3b(10, 20, 30));  // the arm's edge, 1 px
  EXPECT_EQ(MemoryColor(memory, 3, 7), cv::Vec3b(10, 20, 30));  // under the arm
  EXPECT_EQ(MemoryColor(memory, 3, 11), cv::Vec3b(100, 110, 120));
}

TEST(BackgroundMemoryTest, NoiseIsAChangeButNoRegionChange) {
  // A frame that replaces single pixels and a one-pixel line (a sensor's noise along an
  // edge) marks them changed but no region; one that replaces a 3 x 3 patch marks that
  // patch a region. NearChange looks for the kind it is asked for.
  BackgroundMemoryParams params;
  params.change_radius_px = 2;
  BackgroundMemory memory(params);
  memory.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  memory.ObserveCenter(Color({10, 20, 30}), Depth(1500), cv::Mat(), 0.0);
  cv::Mat noisy = Color({10, 20, 30});
  noisy.at<cv::Vec3b>(1, 1) = cv::Vec3b(200, 20, 30);
  noisy.at<cv::Vec3b>(6, 12) = cv::Vec3b(200, 20, 30);
  noisy(cv::Rect(4, 0, 1, kSize.height)).setTo(cv::Scalar(200, 20, 30));  // a line, 1 px wide
  memory.ObserveCenter(noisy, Depth(1500), cv::Mat(), 0.1);
  EXPECT_EQ(cv::countNonZero(memory.changed()), 2 + kSize.height);
  EXPECT_EQ(cv::countNonZero(memory.changed_regions()), 0);
  cv::Mat near;
  memory.NearChange(cv::Rect(cv::Point(), kSize), &near, BackgroundMemory::ChangeKind::kRegions);
  EXPECT_EQ(cv::countNonZero(near), 0);
  memory.NearChange(cv::Rect(cv::Point(), kSize), &near, BackgroundMemory::ChangeKind::kAny);
  EXPECT_EQ(near.at<std::uint8_t>(3, 1), 255);  // 2 px from the noise at (1, 1)
  // A block moves: a 3 x 3 patch changes at once, besides new noise.
  cv::Mat moved = noisy.clone();
  moved(cv::Rect(10, 2, 3, 3)).setTo(cv::Scalar(60, 60, 60));
  moved.at<cv::Vec3b>(0, 14) = cv::Vec3b(0, 0, 0);
  memory.ObserveCenter(moved, Depth(1500), cv::Mat(), 0.2);
  EXPECT_EQ(cv::countNonZero(memory.changed_regions()), 9);
  EXPECT_EQ(cv::countNonZero(memory.changed_regions()(cv::Rect(10, 2, 3, 3))), 9);
  memory.NearChange(cv::Rect(cv::Point(), kSize), &near, BackgroundMemory::ChangeKind::kRegions);
  EXPECT_EQ(near.at<std::uint8_t>(3, 8), 255);   // 2 px from the patch
  EXPECT_EQ(near.at<std::uint8_t>(3, 7), 0);     // 3 px
  EXPECT_EQ(near.at<std::uint8_t>(0, 14), 255);  // the noise pixel is near the patch
}

TEST(BackgroundMemoryTest, ARegionIsThreePixelsAcrossBothWays) {
  // One frame replaces a block 3 wide and 2 high, one 2 wide and 3 high and one 3 x 3,
  // apart from each other: all 6 + 6 + 9 pixels are changed, and only the 3 x 3 block is
  // a region (the opening by a 3 x 3 square keeps what holds such a square).
  BackgroundMemory memory(BackgroundMemoryParams{});
  memory.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  memory.ObserveCenter(Color({10, 20, 30}), Depth(1500), cv::Mat(), 0.0);
  cv::Mat blocks = Color({10, 20, 30});
  const cv::Rect wide(1, 1, 3, 2), tall(6, 1, 2, 3), square(11, 3, 3, 3);
  for (const cv::Rect& block : {wide, tall, square}) blocks(block).setTo(cv::Scalar(60, 60, 60));
  memory.ObserveCenter(blocks, Depth(1500), cv::Mat(), 0.1);
  EXPECT_EQ(cv::countNonZero(memory.changed()), 6 + 6 + 9);
  EXPECT_EQ(cv::countNonZero(memory.changed_regions()(wide)), 0);
  EXPECT_EQ(cv::countNonZero(memory.changed_regions()(tall)), 0);
  EXPECT_EQ(cv::countNonZero(memory.changed_regions()(square)), 9);
  EXPECT_EQ(cv::countNonZero(memory.changed_regions()), 9);
}

TEST(BackgroundMemoryTest, AgreeingObservationsAreAveragedAndAChangeStartsAfresh) {
  BackgroundMemoryParams params;
  params.max_samples = 4;
  BackgroundMemory memory(params);
  memory.Reset(cv::Mat(), cv::Mat(), kSize);
  // Noise of +-4 levels around 100 on a wall at 1.5 m: the mean of the last four.
  const int levels[] = {104, 96, 104, 96, 104, 96};
  for (int k = 0; k < 6; ++k) memory.ObserveCenter(Color(cv::Scalar::all(levels[k])), Depth(1500 + k), cv::Mat(), k);
  const cv::Vec3b mean = MemoryColor(memory, 0, 0);
  EXPECT_NEAR(mean[0], 100, 1);
  EXPECT_DOUBLE_EQ(memory.AgeAt(0, 0, 5.0), 0.0);
  // A block lands 100 mm nearer: the same color, another surface.
  memory.ObserveCenter(Color(cv::Scalar::all(110)), Depth(1400), cv::Mat(), 6.0);
  EXPECT_EQ(MemoryColor(memory, 0, 0), cv::Vec3b(110, 110, 110));
  EXPECT_EQ(memory.depth_mm().at<std::uint16_t>(0, 0), 1400);
  // The light dims: the same depth, another color.
  memory.ObserveCenter(Color(cv::Scalar::all(60)), Depth(1400), cv::Mat(), 7.0);
  EXPECT_EQ(MemoryColor(memory, 0, 0), cv::Vec3b(60, 60, 60));
}

// The side cameras' recovered pixels of a frame, all at one depth and color.
HiddenArea Recovered(int mm, const cv::Scalar& bgr) {
  HiddenArea hidden;
  hidden.source = cv::Mat::zeros(kSize, CV_8UC1);
  hidden.cover_bgr = cv::Mat::zeros(kSize, CV_8UC3);
  hidden.depth_m = cv::Mat::zeros(kSize, CV_32FC1);
  const cv::Rect arm(6, 0, 4, kSize.height);
  hidden.source(arm).setTo(1);
  hidden.cover_bgr(arm).setTo(bgr);
  hidden.depth_m(arm).setTo(mm * 1e-3);
  return hidden;
}

BackgroundMemoryParams FromSides() {
  BackgroundMemoryParams params;
  params.replace_from_sides = true;
  return params;
}

TEST(BackgroundMemoryTest, ARecoveredPixelReplacesWhatTheCenterSawOnlyWhenConfirmed) {
  BackgroundMemory memory(FromSides());
  memory.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  memory.ObserveCenter(Color({50, 50, 50}), Depth(1500), cv::Mat(), 0.0);
  // One recovered match 300 mm off: a wrong match, or a change; it waits.
  memory.ObserveRecovered(Recovered(1200, {90, 90, 90}), 1.0);
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(50, 50, 50));
  EXPECT_EQ(memory.SourceAt(2, 7), MemorySource::kCenter);
  // The next frame agrees with it: the background changed.
  memory.ObserveRecovered(Recovered(1201, {91, 91, 91}), 2.0);
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(91, 91, 91));
  EXPECT_EQ(memory.SourceAt(2, 7), MemorySource::kLeft);
  EXPECT_EQ(memory.depth_mm().at<std::uint16_t>(2, 7), 1201);
  // An agreeing recovered pixel renews it, and keeps its color.
  memory.ObserveRecovered(Recovered(1205, {93, 93, 93}), 3.0);
  EXPECT_DOUBLE_EQ(memory.AgeAt(2, 7, 3.0), 0.0);
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(91, 91, 91));
  // Two disagreeing matches that are not in consecutive frames do not replace it (frame 5
  // recovers nothing there).
  memory.ObserveRecovered(Recovered(900, {200, 200, 200}), 4.0);
  HiddenArea nothing = Recovered(900, {200, 200, 200});
  nothing.source.setTo(0);
  memory.ObserveRecovered(nothing, 5.0);
  memory.ObserveRecovered(Recovered(900, {200, 200, 200}), 6.0);
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(91, 91, 91));
}

TEST(BackgroundMemoryTest, WithoutSidesARecoveredPixelOnlyRenewsOrFillsWhatIsNotHeld) {
  BackgroundMemoryParams params;
  params.replace_from_sides = false;
  BackgroundMemory memory(params);
  memory.Reset(cv::Mat(), cv::Mat(), kSize);
  memory.ObserveCenter(Color({150, 150, 150}), Depth(1500), cv::Mat(), 0.0);
  for (double t : {1.0, 2.0, 3.0}) memory.ObserveRecovered(Recovered(1200, {90, 90, 90}), t);
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(150, 150, 150));
  BackgroundMemory empty(params);
  empty.Reset(cv::Mat(), cv::Mat(), kSize);
  empty.ObserveRecovered(Recovered(1200, {90, 90, 90}), 1.0);
  EXPECT_EQ(MemoryColor(empty, 2, 7), cv::Vec3b(90, 90, 90));
  EXPECT_EQ(empty.SourceAt(2, 7), MemorySource::kLeft);
}

TEST(BackgroundMemoryTest, AnAgreeingMatchShowsTheMemorysColorAndADisagreeingOneItsOwn) {
  BackgroundMemory memory;
  memory.Reset(cv::Mat(), cv::Mat(), kSize);
  // The center saw 100 and 104 there (mean 102) before the arm came.
  memory.ObserveCenter(Color({100, 100, 100}), Depth(1200), cv::Mat(), 0.0);
  memory.ObserveCenter(Color({104, 104, 104}), Depth(1200), cv::Mat(), 0.1);
  HiddenArea agreeing = Recovered(1203, {97, 109, 99});
  EXPECT_EQ(memory.Steady(&agreeing, cv::Rect(0, 0, 6, kSize.height)), 0);  // a box beside the arm
  EXPECT_EQ(memory.Steady(&agreeing, cv::Rect(7, 0, 9, 2)), 3 * 2);
  EXPECT_EQ(agreeing.cover_bgr.at<cv::Vec3b>(2, 7), cv::Vec3b(97, 109, 99));  // outside that box
  EXPECT_EQ(memory.Steady(&agreeing), 4 * kSize.height);  // those 6 agree as well, with the mean
  EXPECT_EQ(agreeing.cover_bgr.at<cv::Vec3b>(2, 7), cv::Vec3b(102, 102, 102));
  EXPECT_EQ(agreeing.cover_bgr.at<cv::Vec3b>(2, 2), cv::Vec3b(0, 0, 0));  // not recovered: left alone
  // Another color, or another depth: a change (or a wrong match) keeps its own.
  HiddenArea other_color = Recovered(1200, {60, 100, 100});
  HiddenArea other_depth = Recovered(1000, {101, 101, 101});
  EXPECT_EQ(memory.Steady(&other_color), 0);
  EXPECT_EQ(memory.Steady(&other_depth), 0);
  EXPECT_EQ(other_color.cover_bgr.at<cv::Vec3b>(2, 7), cv::Vec3b(60, 100, 100));
  EXPECT_EQ(other_depth.cover_bgr.at<cv::Vec3b>(2, 7), cv::Vec3b(101, 101, 101));
  // Off: nothing changes.
  BackgroundMemoryParams off;
  off.steady = false;
  BackgroundMemory plain(off);
  plain.Reset(Color({100, 100, 100}), cv::Mat(), kSize);
  HiddenArea kept = Recovered(1200, {101, 101, 101});
  EXPECT_EQ(plain.Steady(&kept), 0);
  EXPECT_EQ(kept.cover_bgr.at<cv::Vec3b>(2, 7), cv::Vec3b(101, 101, 101));
}

// The mean is kept in sixteenths of a level; shown, it is rounded half up, the same in the
// memory's image and in a steadied cover: 100 and 101 average to 100.5, shown as 101, and
// 100, 100 and 101 (weights 1/2, then 1/3: 100 + 1/3) as 100.
TEST(BackgroundMemoryTest, TheMeanIsShownRoundedHalfUpInTheImageAndInASteadiedCover) {
  const struct {
    std::vector<double> levels;
    std::uint8_t shown;
  } cases[] = {{{100, 101}, 101}, {{100, 100, 101}, 100}};
  for (const auto& c : cases) {
    BackgroundMemory memory;
    memory.Reset(cv::Mat(), cv::Mat(), kSize);
    double t = 0;
    for (double level : c.levels) {
      memory.ObserveCenter(Color({level, level, level}), Depth(1200), cv::Mat(), t);
      t += 0.1;
    }
    EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(c.shown, c.shown, c.shown)) << c.levels.size() << " levels";
    HiddenArea agreeing = Recovered(1200, {100, 100, 100});
    EXPECT_EQ(memory.Steady(&agreeing), 4 * kSize.height);
    EXPECT_EQ(agreeing.cover_bgr.at<cv::Vec3b>(2, 7), cv::Vec3b(c.shown, c.shown, c.shown)) << c.levels.size() << " levels";
  }
}

TEST(BackgroundMemoryTest, ThreeFramesInARowWhenAskedFor) {
  BackgroundMemoryParams params = FromSides();
  params.confirm_frames = 3;
  params.change_radius_px = 0;  // the center saw no change here: replaced anywhere
  BackgroundMemory memory(params);
  memory.Reset(cv::Mat(), cv::Mat(), kSize);
  memory.ObserveCenter(Color({150, 150, 150}), Depth(1500), cv::Mat(), 0.0);
  memory.ObserveRecovered(Recovered(1200, {90, 90, 90}), 1.0);
  memory.ObserveRecovered(Recovered(1200, {90, 90, 90}), 2.0);
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(150, 150, 150));
  memory.ObserveRecovered(Recovered(1200, {90, 90, 90}), 3.0);
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(90, 90, 90));
}

TEST(BackgroundMemoryTest, AnAgreeingRecoveredPixelRenewsTheTimeAndKeepsTheCentersColor) {
  BackgroundMemory memory;
  memory.Reset(cv::Mat(), cv::Mat(), kSize);
  memory.ObserveCenter(Color({150, 150, 150}), Depth(1500), cv::Mat(), 0.0);
  memory.ObserveRecovered(Recovered(1505, {154, 150, 150}), 1.0);
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(150, 150, 150));
  EXPECT_EQ(memory.SourceAt(2, 7), MemorySource::kCenter);
  EXPECT_DOUBLE_EQ(memory.AgeAt(2, 7, 1.0), 0.0);
}

TEST(BackgroundMemoryTest, ARecoveredPixelReplacesThePastImageWhenItAgreesOrIsConfirmed) {
  BackgroundMemory memory;
  memory.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  memory.ObserveRecovered(Recovered(1200, {12, 20, 30}), 1.0);  // the past image's color
  EXPECT_EQ(MemoryColor(memory, 2, 7), cv::Vec3b(10, 20, 30));
  EXPECT_DOUBLE_EQ(memory.AgeAt(2, 7, 1.5), 0.5);  // seen again at 1 s
  // Where the center has seen nothing change, the past image is right: a confirmed match
  // of another color does not replace it.
  BackgroundMemory unchanged(FromSides());
  unchanged.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  unchanged.ObserveCenter(Color({10, 20, 30}), Depth(1200), ArmMask(), 0.5);
  unchanged.ObserveRecovered(Recovered(1200, {90, 90, 90}), 1.0);
  unchanged.ObserveRecovered(Recovered(1202, {91, 90, 90}), 2.0);
  EXPECT_EQ(MemoryColor(unchanged, 2, 7), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(unchanged.SourceAt(2, 7), MemorySource::kPast);
  // The center saw the background change beside the arm (column 2): now the match,
  // confirmed, replaces the past image.
  BackgroundMemory other(FromSides());
  other.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  cv::Mat changed = Color({10, 20, 30});
  changed(cv::Rect(2, 0, 1, kSize.height)).setTo(cv::Scalar(90, 90, 90));
  other.ObserveCenter(changed, Depth(1200), ArmMask(), 0.5);
  other.ObserveRecovered(Recovered(1200, {90, 90, 90}), 1.0);  // another color: it waits
  EXPECT_EQ(other.SourceAt(2, 7), MemorySource::kPast);
  other.ObserveRecovered(Recovered(1202, {91, 90, 90}), 2.0);
  EXPECT_EQ(MemoryColor(other, 2, 7), cv::Vec3b(91, 90, 90));
  // The same far from any change: with a radius of 2 px, column 7 is 5 px from column 2.
  BackgroundMemoryParams near = FromSides();
  near.change_radius_px = 2;
  BackgroundMemory far(near);
  far.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  far.ObserveCenter(changed, Depth(1200), ArmMask(), 0.5);
  far.ObserveRecovered(Recovered(1200, {90, 90, 90}), 1.0);
  far.ObserveRecovered(Recovered(1202, {91, 90, 90}), 2.0);
  EXPECT_EQ(MemoryColor(far, 2, 7), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(MemoryColor(far, 2, 6), cv::Vec3b(10, 20, 30));  // 4 px away
  // And with no radius, anywhere.
  near.change_radius_px = 0;
  BackgroundMemory anywhere(near);
  anywhere.Reset(Color({10, 20, 30}), cv::Mat(), kSize);
  anywhere.ObserveRecovered(Recovered(1200, {90, 90, 90}), 1.0);
  anywhere.ObserveRecovered(Recovered(1202, {91, 90, 90}), 2.0);
  EXPECT_EQ(MemoryColor(anywhere, 2, 7), cv::Vec3b(91, 90, 90));
}

// The center's observations run 16 pixels at a time where a row has them, one by one
// elsewhere. Every pixel's memory is its own, so a sequence of images and the same
// sequence transposed must leave transposed memories: the 37 wide rows go mostly through
// the vector path, the 13 wide ones through the scalar path only. Both vector builds run:
// the processor's (AVX2 where it has it) and the baseline's (HALFDR_SIMD=baseline).
TEST(BackgroundMemoryTest, SixteenPixelsAtATimeGiveWhatOneAtATimeGives) {
  for (const char* simd : {"", "baseline"}) {
    SCOPED_TRACE(std::string("HALFDR_SIMD=") + simd);
    ::setenv("HALFDR_SIMD", simd, 1);
    for (int edge_px : {0, 1}) {
      for (int max_samples : {8, 3}) {
        BackgroundMemoryParams params;
        params.edge_px = edge_px;
        params.max_samples = max_samples;
        BackgroundMemory wide(params), tall(params);
        const cv::Size size(37, 13);
        cv::Mat past(size, CV_8UC3);
        cv::randu(past, 0, 256);
        wide.Reset(past, cv::Mat(), size);
        tall.Reset(past.t(), cv::Mat(), cv::Size(size.height, size.width));
        cv::RNG random(static_cast<std::uint64_t>(7 + edge_px + max_samples));
        cv::Mat base(size, CV_8UC3), base_depth(size, CV_16UC1);
        random.fill(base, cv::RNG::UNIFORM, 0, 256);
        random.fill(base_depth, cv::RNG::UNIFORM, 300, 4000);
        for (int frame = 0; frame < 12; ++frame) {
          cv::Mat color = base.clone(), depth = base_depth.clone();
          cv::Mat noise(size, CV_16SC3);
          random.fill(noise, cv::RNG::UNIFORM, -20, 21);  // some within the color limit, some not
          cv::add(color, noise, color, cv::noArray(), CV_8UC3);
          cv::Mat depth_noise(size, CV_16SC1);
          random.fill(depth_noise, cv::RNG::UNIFORM, -40, 41);
          cv::add(depth, depth_noise, depth, cv::noArray(), CV_16UC1);
          cv::Mat holes(size, CV_8UC1);
          random.fill(holes, cv::RNG::UNIFORM, 0, 10);
          depth.setTo(0, holes == 0);  // one pixel in ten without depth
          if (frame == 6) {  // a change over a third of the image
            base(cv::Rect(0, 0, 12, 13)).setTo(cv::Scalar(200, 30, 90));
            base_depth(cv::Rect(0, 0, 12, 13)).setTo(900);
          }
          cv::Mat arm = cv::Mat::zeros(size, CV_8UC1);
          arm(cv::Rect(frame % 20, 2 + frame % 5, 9, 6)).setTo(255);
          wide.ObserveCenter(color, depth, arm, 0.1 * frame);
          tall.ObserveCenter(color.t(), depth.t(), arm.t(), 0.1 * frame);
        }
        cv::Mat wide_bgr, wide_known, tall_bgr, tall_known;
        wide.Image(&wide_bgr, &wide_known);
        tall.Image(&tall_bgr, &tall_known);
        const cv::Mat tall_bgr_t = tall_bgr.t(), tall_known_t = tall_known.t(), tall_depth_t = tall.depth_mm().t();
        EXPECT_EQ(cv::norm(wide_bgr, tall_bgr_t, cv::NORM_INF), 0) << edge_px << " " << max_samples;
        EXPECT_EQ(cv::norm(wide_known, tall_known_t, cv::NORM_INF), 0);
        EXPECT_EQ(cv::norm(wide.depth_mm(), tall_depth_t, cv::NORM_INF), 0);
        const cv::Mat tall_changed_t = tall.changed().t();
        EXPECT_EQ(cv::norm(wide.changed(), tall_changed_t, cv::NORM_INF), 0);
        EXPECT_GT(cv::countNonZero(wide.changed()), 0);
        int differing = 0;
        for (int v = 0; v < size.height; ++v) {
          for (int u = 0; u < size.width; ++u) {
            differing += wide.AgeAt(v, u, 2.0) != tall.AgeAt(u, v, 2.0) || wide.SourceAt(v, u) != tall.SourceAt(u, v);
          }
        }
        EXPECT_EQ(differing, 0);
        // And the sequence did change the memory: the center replaced most of the past.
        EXPECT_GT(cv::norm(wide_bgr, past, cv::NORM_L1), 100.0 * size.area());
      }
    }
  }
  ::unsetenv("HALFDR_SIMD");
}

}  // namespace
}  // namespace halfdr
