#include "halfdr/eval/metrics.h"

#include <cmath>
#include <limits>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"

namespace halfdr {

void ColorError::Add(const cv::Vec3b& a, const cv::Vec3b& b) {
  for (int k = 0; k < 3; ++k) {
    const double d = static_cast<double>(a[k]) - static_cast<double>(b[k]);
    squared += d * d;
    absolute += std::abs(d);
  }
  ++pixels;
}

void ColorError::Add(const ColorError& other) {
  squared += other.squared;
  absolute += other.absolute;
  pixels += other.pixels;
}

double ColorError::psnr_db() const {
  if (pixels == 0) return std::numeric_limits<double>::quiet_NaN();
  const double mse = squared / (3.0 * static_cast<double>(pixels));
  if (mse == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

double ColorError::mae() const {
  return pixels > 0 ? absolute / (3.0 * static_cast<double>(pixels)) : std::numeric_limits<double>::quiet_NaN();
}

void AgeHistogram::Add(float age_s) {
  std::size_t bin = 7;  // inpainted
  if (std::isinf(age_s)) {
    bin = 6;
  } else if (age_s >= 0) {
    bin = 0;
    while (bin + 1 < kEdges_s.size() && age_s >= kEdges_s[bin + 1]) ++bin;
    finite_sum_s += age_s;
  }
  ++counts[bin];
}

void AgeHistogram::Add(const AgeHistogram& other) {
  for (std::size_t k = 0; k < counts.size(); ++k) counts[k] += other.counts[k];
  finite_sum_s += other.finite_sum_s;
}

std::int64_t AgeHistogram::total() const {
  std::int64_t n = 0;
  for (std::int64_t c : counts) n += c;
  return n;
}

nlohmann::json AgeHistogram::ToJson() const {
  const std::int64_t n = total();
  std::int64_t finite = 0;
  for (std::size_t k = 0; k < kEdges_s.size(); ++k) finite += counts[k];
  const auto share = [&](std::int64_t c) { return n > 0 ? static_cast<double>(c) / static_cast<double>(n) : 0.0; };
  nlohmann::json out = {{"pixels", n},
                        {"mean_s", finite > 0 ? nlohmann::json(finite_sum_s / static_cast<double>(finite)) : nlohmann::json(nullptr)},
                        {"past_image", share(counts[6])},
                        {"inpainted", share(counts[7])}};
  if (finite == 0) out["absent"]["mean_s"] = "no filled pixel has a known age (all came from the past image or inpainting)";
  for (std::size_t k = 0; k < kEdges_s.size(); ++k) {
    const std::string upper = k + 1 < kEdges_s.size() ? FormatNumber(kEdges_s[k + 1]) : "inf";
    out["bins"][FormatNumber(kEdges_s[k]) + "-" + upper + " s"] = share(counts[k]);
  }
  return out;
}

void Scores::Add(const Scores& o) {
  recovered += o.recovered;
  correct += o.correct;
  recoverable += o.recoverable;
  class_c += o.class_c;
  class_c_to_past += o.class_c_to_past;
  for (std::size_t i = 0; i < confusion.size(); ++i) {
    for (std::size_t j = 0; j < confusion[i].size(); ++j) confusion[i][j] += o.confusion[i][j];
  }
  arm_true += o.arm_true;
  arm_pipeline += o.arm_pipeline;
  arm_both += o.arm_both;
  arm_hidden += o.arm_hidden;
  arm_hidden_kept += o.arm_hidden_kept;
  rejected_behind += o.rejected_behind;
  depth_error_correct_mm += o.depth_error_correct_mm;
  depth_error_wrong_mm += o.depth_error_wrong_mm;
  for (std::size_t m = 0; m < color.size(); ++m) {
    color[m].Add(o.color[m]);
    for (std::size_t c = 0; c < color_by_class[m].size(); ++c) color_by_class[m][c].Add(o.color_by_class[m][c]);
  }
  changed += o.changed;
  changed_from_past += o.changed_from_past;
  changed_from_stale += o.changed_from_stale;
  changed_unseen += o.changed_unseen;
  filled_age.Add(o.filled_age);
  flicker_absolute += o.flicker_absolute;
  flicker_pixels += o.flicker_pixels;
  for (std::size_t m = 0; m < color_changed.size(); ++m) color_changed[m].Add(o.color_changed[m]);
  times += o.times;
  frames += o.frames;
  frames_with_classes += o.frames_with_classes;
  if (classes_absent.empty()) classes_absent = o.classes_absent;
  if (past_absent.empty()) past_absent = o.past_absent;
  if (baselines_absent.empty()) baselines_absent = o.baselines_absent;
}

namespace {

// JSON has no infinity or NaN: a figure without a value is null, and its reason is written
// under "absent" beside it, keyed by its path ("psnr_db.past_only"): kExact for a PSNR
// with no error at all (infinite), else why there is none.
class Figures {
 public:
  explicit Figures(nlohmann::json* out) : out_(out) {}

  void Set(const std::string& path, double value, const std::string& why) {
    nlohmann::json* node = out_;
    for (std::size_t begin = 0, end = 0; end != std::string::npos; begin = end + 1) {
      end = path.find('.', begin);
      node = &(*node)[path.substr(begin, end == std::string::npos ? std::string::npos : end - begin)];
    }
    nlohmann::json& at = *node;
    if (std::isfinite(value)) {
      at = value;
    } else {
      at = nullptr;
      (*out_)["absent"][path] = why;
    }
  }
  void Psnr(const std::string& path, const ColorError& e, const std::string& pixels) {
    Set(path, e.psnr_db(), e.pixels > 0 ? kExact : "no " + pixels);
  }
  void Mae(const std::string& path, const ColorError& e, const std::string& pixels) { Set(path, e.mae(), "no " + pixels); }

 private:
  nlohmann::json* out_;
};


}  // namespace

namespace {

// Each method's color errors, over the arm and (with every frame's classes) per true class.
void ColorFigures(const Scores& s, bool all_classes, Figures& figures) {
  for (CoverMethod m : kCoverMethods) {
    const std::string method = ToString(m);
    const ColorError& e = s.color[static_cast<int>(m)];
    const bool missing = (m == CoverMethod::kPastOnly && !s.past_absent.empty()) ||
                         ((m == CoverMethod::kHomography || m == CoverMethod::kInpaint) && !s.baselines_absent.empty());
    const std::string why_missing = m == CoverMethod::kPastOnly ? s.past_absent : s.baselines_absent;
    if (missing) {
      figures.Set("psnr_db." + method, NAN, why_missing);
      figures.Set("color_mae." + method, NAN, why_missing);
    } else {
      figures.Psnr("psnr_db." + method, e, "arm pixels");
      figures.Mae("color_mae." + method, e, "arm pixels");
    }
    if (!all_classes) continue;
    for (OcclusionClass c : kTrueClasses) {
      const ColorError& ec = s.color_by_class[static_cast<int>(m)][static_cast<int>(c)];
      const std::string at = method + "." + ToString(c);
      if (missing) {
        figures.Set("psnr_db_by_true_class." + at, NAN, why_missing);
        figures.Set("color_mae_by_true_class." + at, NAN, why_missing);
      } else {
        figures.Psnr("psnr_db_by_true_class." + at, ec, std::string("pixels of true class ") + ToString(c));
        figures.Mae("color_mae_by_true_class." + at, ec, std::string("pixels of true class ") + ToString(c));
      }
    }
  }
}

// The changed region's figures and the arm area's, where there are any.
void ChangeAndArmFigures(const Scores& s, nlohmann::json& out, Figures& figures) {
  if (s.changed > 0) {
    out["changed"]["pixels"] = s.changed;
    out["changed"]["pipeline_from_past"] = Scores::Ratio(s.changed_from_past, s.changed);
    out["changed"]["pipeline_from_stale"] = Scores::Ratio(s.changed_from_stale, s.changed);
    out["changed"]["unseen_since_change"] = Scores::Ratio(s.changed_unseen, s.changed);
    for (CoverMethod m : kCoverMethods) {
      figures.Psnr(std::string("changed.psnr_db.") + ToString(m), s.color_changed[static_cast<int>(m)], "changed arm pixels");
    }
  }
  if (s.arm_true + s.arm_pipeline > 0) {
    out["arm_area"] = {{"iou", s.arm_iou()},
                       {"true_pixels", s.arm_true},
                       {"pipeline_pixels", s.arm_pipeline},
                       {"hidden_by_foreground_pixels", s.arm_hidden},
                       {"foreground_kept_pixels", s.arm_hidden_kept}};
    figures.Set("arm_area.foreground_kept", Scores::Ratio(s.arm_hidden_kept, s.arm_hidden), "no arm pixel is hidden by a foreground");
  }
}

}  // namespace

nlohmann::json Scores::ToJson() const {
  nlohmann::json out;
  Figures figures(&out);
  const bool classes = frames_with_classes > 0;
  // Figures over part of the frames only would mislead: the class figures need every frame's classes.
  const bool all_classes = classes && frames_with_classes == frames;
  out["frames"] = frames;
  const std::string no_classes = classes ? "true classes for only " + std::to_string(frames_with_classes) + " of " +
                                               std::to_string(frames) + " frames (" + classes_absent + ")"
                                         : classes_absent;
  figures.Set("precision", all_classes ? precision() : NAN,
              all_classes ? "nothing recovered: no arm pixel's background was found by a side camera" : no_classes);
  figures.Set("recall", all_classes ? recall() : NAN,
              all_classes ? "nothing to recover: no side camera sees the background of any arm pixel" : no_classes);
  figures.Set("class_c_detection", all_classes ? class_c_detection() : NAN,
              all_classes ? "no class-c pixels: a side camera sees the background of every arm pixel" : no_classes);
  out["recovered_pixels"] = recovered;
  out["correct_pixels"] = correct;
  out["recoverable_pixels"] = recoverable;
  out["class_c_pixels"] = class_c;
  ColorFigures(*this, all_classes, figures);
  if (all_classes) {
    for (CoverClass p : kPipelineClasses) {
      for (OcclusionClass c : kTrueClasses) {
        out["confusion"][ToString(p)][ToString(c)] = confusion[static_cast<int>(p)][static_cast<int>(c)];
      }
    }
  } else {
    for (const char* key : {"psnr_db_by_true_class", "color_mae_by_true_class", "confusion"}) {
      out[key] = nullptr;
      out["absent"][key] = no_classes;
    }
  }
  ChangeAndArmFigures(*this, out, figures);
  const std::int64_t wrong = recovered - correct;
  out["rejected_behind_pixels"] = rejected_behind;
  if (filled_age.total() > 0) out["filled_age"] = filled_age.ToJson();
  if (flicker_pixels > 0) {
    out["flicker"] = {{"levels", flicker_absolute / (3.0 * static_cast<double>(flicker_pixels))}, {"pixels", flicker_pixels}};
  }
  figures.Set("depth_error_mm.correct", correct > 0 ? depth_error_correct_mm / static_cast<double>(correct) : NAN,
              "no correct recovered pixels");
  figures.Set("depth_error_mm.wrong", wrong > 0 ? depth_error_wrong_mm / static_cast<double>(wrong) : NAN,
              "no wrong recovered pixels");
  const double n = frames > 0 ? frames : 1;
  out["ms_per_frame"] = {{"arm_area", times.arm_area_ms / n},
                         {"hidden_area", times.hidden_area_ms / n},
                         {"fill_blend", times.fill_blend_ms / n},
                         {"class_image", times.class_image_ms / n},
                         {"memory", times.memory_ms / n},
                         {"color_transfer", times.color_ms / n},
                         {"total", times.total_ms() / n}};
  return out;
}

namespace {

// The center's arm area against the true one (the arm pixels the simulator saw), into s.
void ScoreArmArea(const cv::Mat& arm_mask, const cv::Mat& pipeline_arm, const cv::Mat& class_map, Scores* s) {
  for (int v = 0; v < arm_mask.rows; ++v) {
    const auto* t = arm_mask.ptr<std::uint8_t>(v);
    const auto* p = pipeline_arm.ptr<std::uint8_t>(v);
    const auto* cls = class_map.ptr<std::uint8_t>(v);
    for (int u = 0; u < arm_mask.cols; ++u) {
      const bool kept = cls[u] == static_cast<std::uint8_t>(CoverClass::kForeground);
      s->arm_true += t[u] != 0;
      s->arm_pipeline += p[u] != 0;
      s->arm_both += t[u] != 0 && p[u] != 0;
      // The model's arm, where the truth sees something else: hidden by a nearer surface.
      if ((p[u] != 0 || kept) && t[u] == 0) {
        ++s->arm_hidden;
        s->arm_hidden_kept += kept;
      }
    }
  }
}

// One frame's scores before its pixels: the counts, the timings, and what is absent.
Scores FrameScores(const TruthFrame& truth, const HalfDrResult& result, const Baselines& baselines) {
  Scores s;
  s.frames = 1;
  s.times = result.times;
  s.rejected_behind = result.rejected_behind_px;
  if (!truth.truth_class.empty()) {
    s.frames_with_classes = 1;
  } else {
    s.classes_absent = truth.classes_absent.empty() ? "no true classes" : truth.classes_absent;
  }
  if (baselines.past_only.empty()) s.past_absent = "no past image";
  s.baselines_absent = baselines.not_computed;
  return s;
}

}  // namespace

Scores ScoreFrame(const TruthFrame& truth, const HalfDrResult& result, const Baselines& baselines,
                  const std::array<double, 2>& side_fb_mm_px) {
  Scores s = FrameScores(truth, result, baselines);
  const bool classes = !truth.truth_class.empty();
  const cv::Mat& truth_color = truth.arm_free_bgr;
  const cv::Mat& arm_mask = truth.arm_mask.center();
  HALFDR_CHECK(!truth_color.empty() && (classes || !arm_mask.empty()));
  // The center's arm area against the true one (the arm pixels the simulator saw).
  if (!arm_mask.empty() && !result.arm.center().mask.empty()) ScoreArmArea(arm_mask, result.arm.center().mask, result.class_map, &s);
  const std::array<const cv::Mat*, 4> covers = {&result.cover_bgr, &baselines.past_only, &baselines.homography,
                                                &baselines.inpaint};
  for (int v = 0; v < truth_color.rows; ++v) {
    const std::uint8_t* changed = truth.changed.empty() ? nullptr : truth.changed.ptr<std::uint8_t>(v);
    const double* last_change = truth.last_change_s.empty() ? nullptr : truth.last_change_s.ptr<double>(v);
    const double* last_seen = truth.last_seen_s.empty() ? nullptr : truth.last_seen_s.ptr<double>(v);
    const float* age = result.age_s.empty() ? nullptr : result.age_s.ptr<float>(v);
    for (int u = 0; u < truth_color.cols; ++u) {
      const int pipeline_class = result.class_map.at<std::uint8_t>(v, u);
      OcclusionClass cls = OcclusionClass::kNoBackground;
      if (classes) {
        cls = static_cast<OcclusionClass>(truth.truth_class.at<std::uint8_t>(v, u));
        if (pipeline_class != 0) ++s.confusion[static_cast<std::size_t>(pipeline_class)][static_cast<std::size_t>(cls)];
        if (cls == OcclusionClass::kNotArm || cls == OcclusionClass::kNoBackground) continue;
      } else if (arm_mask.at<std::uint8_t>(v, u) == 0) {
        continue;
      }
      // Color errors over the true arm area (where the arm hides a background).
      const cv::Vec3b want = truth_color.at<cv::Vec3b>(v, u);
      for (CoverMethod m : kCoverMethods) {
        const cv::Mat& cover = *covers[static_cast<int>(m)];
        if (cover.empty()) continue;
        const cv::Vec3b got = cover.at<cv::Vec3b>(v, u);
        s.color[static_cast<int>(m)].Add(got, want);
        if (classes) s.color_by_class[static_cast<int>(m)][static_cast<int>(cls)].Add(got, want);
        if (changed != nullptr && changed[u] != 0) s.color_changed[static_cast<int>(m)].Add(got, want);
      }
      const bool filled = IsFilled(static_cast<CoverClass>(pipeline_class));
      if (filled && age != nullptr) s.filled_age.Add(age[u]);
      if (changed != nullptr && changed[u] != 0) {
        ++s.changed;
        if (last_change != nullptr && last_seen != nullptr && last_seen[u] < last_change[u]) ++s.changed_unseen;
        if (filled) {
          ++s.changed_from_past;
          // Stale: the content is older than the time since the pixel last changed (an
          // unknown age, the past image's, is older than any change).
          const double since_change = last_change != nullptr ? truth.t_s - last_change[u] : 0.0;
          const double a = age != nullptr ? age[u] : BackgroundMemory::kUnknownAge;
          if (a > since_change) ++s.changed_from_stale;  // not the inpainted (-1)
        }
      }
      if (!classes) continue;
      const bool left_sees = cls == OcclusionClass::kLeftOnly || cls == OcclusionClass::kBoth;
      const bool right_sees = cls == OcclusionClass::kRightOnly || cls == OcclusionClass::kBoth;
      if (left_sees || right_sees) ++s.recoverable;
      if (cls == OcclusionClass::kNeither) {
        ++s.class_c;
        if (filled) ++s.class_c_to_past;
      }
      if (pipeline_class == 0 || filled || pipeline_class == static_cast<int>(CoverClass::kForeground)) {
        continue;
      }
      ++s.recovered;
      const int source = result.hidden.source.at<std::uint8_t>(v, u);
      const double z_mm = truth.arm_free_depth_mm.empty() ? 0.0 : truth.arm_free_depth_mm.at<std::uint16_t>(v, u);
      const double error_mm = std::abs(1e3 * result.hidden.depth_m.at<float>(v, u) - z_mm);
      // Half a pixel of the source camera's disparity in depth: z^2 / (2 f b_K).
      const double fb_mm = source == 1 || source == 2 ? side_fb_mm_px[static_cast<std::size_t>(source - 1)] : 0.0;
      const bool close = z_mm > 0 && fb_mm > 0 && error_mm <= z_mm * z_mm / (2 * fb_mm);
      const bool seen = (source == 1 && left_sees) || (source == 2 && right_sees);
      if (close && seen) {
        ++s.correct;
        s.depth_error_correct_mm += error_mm;
      } else {
        s.depth_error_wrong_mm += error_mm;
      }
    }
  }
  return s;
}

}  // namespace halfdr
