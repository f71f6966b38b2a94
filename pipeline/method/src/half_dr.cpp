#include "halfdr/method/half_dr.h"

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "halfdr/common/error.h"
#include "halfdr/method/cover_colors.h"
#include "halfdr/method/params.h"
#include "halfdr/method/inpaint.h"

namespace halfdr {

namespace {

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void CheckView(const RgbdView& view, const PinholeCamera& camera, const char* name, ProblemList* problems) {
  const std::string prefix = std::string(name) + " camera: ";
  const cv::Size size(camera.width(), camera.height());
  const auto check = [&](const cv::Mat& image, int type, const char* what, const char* expected) {
    if (image.empty()) return;
    if (image.type() != type) problems->Add(prefix + what + " image should be " + expected);
    if (image.size() != size) {
      problems->Add(prefix + what + " image of " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                    " pixels; the rig says " + std::to_string(size.width) + "x" + std::to_string(size.height));
    }
  };
  check(view.color_bgr, CV_8UC3, "color", "8-bit BGR (CV_8UC3)");
  check(view.depth_mm, CV_16UC1, "depth", "16-bit millimetres (CV_16UC1)");
  check(view.arm_mask, CV_8UC1, "arm mask", "8-bit (CV_8UC1)");
  if (view.present() && view.depth_mm.empty()) problems->Add(prefix + "color without depth");
}

}  // namespace

HalfDrPipeline::HalfDrPipeline(const Rig& rig, const RobotModel* robot, const Eigen::Isometry3d& X_WBase,
                               HalfDrParams params)
    : rig_(rig), robot_(robot), X_WBase_(X_WBase), params_(params), memory_(params.memory),
      colors_(rig, params.colors) {
  // Every numeric parameter within its range, as the parameter table gives it (params.h).
  ProblemList problems;
  for (std::string& problem : ParamProblems(params_)) problems.Add(std::move(problem));
  problems.ThrowIfAny();
  if (robot_ != nullptr) rasterizer_ = MakeOsMesaRasterizer();
  const ParallelViewReport report = rig_.ParallelView();
  side_baselines_m_ = {std::abs(report.left.offset_C_mm.x()) * 1e-3, std::abs(report.right.offset_C_mm.x()) * 1e-3};
  rectification_ = PlanRectification(rig_);
  center_rays_ = rig_.center().ImageRays();
  if (rectification_.service == RigService::kRectified) {
    warnings_.push_back("the rig is served " + rectification_.Describe());
  }

}

HalfDrPipeline::~HalfDrPipeline() = default;

void HalfDrPipeline::set_alpha(double alpha) {
  HalfDrParams changed = params_;
  changed.alpha = alpha;
  for (const std::string& problem : ParamProblems(changed)) throw InputError(problem);
  params_.alpha = alpha;
}

void HalfDrPipeline::Process(const Triplet& frame, const RgbdView& past, HalfDrResult* result) {
  HALFDR_CHECK(result != nullptr);
  result->notes.clear();
  CheckFrame(frame, past);
  const RgbdView& center = frame.views[CameraRole::kCenter];

  // A. The arm area in the three cameras.
  auto start = std::chrono::steady_clock::now();
  FindArmAreas(frame, result);
  result->times.arm_area_ms = MillisecondsSince(start);

  // The memory starts (again) before the search: the visibility test reads its depth.
  const double t_s = static_cast<double>(frame.timestamp_us) * 1e-6;
  const bool remember = params_.memory.enabled;
  if (remember && (!memory_.started() || t_s < memory_.last_time_s())) memory_.Reset(past.color_bgr, past.depth_mm, center.color_bgr.size());

  // B. The hidden area, and the matches that contradict what the center saw.
  start = std::chrono::steady_clock::now();
  SearchHiddenArea(frame, result);
  RejectBehindMemory(frame, past.depth_mm, result);
  result->times.hidden_area_ms = MillisecondsSince(start);

  // The side cameras' colors mapped to the center's.
  start = std::chrono::steady_clock::now();
  MatchColors(frame, result);
  result->times.color_ms = MillisecondsSince(start);

  // C. The memory (or the past image) where nobody saw the background, and the blend.
  start = std::chrono::steady_clock::now();
  FillAndBlendCover(center, past.color_bgr, t_s, result);
  result->times.fill_blend_ms = MillisecondsSince(start);

  // Only the arm's pixels were recovered: the memory learns inside its box.
  start = std::chrono::steady_clock::now();
  if (remember) {
    const ArmArea& center_area = result->arm[CameraRole::kCenter];
    memory_.ObserveCenter(center.color_bgr, center.depth_mm, center_area.mask, t_s);
    memory_.ObserveRecovered(result->hidden, t_s, result->hidden.box);
  }
  result->times.memory_ms = MillisecondsSince(start);

  start = std::chrono::steady_clock::now();
  DrawClassImage(center.color_bgr, result);
  result->times.class_image_ms = MillisecondsSince(start);
}

void HalfDrPipeline::CheckFrame(const Triplet& frame, const RgbdView& past) const {
  ProblemList problems;
  const RgbdView& center = frame.views[CameraRole::kCenter];
  if (!center.present()) problems.Add("frame " + std::to_string(frame.index) + ": the center camera's view is missing");
  for (CameraRole role : kCameraRoles) {
    if (rig_.has(role)) {
      CheckView(frame.views[role], rig_.camera(role), ToString(role), &problems);
    } else if (frame.views[role].present()) {
      problems.Add("frame " + std::to_string(frame.index) + ": a " + ToString(role) +
                   " view, but the rig has no " + ToString(role) + " camera");
    }
  }
  const cv::Mat& past_bgr = past.color_bgr;
  if (!past_bgr.empty() && (past_bgr.type() != CV_8UC3 || past_bgr.size() != center.color_bgr.size())) {
    problems.Add("past image: should be 8-bit BGR of the center camera's size");
  }
  if (!past.depth_mm.empty() && (past.depth_mm.type() != CV_16UC1 || past.depth_mm.size() != center.color_bgr.size())) {
    problems.Add("past depth: should be 16-bit millimetres (CV_16UC1) of the center camera's size");
  }
  problems.ThrowIfAny();

}

void HalfDrPipeline::FindArmAreas(const Triplet& frame, HalfDrResult* result) {
  std::vector<Eigen::Isometry3d> X_WL;
  TriangleMesh arm_W;
  const bool need_model = std::any_of(frame.views.begin(), frame.views.end(),
                                      [](const RgbdView& v) { return v.present() && v.arm_mask.empty(); });
  if (need_model) {
    if (robot_ == nullptr) {
      throw InputError("frame " + std::to_string(frame.index) + ": no arm mask given and no robot model to compute one");
    }
    robot_->CheckPositions(frame.q, "frame " + std::to_string(frame.index));
    arm_W = robot_->PosedMesh(robot_->ForwardKinematics(frame.q, X_WBase_));
  }
  for (CameraRole role : kCameraRoles) {
    const RgbdView& view = frame.views[role];
    ArmArea& area = result->arm[role];
    if (!view.present()) {
      area = ArmArea{};
      continue;
    }
    if (!view.arm_mask.empty()) {
      area.mask = view.arm_mask.clone();
      area.box = cv::Rect();  // not known: ArmBox finds it
      area.depth_m = cv::Mat();
      // Grown given masks take the arm's depth from the view's own depth inside the given
      // mask: a grown pixel shows the background, whose depth would exclude its own match.
      if (params_.margin_px > 0 && !view.depth_mm.empty()) {
        view.depth_mm.convertTo(area.depth_m, CV_32F, 1e-3);
        area.depth_m.setTo(0.0f, area.mask == 0);
      }
    } else {
      rasterizer_->Rasterize(rig_.camera(role), arm_W, &area);
    }
    if (!area.depth_m.empty()) {
      DilateArmArea(params_.margin_px, &area);
      if (view.arm_mask.empty()) result->foreground_px[role] = KeepForeground(view.depth_mm, params_.foreground_margin_mm, &area);
    } else if (params_.margin_px > 0) {
      ArmArea without_depth{area.mask, cv::Mat::zeros(area.mask.size(), CV_32FC1), cv::Mat(), area.box};
      DilateArmArea(params_.margin_px, &without_depth);
      area.mask = without_depth.mask;
      area.box = without_depth.box;
    }
  }
}

void HalfDrPipeline::SearchHiddenArea(const Triplet& frame, HalfDrResult* result) {
  const RgbdView& center = frame.views[CameraRole::kCenter];
  HiddenAreaInput input;
  const ArmArea& center_area = result->arm[CameraRole::kCenter];
  input.center_arm_mask = center_area.mask;
  input.center_arm_depth_m = center_area.depth_m;
  input.center_depth_mm = center.depth_mm;
  input.center_arm_box = ArmBox(center_area);
  input.focal_px = rig_.center().intrinsics().fx;
  input.rectification = &rectification_;
  for (CameraRole role : {CameraRole::kLeft, CameraRole::kRight}) {
    SideImages& side = role == CameraRole::kLeft ? input.left : input.right;
    const RgbdView& view = frame.views[role];
    if (!view.present()) {
      result->notes.push_back(std::string(ToString(role)) + " camera missing: its half of the arm area was searched in the other camera");
      continue;
    }
    if (cv::countNonZero(view.depth_mm) == 0) {
      result->notes.push_back(std::string(ToString(role)) + " camera: its depth image is all zero (no returns)");
    }
    side.color_bgr = view.color_bgr;
    side.depth_mm = view.depth_mm;
    side.arm_mask = result->arm[role].mask;
    side.baseline_m = side_baselines_m_[role == CameraRole::kLeft ? 0 : 1];
  }
  EstimateHiddenArea(input, params_.hidden, &result->hidden);
}

void HalfDrPipeline::MatchColors(const Triplet& frame, HalfDrResult* result) {
  if (!params_.colors.enabled) return;
  const RgbdView& center = frame.views[CameraRole::kCenter];
  std::array<const cv::Mat*, 2> bgr{}, depth{}, mask{};
  for (int k = 0; k < 2; ++k) {
    const RgbdView& view = frame.views[kSideRoles[static_cast<std::size_t>(k)]];
    bgr[static_cast<std::size_t>(k)] = &view.color_bgr;
    depth[static_cast<std::size_t>(k)] = &view.depth_mm;
    mask[static_cast<std::size_t>(k)] = &result->arm[kSideRoles[static_cast<std::size_t>(k)]].mask;
  }
  colors_.Fit(center.color_bgr, center.depth_mm, result->arm[CameraRole::kCenter].mask, bgr, depth, mask);
  colors_.Apply(&result->hidden, result->hidden.box);
}

void HalfDrPipeline::FillAndBlendCover(const RgbdView& center, const cv::Mat& past_bgr, double t_s, HalfDrResult* result) {
  const bool remember = params_.memory.enabled;
  const ArmArea& center_area = result->arm[CameraRole::kCenter];
  const cv::Rect arm_box = result->hidden.box;
  if (remember) {
    memory_.Steady(&result->hidden, arm_box);
    memory_.Image(&memory_bgr_, &memory_known_, arm_box);
    FillAndBlend(center.color_bgr, center_area.mask, memory_bgr_, params_.alpha, &result->hidden, &result->half_dr_bgr,
                 memory_known_);
  } else {
    if (past_bgr.empty()) result->notes.push_back("no past image: the pixels no side camera sees are inpainted");
    FillAndBlend(center.color_bgr, center_area.mask, past_bgr, params_.alpha, &result->hidden, &result->half_dr_bgr);
  }
  result->cover_bgr = result->hidden.cover_bgr;
  result->class_map = result->hidden.cover_class;
  const int unknown = MarkAges(center_area.mask, past_bgr.empty(), t_s, result);
  if (remember && unknown > 0) {
    result->notes.push_back(std::string(past_bgr.empty() ? "no past image: " : "") +
                            "the pixels no side camera sees and the background memory does not hold yet are inpainted");
  }
  if (result->foreground_px.center() > 0) result->class_map.setTo(static_cast<int>(CoverClass::kForeground), center_area.foreground);
}

void HalfDrPipeline::DrawClassImage(const cv::Mat& center_bgr, HalfDrResult* result) const {
  // The view at a third of its brightness (cv::Vec3b / 3, as a table: the same rounding),
  // then each classified pixel in its class's color, inside the box that holds them.
  static const cv::Mat third = [] {
    cv::Mat table(1, 256, CV_8UC1);
    for (int level = 0; level < 256; ++level) {
      table.at<std::uint8_t>(0, level) = (cv::Vec3b(static_cast<std::uint8_t>(level), 0, 0) / 3)[0];
    }
    return table;
  }();
  cv::LUT(center_bgr, third, result->class_bgr);
  const cv::Rect box = cv::boundingRect(result->class_map);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const auto* cls = result->class_map.ptr<std::uint8_t>(v);
    auto* out = result->class_bgr.ptr<cv::Vec3b>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (cls[u] != 0) out[u] = DisplayColor(static_cast<CoverClass>(cls[u]));
    }
  }
}

