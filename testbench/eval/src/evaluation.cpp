#include "halfdr/eval/evaluation.h"

#include <cstdlib>
#include <limits>
#include <memory>

#include <tbb/task_group.h>

#include "halfdr/common/error.h"
#include "halfdr/common/version.h"
#include "halfdr/common/read_ahead.h"
#include "halfdr/input/frame_source.h"
#include "halfdr/input/prefetch.h"
#include "halfdr/method/params.h"

namespace halfdr {

namespace {

// A frame as the truth source gives it, with its truth.
struct FrameAndTruth {
  Triplet triplet;
  TruthFrame truth;
};

// `from` into `to`, every image in to's own memory (ReadAhead's keep).
void CopyFrameAndTruth(const FrameAndTruth& from, FrameAndTruth* to) {
  CopyTriplet(from.triplet, &to->triplet);
  const TruthFrame& f = from.truth;
  TruthFrame& t = to->truth;
  t.index = f.index;
  t.t_s = f.t_s;
  for (CameraRole role : kCameraRoles) KeepImage(f.arm_mask[role], &t.arm_mask[role]);
  KeepImage(f.arm_free_bgr, &t.arm_free_bgr);
  KeepImage(f.arm_free_depth_mm, &t.arm_free_depth_mm);
  KeepImage(f.truth_class, &t.truth_class);
  t.classes_absent = f.classes_absent;
  KeepImage(f.changed, &t.changed);
  // Set by the evaluation's ChangeClock, which holds them (not copied into: dropped).
  t.last_change_s.release();
  t.last_seen_s.release();
}

}  // namespace

std::array<double, 2> SideFocalBaselines(const Rig& rig) {
  const ParallelViewReport alignment = rig.ParallelView();
  std::array<double, 2> fb{};
  for (CameraRole side : kSideRoles) {
    const SideAlignment& a = side == CameraRole::kLeft ? alignment.left : alignment.right;
    if (rig.has(side)) fb[side == CameraRole::kLeft ? 0 : 1] = rig.camera(side).intrinsics().fx * a.baseline_mm;
  }
  return fb;
}

const RobotModel* SourceRobot(const TruthSource& source, bool use_masks, const std::string& where,
                              std::unique_ptr<RobotModel>* loaded) {
  if (source.robot() != nullptr) return source.robot();
  *loaded = LoadSourceRobot(source.robot_urdf(), use_masks, where, "evaluate");
  return loaded->get();
}

EvaluationResult Evaluate(TruthSource& source, const RobotModel* robot, const EvaluationOptions& options,
                          const std::function<void(const EvaluatedFrame&)>& on_frame,
                          const std::function<void(int)>& on_progress) {
  HALFDR_CHECK(!options.modes.empty());
  ProblemList problems;
  for (const std::string& problem : ParamProblems(options.params)) problems.Add(problem);
  problems.ThrowIfAny();
  EvaluationResult out;
  out.modes = options.modes;
  out.totals.resize(options.modes.size());
  out.name = source.name();
  out.described = source.Describe();
  out.params = options.params;
  const RgbdView past = source.PastView();
  std::vector<std::unique_ptr<HalfDrPipeline>> pipelines;
  for (HiddenAreaMode mode : options.modes) {
    HalfDrParams params = options.params;
    params.hidden.mode = mode;
    pipelines.push_back(std::make_unique<HalfDrPipeline>(options.pipeline_rig ? *options.pipeline_rig : source.rig(),
                                                         robot, source.X_WBase(), params));
  }
  out.warnings = pipelines[0]->warnings();
  const std::array<double, 2> fb = SideFocalBaselines(source.rig());
  // The frames are read (simulated, or decoded) one ahead, beside the pipelines.
  ReadAhead<FrameAndTruth> ahead([&source](FrameAndTruth* f) { return source.Next(&f->triplet, &f->truth); },
                                 CopyFrameAndTruth);
  FrameAndTruth read;
  Triplet& triplet = read.triplet;
  TruthFrame& truth = read.truth;
  std::vector<HalfDrResult> results(options.modes.size());
  int done = 0;
  ChangeClock clock;
  std::vector<FlickerMeter> flicker(options.modes.size());
  while (ahead.Next(&read)) {
    clock.Update(&truth);
    // The baselines and every mode's pipeline are independent of each other: they run side
    // by side, each on its own state, and are scored in order after.
    Baselines baselines;
    tbb::task_group work;
    if (options.baselines) {
      work.run([&] { baselines = ComputeBaselines(triplet, truth, past.color_bgr); });
    } else {
      if (!past.color_bgr.empty()) baselines.past_only = past.color_bgr;
      baselines.not_computed = "the homography and inpainting baselines were not computed";
    }
    for (std::size_t m = 0; m < options.modes.size(); ++m) {
      work.run([&, m] { pipelines[m]->Process(triplet, past, &results[m]); });
    }
    work.wait();
    nlohmann::json frame = {{"frame", triplet.index}, {"t_s", truth.t_s}};
    for (std::size_t m = 0; m < options.modes.size(); ++m) {
      const HalfDrResult& result = results[m];
      Scores scores = ScoreFrame(truth, result, baselines, fb);
      flicker[m].Add(truth, result, &scores);
      out.totals[m].Add(scores);
      nlohmann::json figures = scores.ToJson();
      figures.erase("frames");
      frame[ToString(options.modes[m])] = std::move(figures);
      if (on_frame) on_frame(EvaluatedFrame{triplet, truth, baselines, options.modes[m], result});
    }
    out.per_frame.push_back(std::move(frame));
    ++done;
    if (on_progress) on_progress(done);
  }
  return out;
}

void ChangeClock::Update(TruthFrame* truth) {
  HALFDR_CHECK(truth != nullptr);
  if (truth->changed.empty() && last_change_s_.empty()) return;  // nothing has changed yet
  const cv::Size size = truth->arm_free_bgr.size();
  if (last_change_s_.empty()) {
    last_change_s_ = cv::Mat(size, CV_64FC1, cv::Scalar(-std::numeric_limits<double>::infinity()));
    last_seen_s_ = last_change_s_.clone();
  }
  HALFDR_CHECK(last_change_s_.size() == size);
  const bool has_depth = !truth->arm_free_depth_mm.empty() && !previous_depth_mm_.empty();
  for (int v = 0; v < size.height; ++v) {
    const auto* changed = truth->changed.empty() ? nullptr : truth->changed.ptr<std::uint8_t>(v);
    if (changed == nullptr) continue;
    const auto* was_changed = previous_changed_.empty() ? nullptr : previous_changed_.ptr<std::uint8_t>(v);
    const auto* color = truth->arm_free_bgr.ptr<cv::Vec3b>(v);
    const auto* color_before = previous_bgr_.empty() ? nullptr : previous_bgr_.ptr<cv::Vec3b>(v);
    const auto* depth = has_depth ? truth->arm_free_depth_mm.ptr<std::uint16_t>(v) : nullptr;
    const auto* depth_before = has_depth ? previous_depth_mm_.ptr<std::uint16_t>(v) : nullptr;
    auto* last = last_change_s_.ptr<double>(v);
    for (int u = 0; u < size.width; ++u) {
      if (changed[u] == 0) continue;
      const bool newly = was_changed == nullptr || was_changed[u] == 0 || color_before == nullptr;
      const bool moved = !newly && BackgroundChanged(depth_before != nullptr ? depth_before[u] : 0,
                                                     depth != nullptr ? depth[u] : 0, color_before[u], color[u]);
      if (newly || moved) last[u] = truth->t_s;
    }
  }
  // What a sensor sees this frame: the center outside the arm, a side camera by the class.
  const cv::Mat& arm = truth->arm_mask.center();
  for (int v = 0; v < size.height; ++v) {
    const auto* cls = truth->truth_class.empty() ? nullptr : truth->truth_class.ptr<std::uint8_t>(v);
    const auto* mask = arm.empty() ? nullptr : arm.ptr<std::uint8_t>(v);
    auto* seen = last_seen_s_.ptr<double>(v);
    for (int u = 0; u < size.width; ++u) {
      bool sees = false;
      if (cls != nullptr) {
        const auto c = static_cast<OcclusionClass>(cls[u]);
        sees = c == OcclusionClass::kNotArm || c == OcclusionClass::kLeftOnly || c == OcclusionClass::kRightOnly ||
               c == OcclusionClass::kBoth;
      } else {
        sees = mask != nullptr && mask[u] == 0;
      }
      if (sees) seen[u] = truth->t_s;
    }
  }
  previous_changed_ = truth->changed.empty() ? cv::Mat::zeros(size, CV_8UC1) : truth->changed.clone();
  previous_bgr_ = truth->arm_free_bgr.clone();
  previous_depth_mm_ = truth->arm_free_depth_mm.empty() ? cv::Mat() : truth->arm_free_depth_mm.clone();
  truth->last_change_s = last_change_s_;
  truth->last_seen_s = last_seen_s_;
}

void FlickerMeter::Add(const TruthFrame& truth, const HalfDrResult& result, Scores* scores) {
  HALFDR_CHECK(scores != nullptr);
  const cv::Size size = truth.arm_free_bgr.size();
  cv::Mat arm = result.arm.center().mask.empty() ? cv::Mat::zeros(size, CV_8UC1) : result.arm.center().mask.clone();
  if (!truth.truth_class.empty()) {
    arm.setTo(0, truth.truth_class == static_cast<int>(OcclusionClass::kNotArm));
    arm.setTo(0, truth.truth_class == static_cast<int>(OcclusionClass::kNoBackground));
  } else if (!truth.arm_mask.center().empty()) {
    arm.setTo(0, truth.arm_mask.center() == 0);
  }
  if (!previous_cover_.empty() && previous_cover_.size() == size) {
    const bool depth = !truth.arm_free_depth_mm.empty() && !previous_depth_mm_.empty();
    for (int v = 0; v < size.height; ++v) {
      const auto* now = arm.ptr<std::uint8_t>(v);
      const auto* before = previous_arm_.ptr<std::uint8_t>(v);
      const auto* cover = result.cover_bgr.ptr<cv::Vec3b>(v);
      const auto* cover_before = previous_cover_.ptr<cv::Vec3b>(v);
      const auto* truth_now = truth.arm_free_bgr.ptr<cv::Vec3b>(v);
      const auto* truth_before = previous_bgr_.ptr<cv::Vec3b>(v);
      const auto* z_now = depth ? truth.arm_free_depth_mm.ptr<std::uint16_t>(v) : nullptr;
      const auto* z_before = depth ? previous_depth_mm_.ptr<std::uint16_t>(v) : nullptr;
      for (int u = 0; u < size.width; ++u) {
        if (now[u] == 0 || before[u] == 0) continue;
        if (BackgroundChanged(z_before != nullptr ? z_before[u] : 0, z_now != nullptr ? z_now[u] : 0, truth_before[u],
                              truth_now[u])) {
          continue;
        }
        for (int k = 0; k < 3; ++k) scores->flicker_absolute += std::abs(static_cast<int>(cover[u][k]) - static_cast<int>(cover_before[u][k]));
        ++scores->flicker_pixels;
      }
    }
  }
  previous_cover_ = result.cover_bgr.clone();
  previous_arm_ = arm;
  previous_bgr_ = truth.arm_free_bgr.clone();
  previous_depth_mm_ = truth.arm_free_depth_mm.empty() ? cv::Mat() : truth.arm_free_depth_mm.clone();
}

nlohmann::json EvaluationResult::ToJson() const {
  HALFDR_CHECK(!modes.empty());
  nlohmann::json out = totals[0].ToJson();
  out["scene"] = name;
  out["mode"] = ToString(modes[0]);
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const nlohmann::json figures = totals[m].ToJson();
    const std::string key = std::string("pipeline_") + ToString(modes[m]);
    out["psnr_db"][key] = figures["psnr_db"]["pipeline"];
    if (figures.contains("absent") && figures["absent"].contains("psnr_db.pipeline")) {
      out["absent"]["psnr_db." + key] = figures["absent"]["psnr_db.pipeline"];
    }
    out["modes"][ToString(modes[m])] = figures;
  }
  out["params"] = ParamsToJson(params);
  out["params"].erase("mode");  // each mode is listed under "modes"
  StampVersion(&out);
  for (const auto& [key, value] : described.items()) {
    if (key == "absent") {
      for (const auto& [figure, why] : value.items()) out["absent"][figure] = why;
    } else {
      out[key] = value;
    }
  }
  out["per_frame"] = per_frame;
  return out;
}

}  // namespace halfdr
