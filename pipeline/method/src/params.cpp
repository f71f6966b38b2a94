#include "halfdr/method/params.h"

#include <cmath>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "halfdr/common/yaml_fields.h"

namespace halfdr {

std::string NumericParam::option() const {
  std::string out = std::string("--") + name;
  for (char& c : out) {
    if (c == '_') c = '-';
  }
  return out;
}

std::string NumericParam::range() const {
  return std::string(min_inclusive ? "[" : "(") + FormatNumber(min) + ", " + FormatNumber(max) + "]";
}

std::string NumericParam::Problem(double value) const {
  const bool above_min = min_inclusive ? value >= min : value > min;
  const bool whole = !integer || value == std::floor(value);
  if (above_min && value <= max && whole) return "";
  return std::string(name) + " (" + FormatNumber(value) + "): expected " + (integer ? "a whole number" : "a number") +
         " in " + range();
}

const std::vector<NumericParam>& NumericParams() {
  static const std::vector<NumericParam> table = {
      {"alpha", "Arm opacity (eq. 7): 0 transparent, 1 opaque", 0, 1, true, false,
       [](const HalfDrParams& p) { return p.alpha; }, [](HalfDrParams* p, double v) { p->alpha = v; }},
      {"margin_px", "Grow the arm masks by this many pixels (calibration error)", 0, 200, true, true,
       [](const HalfDrParams& p) { return static_cast<double>(p.margin_px); },
       [](HalfDrParams* p, double v) { p->margin_px = static_cast<int>(v); }, "--margin"},
      {"foreground_margin_mm",
       "Where the measured depth is nearer than the arm model by more than this, keep the live pixel: something stands in front of the arm (0: off)",
       0, 1e4, true, false, [](const HalfDrParams& p) { return p.foreground_margin_mm; },
       [](HalfDrParams* p, double v) { p->foreground_margin_mm = v; }},
      {"max_depth_m", "Far limit in metres: farther surfaces are not searched (0: none)", 0, 1e4, true, false,
       [](const HalfDrParams& p) { return p.hidden.max_depth_m; },
       [](HalfDrParams* p, double v) { p->hidden.max_depth_m = v; }},
      {"max_e_px", "Paper mode: largest e = J(d), in pixels of disparity (eq. 6)", 0, 100, false, false,
       [](const HalfDrParams& p) { return p.hidden.max_e_px; },
       [](HalfDrParams* p, double v) { p->hidden.max_e_px = v; }},
      {"max_e_prime_px", "Paper mode: largest e' (how sharply J rises), in pixels of disparity (eq. 6)", 0, 100,
       false, false, [](const HalfDrParams& p) { return p.hidden.max_e_prime_px; },
       [](HalfDrParams* p, double v) { p->hidden.max_e_prime_px = v; }},
      {"max_e_mm", "Paper mode, the paper's own units: largest e in millimetres of depth, instead of max_e_px (0: off)",
       0, 1e4, true, false, [](const HalfDrParams& p) { return p.hidden.max_e_mm; },
       [](HalfDrParams* p, double v) { p->hidden.max_e_mm = v; }},
      {"max_e_prime_mm", "Paper mode with max_e_mm: largest e' in millimetres of depth", 0, 1e4, false, false,
       [](const HalfDrParams& p) { return p.hidden.max_e_prime_mm; },
       [](HalfDrParams* p, double v) { p->hidden.max_e_prime_mm = v; }},
      {"max_step_px", "Zero-crossing mode: neighbouring side pixels further apart in disparity are a depth edge", 0,
       100, false, false, [](const HalfDrParams& p) { return p.hidden.max_step_px; },
       [](HalfDrParams* p, double v) { p->hidden.max_step_px = v; }},
      {"edge_reach_px", "Zero-crossing mode: a surface's last side pixel also covers center pixels this near where it lands",
       0, 1, true, false, [](const HalfDrParams& p) { return p.hidden.edge_reach_px; },
       [](HalfDrParams* p, double v) { p->hidden.edge_reach_px = v; }},
      {"smooth_depth", "Side depths are smoothed on their surfaces: a bilateral filter of range sigma this many times their measured noise (0: off)",
       0, 100, true, false, [](const HalfDrParams& p) { return p.hidden.smooth_depth; },
       [](HalfDrParams* p, double v) { p->hidden.smooth_depth = v; }},
      {"close_gap_px", "Side depth gaps up to this many pixels between two ends on one surface are closed before the search (0: off)",
       0, 100, true, true, [](const HalfDrParams& p) { return static_cast<double>(p.hidden.close_gap_px); },
       [](HalfDrParams* p, double v) { p->hidden.close_gap_px = static_cast<int>(v); }},
      {"shadow_fill_px", "Side depth gaps up to this many pixels between the arm and a surface continue the surface (0: off)",
       0, 200, true, true, [](const HalfDrParams& p) { return static_cast<double>(p.hidden.shadow_fill_px); },
       [](HalfDrParams* p, double v) { p->hidden.shadow_fill_px = static_cast<int>(v); }},
      {"memory", "1: fill what no side camera sees from the background memory; 0: from the past image alone (the paper's)",
       0, 1, true, true, [](const HalfDrParams& p) { return p.memory.enabled ? 1.0 : 0.0; },
       [](HalfDrParams* p, double v) { p->memory.enabled = v != 0; }},
      {"max_age_s", "Memory fills older than this many seconds are marked stale in the class map (0: never)", 0, 1e6,
       true, false, [](const HalfDrParams& p) { return p.memory.max_age_s; },
       [](HalfDrParams* p, double v) { p->memory.max_age_s = v; }},
      {"color_transfer", "1 (the default): map each side camera's colors to the center's (a robust per-channel gain every frame); 0: off",
       0, 1, true, true, [](const HalfDrParams& p) { return p.colors.enabled ? 1.0 : 0.0; },
       [](HalfDrParams* p, double v) { p->colors.enabled = v != 0; }},
      {"memory_sides", "Memory: 1 lets a recovered pixel that disagrees with it replace it (after memory_confirm_frames); 0: recovered pixels only renew it",
       0, 1, true, true, [](const HalfDrParams& p) { return p.memory.replace_from_sides ? 1.0 : 0.0; },
       [](HalfDrParams* p, double v) { p->memory.replace_from_sides = v != 0; }},
      {"memory_steady", "1: a recovered pixel that agrees with the memory shows the memory's color (steadier, the center's own)",
       0, 1, true, true, [](const HalfDrParams& p) { return p.memory.steady ? 1.0 : 0.0; },
       [](HalfDrParams* p, double v) { p->memory.steady = v != 0; }},
      {"memory_confirm_frames", "Memory: a recovered pixel that disagrees with it replaces it after this many frames in a row",
       1, 100, true, true, [](const HalfDrParams& p) { return static_cast<double>(p.memory.confirm_frames); },
       [](HalfDrParams* p, double v) { p->memory.confirm_frames = static_cast<int>(v); }},
      {"memory_change_radius_px",
       "Memory: with memory_sides, a recovered pixel replaces what the memory holds only this near where the center saw a change (0: anywhere)",
       0, 1000, true, true, [](const HalfDrParams& p) { return static_cast<double>(p.memory.change_radius_px); },
       [](HalfDrParams* p, double v) { p->memory.change_radius_px = static_cast<int>(v); }},
      {"memory_edge_px", "Memory: center pixels this near the arm area are not taken (the arm's edge)", 0, 50, true,
       true, [](const HalfDrParams& p) { return static_cast<double>(p.memory.edge_px); },
       [](HalfDrParams* p, double v) { p->memory.edge_px = static_cast<int>(v); }},
      {"visibility",
       "1: a side match behind the surface the memory holds is kept only where a side camera sees that surface gone; 0: off",
       0, 1, true, true, [](const HalfDrParams& p) { return p.visibility.enabled ? 1.0 : 0.0; },
       [](HalfDrParams* p, double v) { p->visibility.enabled = v != 0; }},
      {"visibility_behind_px",
       "Visibility: how far behind the remembered surface, in pixels of disparity, a match contradicts it (and free space is seen)",
       0, 100, true, false, [](const HalfDrParams& p) { return p.visibility.behind_px; },
       [](HalfDrParams* p, double v) { p->visibility.behind_px = v; }},
      {"visibility_window_px", "Visibility: the free-space test's window around a projection, in pixels either side",
       0, 10, true, true, [](const HalfDrParams& p) { return static_cast<double>(p.visibility.window_px); },
       [](HalfDrParams* p, double v) { p->visibility.window_px = static_cast<int>(v); }},
  };
  return table;
}

std::vector<std::string> ParamProblems(const HalfDrParams& params) {
  std::vector<std::string> problems;
  for (const NumericParam& p : NumericParams()) {
    std::string problem = p.Problem(p.get(params));
    if (!problem.empty()) problems.push_back(std::move(problem));
  }
  return problems;
}

nlohmann::json ParamsToJson(const HalfDrParams& params) {
  nlohmann::json out;
  out["mode"] = ToString(params.hidden.mode);
  for (const NumericParam& p : NumericParams()) out[p.name] = p.get(params);
  return out;
}

HalfDrParams LoadParams(const std::filesystem::path& path, HalfDrParams defaults, bool* mode_given) {
  if (mode_given != nullptr) *mode_given = false;
  const YAML::Node root = yaml::LoadFile(path);
  ProblemList problems;
  yaml::MapReader top(root, path.string(), "", &problems);
  yaml::MapReader params = top.Map("params", "params");
  HalfDrParams out = defaults;
  if (params.valid()) {
    if (params.Has("mode")) {
      const std::string mode = params.String("mode");
      try {
        out.hidden.mode = ParseHiddenAreaMode(mode);
        if (mode_given != nullptr) *mode_given = true;
      } catch (const InputError& e) {
        params.Problem("mode", e.what());
      }
    }
    for (const NumericParam& p : NumericParams()) {
      if (!params.Has(p.name)) continue;
      const double value = params.Number(p.name, std::nan(""));
      if (std::isnan(value)) continue;  // not a finite number: reported by Number
      const std::string problem = p.Problem(value);
      if (problem.empty()) {
        p.set(&out, value);
      } else {
        params.Problem(p.name, problem);
      }
    }
    params.RejectUnknownKeys();
  }
  top.RejectUnknownKeys();
  problems.ThrowIfAny();
  return out;
}

}  // namespace halfdr