void HalfDrPipeline::RejectBehindMemory(const Triplet& frame, const cv::Mat& past_depth_mm, HalfDrResult* result) {
  result->rejected_behind_px = 0;
  const bool remember = params_.memory.enabled;
  if (!params_.visibility.enabled || result->hidden.box.empty() || (!remember && past_depth_mm.empty())) return;
  VisibilityInput input;
  input.center = &rig_.center();
  input.center_rays = center_rays_;
  if (remember) {
    memory_.RememberedDepth(result->hidden.box, &remembered_depth_mm_);
    input.memory_depth_mm = remembered_depth_mm_;
  } else {
    input.memory_depth_mm = past_depth_mm;
  }
  // Near a change the center saw, the memory may be out of date (visibility.h).
  if (remember && params_.memory.change_radius_px > 0) {
    memory_.NearChange(result->hidden.box, &near_change_, BackgroundMemory::ChangeKind::kRegions);
    input.near_change = near_change_;
  }
  const double focal_px = rig_.center().intrinsics().fx;
  for (std::size_t k = 0; k < 2; ++k) {
    const CameraRole role = kSideRoles[k];
    const RgbdView& view = frame.views[role];
    if (!rig_.has(role) || !view.present()) continue;
    input.sides[k] = {&rig_.camera(role), view.depth_mm, result->arm[role].mask, focal_px * side_baselines_m_[k]};
  }
  result->rejected_behind_px = RejectMatchesBehindMemory(input, params_.visibility, &result->hidden, &seen_gone_);
  if (remember) memory_.ForgetDepth(seen_gone_, result->hidden.box);
}

