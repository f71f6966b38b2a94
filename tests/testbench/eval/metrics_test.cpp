// Pins the evaluation's figures (metrics.h) against values computed by hand: ColorError's
// PSNR and MAE; ScoreFrame's recovered / correct / recoverable counts, precision, recall,
// class c detection, confusion counts, mean depth errors and per-method / per-class color
// errors on a hand-built 4x4 frame (the half-pixel depth tolerance z^2 / (2 f b_K) of the
// source camera, and "correct" needing the source camera to see the pixel); the figures
// without true classes; Scores::Add and ToJson's absent figures; the changed region, its
// stale fills and its pixels unseen since their change; the arm area's IoU and the hidden
// arm pixels the foreground kept.
#include "halfdr/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "test_support.h"

namespace halfdr {
namespace {

using OC = OcclusionClass;
using PC = CoverClass;

// 20 log10(255) - 10 log10(mse): the PSNR of a mean squared error, peak 255.
double Psnr(double mse) { return 10.0 * std::log10(255.0 * 255.0 / mse); }

// Every null of the figures has its reason under an "absent" beside it (in its object or
// an enclosing one, keyed by the dotted path from there), and every reason names a null.
void Walk(const nlohmann::json& j, const std::string& path, std::vector<std::string>* nulls,
          std::vector<std::string>* reasons) {
  const auto join = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  if (j.is_null()) nulls->push_back(path);
  if (!j.is_object()) return;
  for (const auto& [key, value] : j.items()) {
    if (key != "absent") {
      Walk(value, join(key), nulls, reasons);
      continue;
    }
    for (const auto& [figure, why] : value.items()) {
      EXPECT_TRUE(why.is_string() && !why.get<std::string>().empty()) << join(figure);
      reasons->push_back(join(figure));
    }
  }
}

void ExpectEveryNullHasAReason(const nlohmann::json& j) {
  std::vector<std::string> nulls, reasons;
  Walk(j, "", &nulls, &reasons);
  for (const std::string& path : nulls) {
    EXPECT_NE(std::find(reasons.begin(), reasons.end(), path), reasons.end()) << path << " is null without a reason";
  }
  for (const std::string& path : reasons) {
    EXPECT_NE(std::find(nulls.begin(), nulls.end(), path), nulls.end()) << path << " has a reason but is not null";
  }
}

TEST(ColorErrorTest, OnePixelOffByTenInOneChannel) {
  // Four pixels, one channel of one pixel off by 10: squared 100, absolute 10 over
  // 4 px * 3 channels = 12 values. MSE = 100/12, PSNR = 10 log10(255^2 * 12 / 100) = 38.92 dB,
  // MAE = 10/12.
  ColorError e;
  e.Add(cv::Vec3b(110, 50, 60), cv::Vec3b(100, 50, 60));
  for (int i = 0; i < 3; ++i) e.Add(cv::Vec3b(7, 8, 9), cv::Vec3b(7, 8, 9));
  EXPECT_EQ(e.pixels, 4);
  EXPECT_DOUBLE_EQ(e.squared, 100.0);
  EXPECT_DOUBLE_EQ(e.absolute, 10.0);
  EXPECT_NEAR(e.psnr_db(), 10.0 * std::log10(255.0 * 255.0 * 12.0 / 100.0), 1e-12);
  EXPECT_NEAR(e.psnr_db(), 38.9226, 1e-4);
  EXPECT_NEAR(e.mae(), 10.0 / 12.0, 1e-12);
  // The sign of the difference does not matter.
  ColorError flipped;
  flipped.Add(cv::Vec3b(100, 50, 60), cv::Vec3b(110, 50, 60));
  EXPECT_DOUBLE_EQ(flipped.squared, 100.0);
  EXPECT_DOUBLE_EQ(flipped.absolute, 10.0);
}

TEST(ColorErrorTest, NoErrorIsInfiniteAndNoPixelsIsNaN) {
  ColorError exact;
  exact.Add(cv::Vec3b(1, 2, 3), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(exact.psnr_db(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(exact.mae(), 0.0);
  const ColorError none;
  EXPECT_TRUE(std::isnan(none.psnr_db()));
  EXPECT_TRUE(std::isnan(none.mae()));
}

TEST(ColorErrorTest, AddOfTwoAccumulationsEqualsOneOverBoth) {
  // first: (255 - 0)^2 * 3 over 1 px; second: 3^2 + 4^2 over 2 px. Both: 3 px,
  // squared 195075 + 25 = 195100, absolute 765 + 7 = 772.
  ColorError first, second, both;
  const cv::Vec3b a(255, 255, 255), b(0, 0, 0), c(10, 20, 30), d(13, 16, 30), e(5, 5, 5);
  first.Add(a, b);
  second.Add(c, d);
  second.Add(e, e);
  both.Add(a, b);
  both.Add(c, d);
  both.Add(e, e);
  first.Add(second);
  EXPECT_EQ(first.pixels, 3);
  EXPECT_DOUBLE_EQ(first.squared, 195100.0);
  EXPECT_DOUBLE_EQ(first.absolute, 772.0);
  EXPECT_EQ(first.pixels, both.pixels);
  EXPECT_DOUBLE_EQ(first.squared, both.squared);
  EXPECT_DOUBLE_EQ(first.absolute, both.absolute);
  EXPECT_DOUBLE_EQ(first.psnr_db(), Psnr(195100.0 / 9.0));
  EXPECT_DOUBLE_EQ(first.mae(), 772.0 / 9.0);
}

// One pixel of the hand-built frame.
struct Pixel {
  OC truth;
  PC pipeline;        // kNotArm: the pipeline did not take it for an arm pixel
  int source;         // hidden.source: 1 left, 2 right, 0 none
  double depth_mm;    // hidden.depth_m in mm
  cv::Vec3b cover;    // the pipeline's cover_bgr
};
using Layout = std::array<std::array<Pixel, 4>, 4>;  // [v][u]

const cv::Vec3b kTrue(100, 100, 100);   // the arm-free center view, everywhere
const cv::Vec3b kBlack(0, 0, 0);
const cv::Vec3b kWhite(255, 255, 255);
const cv::Vec3b kOff10(110, 100, 100);  // one channel off by 10
const cv::Vec3b kOff20(120, 120, 120);  // every channel off by 20
constexpr double kZ = 1000.0;           // true arm-free depth everywhere, mm
// f b = 100000 mm px: half a pixel of disparity at z = 1000 mm is z^2 / (2 f b) = 5 mm.
constexpr double kFb = 100000.0;

// The main frame. Tolerance 5 mm on both sides.
//   row 0: not arm; not arm taken for own_side (confusion only); no background sent to
//          the past (confusion only); not arm.
//   row 1: class a, all recovered: left exact (correct); left +4.9 mm (just inside:
//          correct); left +5.1 mm (just outside: wrong); the RIGHT camera exact (wrong: the
//          right camera does not see class a). The third is 10 off in one channel.
//   row 2: class b right exact (correct); both left +3 mm (correct); both sent to the
//          past (not recovered); class b the pipeline missed (cover black).
//   row 3: class c to the past; class c "found" by the left at +20 mm (wrong, cover 20
//          off in every channel); class c to the past; not arm.
Layout MainLayout() {
  return {{{{{OC::kNotArm, PC::kNotArm, 0, 0, kBlack},
             {OC::kNotArm, PC::kOwnSide, 1, kZ, kWhite},
             {OC::kNoBackground, PC::kPast, 0, 0, kWhite},
             {OC::kNotArm, PC::kNotArm, 0, 0, kBlack}}},
           {{{OC::kLeftOnly, PC::kOwnSide, 1, kZ, kTrue},
             {OC::kLeftOnly, PC::kOwnSide, 1, kZ + 4.9, kTrue},
             {OC::kLeftOnly, PC::kOwnSide, 1, kZ + 5.1, kOff10},
             {OC::kLeftOnly, PC::kLeftFromRight, 2, kZ, kTrue}}},
           {{{OC::kRightOnly, PC::kOwnSide, 2, kZ, kTrue},
             {OC::kBoth, PC::kOwnSide, 1, kZ + 3.0, kTrue},
             {OC::kBoth, PC::kPast, 0, 0, kTrue},
             {OC::kRightOnly, PC::kNotArm, 0, 0, kBlack}}},
           {{{OC::kNeither, PC::kPast, 0, 0, kTrue},
             {OC::kNeither, PC::kRightFromLeft, 1, kZ + 20.0, kOff20},
             {OC::kNeither, PC::kPast, 0, 0, kTrue},
             {OC::kNotArm, PC::kNotArm, 0, 0, kBlack}}}}};
}

// A frame without arm pixels, to set a few by hand.
Layout EmptyLayout() {
  Layout layout;
  for (auto& row : layout) {
    for (Pixel& p : row) p = {OC::kNotArm, PC::kNotArm, 0, 0, kBlack};
  }
  return layout;
}

struct Frame {
  TruthFrame truth;
  HalfDrResult result;
  Baselines baselines;
};

// past_only (90, 100, 100): 10 off in one channel everywhere; homography black: 100 off in
// every channel; inpaint exact.
Frame MakeFrame(const Layout& layout) {
  Frame f;
  f.truth.arm_free_bgr = cv::Mat(4, 4, CV_8UC3, cv::Scalar(kTrue[0], kTrue[1], kTrue[2]));
  f.truth.arm_free_depth_mm = cv::Mat(4, 4, CV_16UC1, cv::Scalar(kZ));
  f.truth.truth_class = cv::Mat::zeros(4, 4, CV_8UC1);
  f.truth.arm_mask.center() = cv::Mat::zeros(4, 4, CV_8UC1);
  f.result.class_map = cv::Mat::zeros(4, 4, CV_8UC1);
  f.result.cover_bgr = cv::Mat::zeros(4, 4, CV_8UC3);
  f.result.hidden.source = cv::Mat::zeros(4, 4, CV_8UC1);
  f.result.hidden.depth_m = cv::Mat::zeros(4, 4, CV_32FC1);
  for (int v = 0; v < 4; ++v) {
    for (int u = 0; u < 4; ++u) {
      const Pixel& p = layout[static_cast<std::size_t>(v)][static_cast<std::size_t>(u)];
      f.truth.truth_class.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(p.truth);
      f.truth.arm_mask.center().at<std::uint8_t>(v, u) = p.truth == OC::kNotArm ? 0 : 255;
      f.result.class_map.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(p.pipeline);
      f.result.cover_bgr.at<cv::Vec3b>(v, u) = p.cover;
      f.result.hidden.source.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(p.source);
      f.result.hidden.depth_m.at<float>(v, u) = static_cast<float>(p.depth_mm / 1e3);
    }
  }
  f.result.times.arm_area_ms = 4.0;
  f.baselines.past_only = cv::Mat(4, 4, CV_8UC3, cv::Scalar(90, 100, 100));
  f.baselines.homography = cv::Mat::zeros(4, 4, CV_8UC3);
  f.baselines.inpaint = f.truth.arm_free_bgr.clone();
  return f;
}

// A deep copy: cv::Mat copies share their pixels.
Frame Clone(const Frame& f) {
  Frame c = f;
  c.result.class_map = f.result.class_map.clone();
  c.result.hidden.source = f.result.hidden.source.clone();
  c.result.hidden.depth_m = f.result.hidden.depth_m.clone();
  return c;
}

Scores Score(const Frame& f, std::array<double, 2> fb = {kFb, kFb}) {
  return ScoreFrame(f.truth, f.result, f.baselines, fb);
}

std::size_t I(PC c) { return static_cast<std::size_t>(c); }
std::size_t I(OC c) { return static_cast<std::size_t>(c); }
std::size_t I(CoverMethod m) { return static_cast<std::size_t>(m); }

TEST(ScoreFrameTest, CountsPrecisionRecallAndClassCByHand) {
  const Scores s = Score(MakeFrame(MainLayout()));
  EXPECT_EQ(s.frames, 1);
  EXPECT_EQ(s.frames_with_classes, 1);
  EXPECT_TRUE(s.classes_absent.empty());
  // recoverable: 4 a + 2 b + 2 both = 8. recovered: rows 1 (4), 2 (2: u = 0, 1), 3 (1) = 7.
  // correct: (1,0), (1,1) just inside, (2,0), (2,1) = 4.
  EXPECT_EQ(s.recoverable, 8);
  EXPECT_EQ(s.recovered, 7);
  EXPECT_EQ(s.correct, 4);
  EXPECT_EQ(s.class_c, 3);
  EXPECT_EQ(s.class_c_to_past, 2);
  EXPECT_DOUBLE_EQ(s.precision(), 4.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.recall(), 4.0 / 8.0);
  EXPECT_DOUBLE_EQ(s.class_c_detection(), 2.0 / 3.0);
  // Depth errors: correct 0 + 4.9 + 0 + 3 = 7.9 mm; wrong 5.1 + 0 + 20 = 25.1 mm (float depths).
  EXPECT_NEAR(s.depth_error_correct_mm, 7.9, 1e-3);
  EXPECT_NEAR(s.depth_error_wrong_mm, 25.1, 1e-3);
  EXPECT_DOUBLE_EQ(s.times.arm_area_ms, 4.0);
}

TEST(ScoreFrameTest, ConfusionCountsEveryPixelThePipelineTookForArm) {
  const Scores s = Score(MakeFrame(MainLayout()));
  std::array<std::array<std::int64_t, 6>, 7> want{};
  want[I(PC::kOwnSide)][I(OC::kNotArm)] = 1;       // (0,1)
  want[I(PC::kPast)][I(OC::kNoBackground)] = 1;    // (0,2)
  want[I(PC::kOwnSide)][I(OC::kLeftOnly)] = 3;     // (1,0..2)
  want[I(PC::kLeftFromRight)][I(OC::kLeftOnly)] = 1;
  want[I(PC::kOwnSide)][I(OC::kRightOnly)] = 1;    // (2,0); (2,3) has pipeline class 0
  want[I(PC::kOwnSide)][I(OC::kBoth)] = 1;
  want[I(PC::kPast)][I(OC::kBoth)] = 1;
  want[I(PC::kPast)][I(OC::kNeither)] = 2;
  want[I(PC::kRightFromLeft)][I(OC::kNeither)] = 1;
  EXPECT_EQ(s.confusion, want);
  const nlohmann::json j = s.ToJson();
  EXPECT_EQ(j["confusion"][ToString(PC::kOwnSide)][ToString(OC::kLeftOnly)], 3);
  EXPECT_EQ(j["confusion"][ToString(PC::kPast)][ToString(OC::kNeither)], 2);
  EXPECT_EQ(j["confusion"][ToString(PC::kRightFromLeft)][ToString(OC::kBoth)], 0);
  EXPECT_FALSE(j["confusion"].contains(ToString(PC::kNotArm)));
}

TEST(ScoreFrameTest, ColorErrorsPerMethodAndPerTrueClass) {
  const Scores s = Score(MakeFrame(MainLayout()));
  // Scored: the 11 pixels of class a, b, both, c (rows 1-3 but (3,3)); not the not_arm
  // and no_background pixels of row 0 even though their covers are wrong.
  // Pipeline: (1,2) 10 off in one channel: 100; (2,3) black: 3 * 100^2 = 30000;
  // (3,1) 20 off in 3 channels: 1200. Squared 31300, absolute 10 + 300 + 60 = 370, over 33.
  const ColorError& pipe = s.color[I(CoverMethod::kPipeline)];
  EXPECT_EQ(pipe.pixels, 11);
  EXPECT_DOUBLE_EQ(pipe.squared, 31300.0);
  EXPECT_NEAR(pipe.psnr_db(), Psnr(31300.0 / 33.0), 1e-9);
  EXPECT_NEAR(pipe.mae(), 370.0 / 33.0, 1e-12);
  // Per class: a 100 over 4 px (MSE 100/12); b 30000 over 2 px (MSE 5000); both exact
  // (+inf); c 1200 over 3 px (MSE 1200/9); no_background never scored.
  const auto& by = s.color_by_class[I(CoverMethod::kPipeline)];
  EXPECT_NEAR(by[I(OC::kLeftOnly)].psnr_db(), Psnr(100.0 / 12.0), 1e-9);
  EXPECT_NEAR(by[I(OC::kRightOnly)].psnr_db(), Psnr(5000.0), 1e-9);
  EXPECT_EQ(by[I(OC::kBoth)].psnr_db(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(by[I(OC::kBoth)].pixels, 2);
  EXPECT_NEAR(by[I(OC::kNeither)].psnr_db(), Psnr(1200.0 / 9.0), 1e-9);
  EXPECT_EQ(by[I(OC::kNoBackground)].pixels, 0);
  EXPECT_EQ(by[I(OC::kNotArm)].pixels, 0);
  // past_only: 10 off in one channel at all 11 px: MSE 1100 / 33 = 100/3. homography:
  // black, MSE 100^2. inpaint: exact.
  EXPECT_NEAR(s.color[I(CoverMethod::kPastOnly)].psnr_db(), Psnr(100.0 / 3.0), 1e-9);
  EXPECT_NEAR(s.color[I(CoverMethod::kHomography)].psnr_db(), Psnr(10000.0), 1e-9);
  EXPECT_NEAR(s.color[I(CoverMethod::kHomography)].mae(), 100.0, 1e-12);
  EXPECT_EQ(s.color[I(CoverMethod::kInpaint)].mae(), 0.0);
  EXPECT_NEAR(s.color_by_class[I(CoverMethod::kPastOnly)][I(OC::kNeither)].psnr_db(), Psnr(100.0 / 3.0), 1e-9);

  const nlohmann::json j = s.ToJson();
  EXPECT_NEAR(j["psnr_db"]["pipeline"].get<double>(), Psnr(31300.0 / 33.0), 1e-9);
  EXPECT_NEAR(j["color_mae"]["pipeline"].get<double>(), 370.0 / 33.0, 1e-12);
  EXPECT_NEAR(j["psnr_db"]["past_only"].get<double>(), Psnr(100.0 / 3.0), 1e-9);
  EXPECT_TRUE(j["psnr_db"]["inpaint"].is_null());  // perfect: +inf is written as null
  EXPECT_EQ(j["color_mae"]["inpaint"], 0.0);
  EXPECT_NEAR(j["psnr_db_by_true_class"]["pipeline"]["a_left_only"].get<double>(), Psnr(100.0 / 12.0), 1e-9);
  EXPECT_NEAR(j["psnr_db_by_true_class"]["pipeline"]["b_right_only"].get<double>(), Psnr(5000.0), 1e-9);
  EXPECT_TRUE(j["psnr_db_by_true_class"]["pipeline"]["both"].is_null());
  EXPECT_TRUE(j["psnr_db_by_true_class"]["pipeline"]["no_background"].is_null());
  EXPECT_NEAR(j["color_mae_by_true_class"]["pipeline"]["c_neither"].get<double>(), 60.0 / 9.0, 1e-12);
}

TEST(ScoreFrameTest, JsonHasTheFiguresAndTheMeanDepthErrors) {
  const nlohmann::json j = Score(MakeFrame(MainLayout())).ToJson();
  EXPECT_EQ(j["frames"], 1);
  EXPECT_DOUBLE_EQ(j["precision"].get<double>(), 4.0 / 7.0);
  EXPECT_DOUBLE_EQ(j["recall"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["class_c_detection"].get<double>(), 2.0 / 3.0);
  EXPECT_EQ(j["recovered_pixels"], 7);
  EXPECT_EQ(j["correct_pixels"], 4);
  EXPECT_EQ(j["recoverable_pixels"], 8);
  EXPECT_EQ(j["class_c_pixels"], 3);
  // Means: 7.9 / 4 correct, 25.1 / 3 wrong.
  EXPECT_NEAR(j["depth_error_mm"]["correct"].get<double>(), 7.9 / 4.0, 1e-3);
  EXPECT_NEAR(j["depth_error_mm"]["wrong"].get<double>(), 25.1 / 3.0, 1e-3);
  EXPECT_DOUBLE_EQ(j["ms_per_frame"]["arm_area"].get<double>(), 4.0);
  // The only nulls: the class without pixels and the exact PSNRs (class both's, and the
  // test's baselines that equal the truth), each with its reason.
  ExpectEveryNullHasAReason(j);
  EXPECT_EQ(j["absent"]["psnr_db_by_true_class.pipeline.both"], kExact);
  for (const auto& [path, why] : j["absent"].items()) {
    if (why == kExact) {
      EXPECT_EQ(path.rfind("psnr_db", 0), 0u) << path;
    } else {
      EXPECT_NE(path.find("by_true_class"), std::string::npos) << path;
      EXPECT_EQ(why, "no pixels of true class no_background") << path;
    }
  }
  EXPECT_FALSE(j.contains("changed"));
}

TEST(ScoreFrameTest, APsnrWithoutErrorIsNullWithTheReasonExact) {
  Frame f = MakeFrame(MainLayout());
  f.baselines.past_only = f.truth.arm_free_bgr.clone();  // the past image is the truth
  const nlohmann::json j = Score(f).ToJson();
  EXPECT_TRUE(j["psnr_db"]["past_only"].is_null());
  EXPECT_EQ(j["absent"]["psnr_db.past_only"], kExact);
  EXPECT_DOUBLE_EQ(j["color_mae"]["past_only"].get<double>(), 0.0);
  ExpectEveryNullHasAReason(j);
}

TEST(ScoreFrameTest, TheToleranceIsTheSourceCamerasHalfPixel) {
  // Two class-both pixels, each recovered 4 mm too far (1004 mm): one by the left camera,
  // one by the right. With f b = 100000 (left) and 200000 (right) mm px the tolerances at
  // 1000 mm are 1000^2 / 200000 = 5 mm and 1000^2 / 400000 = 2.5 mm: the left match is
  // correct, the right one wrong. Swapping the rig swaps them.
  Layout layout = EmptyLayout();
  layout[1][1] = {OC::kBoth, PC::kOwnSide, 1, kZ + 4.0, kTrue};
  layout[1][2] = {OC::kBoth, PC::kOwnSide, 2, kZ + 4.0, kTrue};
  const Frame f = MakeFrame(layout);
  const Scores wide_left = Score(f, {100000.0, 200000.0});
  EXPECT_EQ(wide_left.recovered, 2);
  EXPECT_EQ(wide_left.correct, 1);
  EXPECT_NEAR(wide_left.depth_error_correct_mm, 4.0, 1e-3);
  EXPECT_NEAR(wide_left.depth_error_wrong_mm, 4.0, 1e-3);
  Frame left_only = Clone(f);
  left_only.result.hidden.source.at<std::uint8_t>(1, 2) = 1;
  EXPECT_EQ(Score(left_only, {100000.0, 200000.0}).correct, 2);
  Frame right_only = Clone(f);
  right_only.result.hidden.source.at<std::uint8_t>(1, 1) = 2;
  EXPECT_EQ(Score(right_only, {100000.0, 200000.0}).correct, 0);
  EXPECT_EQ(Score(right_only, {200000.0, 100000.0}).correct, 2);
  // A side the rig lacks (f b = 0) finds nothing correct, even at the exact depth.
  Frame exact = Clone(f);
  exact.result.hidden.depth_m.setTo(cv::Scalar(kZ / 1e3));
  EXPECT_EQ(Score(exact, {kFb, 0.0}).correct, 1);
  EXPECT_EQ(Score(exact, {0.0, kFb}).correct, 1);
  EXPECT_EQ(Score(exact, {kFb, kFb}).correct, 2);
}

// The main frame without its true classes: scored over the true center arm mask.
Frame WithoutClasses(const std::string& why) {
  Frame f = MakeFrame(MainLayout());
  f.truth.truth_class = cv::Mat();
  f.truth.classes_absent = why;
  // Arm mask: row 1 only, the 4 class-a pixels; the pipeline's (1,2) is 10 off in one channel.
  f.truth.arm_mask.center() = cv::Mat::zeros(4, 4, CV_8UC1);
  f.truth.arm_mask.center().row(1).setTo(255);
  f.baselines.past_only = cv::Mat();
  return f;
}

TEST(ScoreFrameTest, WithoutTrueClassesColorsAreOverTheArmMaskAndTheClassFiguresAbsent) {
  const Scores s = Score(WithoutClasses("no truth_class image"));
  EXPECT_EQ(s.frames_with_classes, 0);
  EXPECT_EQ(s.classes_absent, "no truth_class image");
  EXPECT_EQ(s.past_absent, "no past image");
  EXPECT_EQ(s.recovered, 0);
  EXPECT_EQ(s.recoverable, 0);
  EXPECT_EQ(s.class_c, 0);
  EXPECT_EQ(s.confusion, (std::array<std::array<std::int64_t, 6>, 7>{}));
  // 4 px, 100 squared: MSE 100/12 (row 3's 20-off pixel is outside the mask).
  EXPECT_EQ(s.color[I(CoverMethod::kPipeline)].pixels, 4);
  EXPECT_NEAR(s.color[I(CoverMethod::kPipeline)].psnr_db(), Psnr(100.0 / 12.0), 1e-9);
  EXPECT_NEAR(s.color[I(CoverMethod::kHomography)].psnr_db(), Psnr(10000.0), 1e-9);
  EXPECT_EQ(s.color[I(CoverMethod::kPastOnly)].pixels, 0);

  const nlohmann::json j = s.ToJson();
  for (const char* key : {"precision", "recall", "class_c_detection"}) {
    EXPECT_TRUE(j[key].is_null()) << key;
    EXPECT_EQ(j["absent"][key], "no truth_class image") << key;
  }
  EXPECT_EQ(j["absent"]["confusion"], "no truth_class image");
  EXPECT_EQ(j["absent"]["psnr_db_by_true_class"], "no truth_class image");
  EXPECT_TRUE(j["confusion"].is_null());
  EXPECT_TRUE(j["psnr_db_by_true_class"].is_null());
  EXPECT_EQ(j["absent"]["depth_error_mm.correct"], "no correct recovered pixels");
  ExpectEveryNullHasAReason(j);
  EXPECT_NEAR(j["psnr_db"]["pipeline"].get<double>(), Psnr(100.0 / 12.0), 1e-9);
  EXPECT_TRUE(j["psnr_db"]["past_only"].is_null());
  EXPECT_TRUE(j["color_mae"]["past_only"].is_null());
  EXPECT_EQ(j["absent"]["psnr_db.past_only"], "no past image");
  EXPECT_TRUE(j["depth_error_mm"]["correct"].is_null());
  EXPECT_TRUE(j["depth_error_mm"]["wrong"].is_null());
  // Without a reason the frame still says why.
  EXPECT_EQ(Score(WithoutClasses("")).classes_absent, "no true classes");
}

TEST(ScoresTest, AddSumsCountsAndPartlyClassedFramesMakeClassFiguresAbsent) {
  const Scores one = Score(MakeFrame(MainLayout()));
  Scores total;
  total.Add(one);
  total.Add(one);
  EXPECT_EQ(total.frames, 2);
  EXPECT_EQ(total.frames_with_classes, 2);
  EXPECT_EQ(total.recovered, 14);
  EXPECT_EQ(total.correct, 8);
  EXPECT_EQ(total.recoverable, 16);
  EXPECT_EQ(total.class_c, 6);
  EXPECT_EQ(total.class_c_to_past, 4);
  EXPECT_EQ(total.confusion[I(PC::kOwnSide)][I(OC::kLeftOnly)], 6);
  EXPECT_NEAR(total.depth_error_correct_mm, 15.8, 2e-3);
  EXPECT_NEAR(total.depth_error_wrong_mm, 50.2, 2e-3);
  EXPECT_EQ(total.color[I(CoverMethod::kPipeline)].pixels, 22);
  EXPECT_EQ(total.color_by_class[I(CoverMethod::kPipeline)][I(OC::kRightOnly)].pixels, 4);
  nlohmann::json j = total.ToJson();
  EXPECT_DOUBLE_EQ(j["precision"].get<double>(), 8.0 / 14.0);
  EXPECT_DOUBLE_EQ(j["ms_per_frame"]["arm_area"].get<double>(), 4.0);  // 8 ms over 2 frames
  EXPECT_NEAR(j["depth_error_mm"]["correct"].get<double>(), 15.8 / 8.0, 1e-3);
  EXPECT_NEAR(j["depth_error_mm"]["wrong"].get<double>(), 50.2 / 6.0, 1e-3);

  // A third frame without classes: counts still add, the class figures are absent.
  total.Add(Score(WithoutClasses("no truth_class image")));
  EXPECT_EQ(total.frames, 3);
  EXPECT_EQ(total.frames_with_classes, 2);
  EXPECT_EQ(total.past_absent, "no past image");
  // Pipeline colors: 2 * 31300 + 100 squared over 22 + 4 px.
  EXPECT_EQ(total.color[I(CoverMethod::kPipeline)].pixels, 26);
  EXPECT_NEAR(total.color[I(CoverMethod::kPipeline)].psnr_db(), Psnr(62700.0 / 78.0), 1e-9);
  j = total.ToJson();
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["recovered_pixels"], 14);
  const std::string why = "true classes for only 2 of 3 frames (no truth_class image)";
  for (const char* key : {"precision", "recall", "class_c_detection"}) {
    EXPECT_TRUE(j[key].is_null()) << key;
    EXPECT_EQ(j["absent"][key], why) << key;
  }
  EXPECT_TRUE(j["confusion"].is_null());
  ExpectEveryNullHasAReason(j);
  EXPECT_EQ(j["absent"]["psnr_db.past_only"], "no past image");
}

TEST(ScoreFrameTest, TheChangedRegionHasItsOwnColorErrorsAndPastShare) {
  Frame f = MakeFrame(MainLayout());
  f.truth.changed = cv::Mat::zeros(4, 4, CV_8UC1);
  f.truth.changed.at<std::uint8_t>(0, 0) = 255;  // not an arm pixel: not counted
  f.truth.changed.at<std::uint8_t>(1, 2) = 255;  // recovered, 10 off in one channel
  f.truth.changed.at<std::uint8_t>(3, 0) = 255;  // filled from the past, exact
  const Scores s = Score(f);
  EXPECT_EQ(s.changed, 2);
  EXPECT_EQ(s.changed_from_past, 1);
  // Pipeline: 100 over 2 px * 3 = MSE 100/6. past_only: 100 at each of the 2 px: MSE 200/6.
  EXPECT_EQ(s.color_changed[I(CoverMethod::kPipeline)].pixels, 2);
  EXPECT_NEAR(s.color_changed[I(CoverMethod::kPipeline)].psnr_db(), Psnr(100.0 / 6.0), 1e-9);
  EXPECT_NEAR(s.color_changed[I(CoverMethod::kPastOnly)].psnr_db(), Psnr(200.0 / 6.0), 1e-9);
  // The whole-area figures do not change.
  EXPECT_NEAR(s.color[I(CoverMethod::kPipeline)].psnr_db(), Psnr(31300.0 / 33.0), 1e-9);
  const nlohmann::json j = s.ToJson();
  EXPECT_EQ(j["changed"]["pixels"], 2);
  EXPECT_DOUBLE_EQ(j["changed"]["pipeline_from_past"].get<double>(), 0.5);
  EXPECT_NEAR(j["changed"]["psnr_db"]["pipeline"].get<double>(), Psnr(100.0 / 6.0), 1e-9);
  EXPECT_TRUE(j["changed"]["psnr_db"]["inpaint"].is_null());
  Scores twice = s;
  twice.Add(s);
  EXPECT_EQ(twice.changed, 4);
  EXPECT_EQ(twice.changed_from_past, 2);
  EXPECT_EQ(twice.color_changed[I(CoverMethod::kPipeline)].pixels, 4);
}


// A frame whose arm pixels are all changed since the past image: every pixel not arm but
// the six of rows 1 and 2 (u < 3), scored at t = 10 s. Row 1 and (2, 0) are filled
// (CoverClass kPast or kStale); (2, 1) and (2, 2) were recovered by the left camera.
Frame ChangedFrame() {
  Layout layout = EmptyLayout();
  for (int u = 0; u < 3; ++u) layout[1][static_cast<std::size_t>(u)] = {OC::kNeither, PC::kPast, 0, 0, kTrue};
  layout[2][0] = {OC::kNeither, PC::kStale, 0, 0, kTrue};
  layout[2][1] = {OC::kBoth, PC::kOwnSide, 1, kZ, kTrue};
  layout[2][2] = {OC::kBoth, PC::kOwnSide, 1, kZ, kTrue};
  Frame f = MakeFrame(layout);
  f.truth.t_s = 10.0;
  f.truth.changed = cv::Mat::zeros(4, 4, CV_8UC1);
  f.truth.changed(cv::Rect(0, 1, 3, 2)).setTo(255);
  f.truth.last_change_s = cv::Mat(4, 4, CV_64FC1, cv::Scalar(4.0));  // 6 s before t
  f.truth.last_seen_s = cv::Mat(4, 4, CV_64FC1, cv::Scalar(9.0));    // seen since, unless set below
  f.result.age_s = cv::Mat(4, 4, CV_32FC1, cv::Scalar(0.0));
  return f;
}

TEST(ScoreFrameTest, FilledContentOlderThanTheChangeIsStaleAndContentFromTheChangeIsNot) {
  // The pixels changed 6 s ago. Filled ages: (1,0) 5.5 s (fresh), (1,1) exactly 6 s (taken
  // at the change: not older, fresh), (1,2) 6.5 s (stale); (2,0) -1, the inpainted (never
  // stale). The recovered (2,1) is not filled, whatever its age. All ages are exact floats.
  Frame f = ChangedFrame();
  f.result.age_s.at<float>(1, 0) = 5.5f;
  f.result.age_s.at<float>(1, 1) = 6.0f;
  f.result.age_s.at<float>(1, 2) = 6.5f;
  f.result.age_s.at<float>(2, 0) = -1.0f;
  f.result.age_s.at<float>(2, 1) = 100.0f;
  const Scores s = Score(f);
  EXPECT_EQ(s.changed, 6);
  EXPECT_EQ(s.changed_from_past, 4);
  EXPECT_EQ(s.changed_from_stale, 1);
  EXPECT_DOUBLE_EQ(s.ToJson()["changed"]["pipeline_from_stale"].get<double>(), 1.0 / 6.0);
  // The past image's own pixels have an unknown age: older than any change.
  f.result.age_s.at<float>(1, 1) = std::numeric_limits<float>::infinity();
  EXPECT_EQ(Score(f).changed_from_stale, 2);
  // Without an age image every filled pixel is the past image's: all four are stale.
  f.result.age_s = cv::Mat();
  EXPECT_EQ(Score(f).changed_from_stale, 4);
}

TEST(ScoreFrameTest, AChangedPixelIsUnseenOnlyWhenNoSensorSawItAtOrAfterItsChange) {
  // Changed at 4 s. Last seen: (1,0) 3 s (before: unseen); (1,1) 4 s, the frame of the
  // change itself (ChangeClock stamps both with that frame's t: seen); (1,2) never
  // (-inf: unseen); the rest 9 s (seen). The unseen count does not depend on the fill.
  Frame f = ChangedFrame();
  f.truth.last_seen_s.at<double>(1, 0) = 3.0;
  f.truth.last_seen_s.at<double>(1, 1) = 4.0;
  f.truth.last_seen_s.at<double>(1, 2) = -std::numeric_limits<double>::infinity();
  f.truth.last_seen_s.at<double>(2, 1) = 3.5;  // recovered, but not seen since the change: unseen
  const Scores s = Score(f);
  EXPECT_EQ(s.changed, 6);
  EXPECT_EQ(s.changed_unseen, 3);
  EXPECT_DOUBLE_EQ(s.ToJson()["changed"]["unseen_since_change"].get<double>(), 3.0 / 6.0);
  // Outside the changed region nothing counts, however long unseen.
  f.truth.last_seen_s.at<double>(0, 0) = 0.0;
  EXPECT_EQ(Score(f).changed_unseen, 3);
  // Without the clock's images (nothing has changed per ChangeClock) none is unseen.
  f.truth.last_seen_s = cv::Mat();
  EXPECT_EQ(Score(f).changed_unseen, 0);
}

// The arm-area frame: the true arm is rows 1-2, u = 0..2 (6 px); the pipeline's arm mask is
// rows 1-2, u = 1..3 (6 px), 4 px shared. The pipeline keeps three pixels live
// (CoverClass kForeground): (0,0) outside both masks, (1,3) in its mask only, (1,0) in the
// true arm only.
Frame ArmAreaFrame() {
  Layout layout = EmptyLayout();
  for (std::size_t v = 1; v <= 2; ++v) {
    for (std::size_t u = 0; u < 3; ++u) layout[v][u] = {OC::kBoth, PC::kOwnSide, 1, kZ, kTrue};
  }
  layout[0][0].pipeline = PC::kForeground;
  layout[1][3].pipeline = PC::kForeground;
  layout[1][0].pipeline = PC::kForeground;
  Frame f = MakeFrame(layout);
  f.result.arm.center().mask = cv::Mat::zeros(4, 4, CV_8UC1);
  f.result.arm.center().mask(cv::Rect(1, 1, 3, 2)).setTo(255);
  return f;
}

TEST(ScoreFrameTest, ArmAreaIouAndTheHiddenArmPixelsTheForegroundKept) {
  const Scores s = Score(ArmAreaFrame());
  EXPECT_EQ(s.arm_true, 6);
  EXPECT_EQ(s.arm_pipeline, 6);
  EXPECT_EQ(s.arm_both, 4);
  // IoU: 4 shared over 6 + 6 - 4 = 8 in either.
  EXPECT_DOUBLE_EQ(s.arm_iou(), 0.5);
  // Hidden: the model's arm (its mask, or kept live) where the truth sees no arm: (1,3),
  // (2,3) of the mask and (0,0) kept live; kept: (0,0) and (1,3). (1,0) is true arm.
  EXPECT_EQ(s.arm_hidden, 3);
  EXPECT_EQ(s.arm_hidden_kept, 2);
  const nlohmann::json j = s.ToJson();
  EXPECT_DOUBLE_EQ(j["arm_area"]["iou"].get<double>(), 0.5);
  EXPECT_EQ(j["arm_area"]["true_pixels"], 6);
  EXPECT_EQ(j["arm_area"]["pipeline_pixels"], 6);
  EXPECT_EQ(j["arm_area"]["hidden_by_foreground_pixels"], 3);
  EXPECT_EQ(j["arm_area"]["foreground_kept_pixels"], 2);
  EXPECT_DOUBLE_EQ(j["arm_area"]["foreground_kept"].get<double>(), 2.0 / 3.0);
  // Two frames: the IoU of the sums, still 8 / 16.
  Scores twice = s;
  twice.Add(s);
  EXPECT_EQ(twice.arm_both, 8);
  EXPECT_DOUBLE_EQ(twice.arm_iou(), 0.5);
}

TEST(ScoreFrameTest, ArmAreaIouIsOneForTheTrueMaskAndZeroForADisjointOne) {
  Frame f = ArmAreaFrame();
  f.result.arm.center().mask = f.truth.arm_mask.center().clone();
  EXPECT_DOUBLE_EQ(Score(f).arm_iou(), 1.0);
  f.result.arm.center().mask = 255 - f.truth.arm_mask.center();
  const Scores disjoint = Score(f);
  EXPECT_EQ(disjoint.arm_both, 0);
  EXPECT_EQ(disjoint.arm_pipeline, 10);
  EXPECT_DOUBLE_EQ(disjoint.arm_iou(), 0.0);
  // Without the pipeline's arm mask nothing is scored and the JSON has no arm area.
  f.result.arm.center().mask = cv::Mat();
  const Scores none = Score(f);
  EXPECT_EQ(none.arm_true, 0);
  EXPECT_FALSE(none.ToJson().contains("arm_area"));
}

}  // namespace
}  // namespace halfdr