int HalfDrPipeline::MarkAges(const cv::Mat& arm_mask, bool no_past, double t_s, HalfDrResult* result) const {
  int unknown = 0;
  result->age_s.create(arm_mask.size(), CV_32FC1);
  result->age_s.setTo(-1.0f);
  const bool remember = params_.memory.enabled;
  const double limit = params_.memory.max_age_s;
  for (int v = 0; v < arm_mask.rows; ++v) {
    const auto* mask = arm_mask.ptr<std::uint8_t>(v);
    auto* cls = result->class_map.ptr<std::uint8_t>(v);
    auto* age = result->age_s.ptr<float>(v);
    for (int u = 0; u < arm_mask.cols; ++u) {
      if (mask[u] == 0) continue;
      if (cls[u] != static_cast<std::uint8_t>(CoverClass::kPast)) {
        age[u] = 0.0f;
        continue;
      }
      double a = -1;
      if (remember) {
        if (memory_.SourceAt(v, u) != MemorySource::kNone) a = memory_.AgeAt(v, u, t_s);
      } else if (!no_past) {
        a = BackgroundMemory::kUnknownAge;
      }
      age[u] = static_cast<float>(a);
      if (a < 0) ++unknown;
      if (limit > 0 && a > limit) cls[u] = static_cast<std::uint8_t>(CoverClass::kStale);
    }
  }
  return unknown;
}

int KeepForeground(const cv::Mat& depth_mm, double margin_mm, ArmArea* area) {
  HALFDR_CHECK(area != nullptr);
  area->foreground = cv::Mat();
  if (!(margin_mm > 0) || depth_mm.empty() || area->depth_m.empty()) return 0;
  // The nearest arm depth within two pixels: a sensor's lateral jitter makes a pixel read
  // its neighbour's depth, and where the arm passes in front of itself that neighbour may
  // be a nearer part of the arm, not something in front of it.
  // Within the arm's box: outside it there is no arm pixel, and the arm's inverse depth is
  // 0, which the dilation's maximum over the box alone already is at least.
  const cv::Rect box = ArmBox(*area);
  if (box.empty()) return 0;
  const cv::Mat inverse = NearestArmInverseDepth(area->depth_m(box), cv::Mat::ones(5, 5, CV_8UC1));
  cv::Mat foreground = cv::Mat::zeros(area->mask.size(), CV_8UC1);
  int count = 0;
  for (int r = 0; r < box.height; ++r) {
    const int v = box.y + r;
    auto* mask = area->mask.ptr<std::uint8_t>(v);
    auto* arm_m = area->depth_m.ptr<float>(v);
    const auto* nearest_inverse = inverse.ptr<float>(r) - box.x;
    const auto* measured = depth_mm.ptr<std::uint16_t>(v);
    auto* kept = foreground.ptr<std::uint8_t>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (mask[u] == 0 || measured[u] == kNoDepth || !(arm_m[u] > 0)) continue;
      if (measured[u] < 1e3 / nearest_inverse[u] - margin_mm) {
        mask[u] = 0;
        arm_m[u] = 0.0f;
        kept[u] = 255;
        ++count;
      }
    }
  }
  if (count > 0) area->foreground = foreground;
  return count;
}

void FillAndBlend(const cv::Mat& center_bgr, const cv::Mat& arm_mask, const cv::Mat& past_bgr, double alpha,
                  HiddenArea* hidden, cv::Mat* half_dr_bgr, const cv::Mat& known) {
  HALFDR_CHECK(hidden != nullptr && half_dr_bgr != nullptr);
  center_bgr.copyTo(*half_dr_bgr);
  // The arm's pixels are all in the hidden area's box (zero outside it): only it is worked on.
  const cv::Rect box = hidden->box;
  // Without a past image, the pixels nobody saw are inpainted (Telea) from what surrounds
  // them: the recovered cover and the center view around the arm.
  cv::Mat inpainted;
  if (past_bgr.empty() || !known.empty()) {
    const cv::Mat past_class = hidden->cover_class(box) == static_cast<int>(CoverClass::kPast);
    cv::Mat deficient = past_class.clone();
    if (!past_bgr.empty()) deficient.setTo(0, known(box));
    if (cv::countNonZero(deficient) > 0) {
      cv::Mat around = center_bgr.clone();
      hidden->cover_bgr(box).copyTo(around(box), arm_mask(box));
      if (!past_bgr.empty()) past_bgr(box).copyTo(around(box), known(box) & past_class);
      cv::Mat to_fill = cv::Mat::zeros(center_bgr.size(), CV_8UC1);
      deficient.copyTo(to_fill(box));
      inpainted = InpaintTelea(around, to_fill);
    }
  }
  const float a = static_cast<float>(alpha);
  for (int v = box.y; v < box.y + box.height; ++v) {
    const auto* mask = arm_mask.ptr<std::uint8_t>(v);
    const auto* cls = hidden->cover_class.ptr<std::uint8_t>(v);
    const auto* arm = center_bgr.ptr<cv::Vec3b>(v);
    const auto* past = !past_bgr.empty() ? past_bgr.ptr<cv::Vec3b>(v)
                       : !inpainted.empty() ? inpainted.ptr<cv::Vec3b>(v)
                                            : nullptr;
    const auto* past_known = known.empty() ? nullptr : known.ptr<std::uint8_t>(v);
    const auto* painted = inpainted.empty() ? nullptr : inpainted.ptr<cv::Vec3b>(v);
    auto* cover = hidden->cover_bgr.ptr<cv::Vec3b>(v);
    auto* out = half_dr_bgr->ptr<cv::Vec3b>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      if (mask[u] == 0) continue;
      if (cls[u] == static_cast<std::uint8_t>(CoverClass::kPast) && past != nullptr) {
        cover[u] = past_known == nullptr || past_known[u] != 0 || painted == nullptr ? past[u] : painted[u];
      }
      for (int k = 0; k < 3; ++k) {
        out[u][k] = static_cast<std::uint8_t>(a * arm[u][k] + (1.0f - a) * cover[u][k] + 0.5f);
      }
    }
  }
}

}  // namespace halfdr
