// Accuracy gates (gates.h; docs/commands.md, "halfdr gate").

#include "halfdr/eval/gates.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"
#include "halfdr/common/markup.h"
#include "halfdr/common/yaml_fields.h"
#include "halfdr/method/hidden_area.h"

namespace halfdr {

namespace {

const std::vector<std::string> kMethods = {"pipeline", "past_only", "homography", "inpaint"};
const std::vector<std::string> kClasses = {"a_left_only", "b_right_only", "both", "c_neither", "no_background"};

bool In(const std::vector<std::string>& list, const std::string& s) { return std::find(list.begin(), list.end(), s) != list.end(); }

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream in(path);
  for (std::string part; std::getline(in, part, '.');) parts.push_back(part);
  return parts;
}

// The figure's full path ("psnr_db" is the pipeline's), or "" when no such figure exists.
std::string Normalized(const std::string& figure) {
  if (figure == "psnr_db" || figure == "changed.psnr_db") return figure + ".pipeline";
  const std::vector<std::string> p = Split(figure);
  const auto is = [&](std::size_t n, const char* first) { return p.size() == n && p[0] == first; };
  if (p.size() == 1 && (p[0] == "precision" || p[0] == "recall" || p[0] == "class_c_detection")) return figure;
  if ((is(2, "psnr_db") || is(2, "color_mae")) && In(kMethods, p[1])) return figure;
  if ((is(3, "psnr_db_by_true_class") || is(3, "color_mae_by_true_class")) && In(kMethods, p[1]) && In(kClasses, p[2])) {
    return figure;
  }
  if (is(3, "changed") && p[1] == "psnr_db" && In(kMethods, p[2])) return figure;
  if (is(2, "changed") && (p[1] == "pipeline_from_past" || p[1] == "pipeline_from_stale" || p[1] == "unseen_since_change")) {
    return figure;
  }
  if (is(2, "arm_area") && (p[1] == "iou" || p[1] == "foreground_kept")) return figure;
  if (figure == "flicker.levels" || figure == "filled_age.mean_s") return figure;
  if (is(2, "depth_error_mm") && (p[1] == "correct" || p[1] == "wrong")) return figure;
  return "";
}

std::string Number(double v) { return FormatNumber(v, 6); }

std::string Shown(const FigureValue& v) {
  if (v.exact) return "exact";
  return v.defined() ? Number(v.value) : "n/a";
}

std::string Xml(const std::string& text) { return EscapeMarkup(text); }

// Text in a Markdown table's cell: a "|" (as in a sweep's run id) would end the cell.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// The reason of an undefined figure, from its "absent".
std::string WhyUndefined(const nlohmann::json& figures, const std::string& path) {
  if (figures.contains("absent") && figures["absent"].contains(path) && figures["absent"][path].is_string()) {
    return figures["absent"][path].get<std::string>();
  }
  return figures.contains(Split(path)[0]) ? "null without a reason" : "not in the results";
}

// The pixels a proportion figure counts over (its denominator in the eval JSON), or 0.
double PixelsCounted(const nlohmann::json& figures, const std::string& figure) {
  const char* key = figure == "precision"           ? "recovered_pixels"
                    : figure == "recall"            ? "recoverable_pixels"
                    : figure == "class_c_detection" ? "class_c_pixels"
                                                    : nullptr;
  if (key == nullptr || !figures.contains(key) || !figures[key].is_number()) return 0;
  return figures[key].get<double>();
}

// "margin 0.00055 (3201 of 5793822 pixels), stated 0.0005": the distance the run keeps
// from the threshold, in pixels for a proportion, and the gate's stated margin with
// "thin" where the run comes nearer.
std::string MarginText(const Gate& g, const nlohmann::json& figures, double used) {
  std::string text = "margin " + Number(used);
  const double pixels = PixelsCounted(figures, g.figure);
  if (pixels > 0) {
    text += " (" + std::to_string(std::llround(used * pixels)) + " of " + std::to_string(std::llround(pixels)) +
            " pixels)";
  }
  if (g.margin) {
    text += ", stated " + Number(*g.margin);
    if (used < *g.margin) text += " (thin: " + Number(*g.margin - used) + " short of it)";
  }
  return text;
}

}  // namespace

GateFile GateFile::Load(const std::filesystem::path& path) {
  const YAML::Node root = yaml::LoadFile(path);
  ProblemList problems;
  GateFile out;
  out.file = path.string();
  yaml::MapReader top(root, out.file, "", &problems);
  const YAML::Node list = top.Child("gates");
  if (!list.IsDefined() || !list.IsSequence() || list.size() == 0) {
    top.Problem("gates", "gates should be a list of gates (figure: and min:, max:, beats: or max_drop:)");
  } else {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string context = "gate " + std::to_string(i + 1);
      yaml::MapReader g(list[i], out.file, context, &problems);
      if (!g.valid()) continue;
      Gate gate;
      gate.where = yaml::Where(out.file, list[i]);
      gate.figure = g.String("figure");
      gate.mode = g.String("mode", "");
      gate.scene = g.String("scene", "");
      gate.sensor = g.String("sensor", "");
      if (g.Has("min")) gate.min = g.Number("min");
      if (g.Has("max")) gate.max = g.Number("max");
      gate.beats = g.String("beats", "");
      gate.by = g.Number("by", 0.0);
      if (g.Has("max_drop")) gate.max_drop = g.Number("max_drop");
      if (g.Has("max_drop_relative")) gate.max_drop_relative = g.Number("max_drop_relative");
      gate.undefined_ok = g.String("undefined_ok", "");
      gate.pool = g.String("pool", "");
      if (g.Has("margin")) {
        gate.margin = g.Number("margin");
        if (!(*gate.margin > 0) || !std::isfinite(*gate.margin)) {
          g.Problem("margin", "margin " + Number(*gate.margin) + ": expected a positive number in the figure's units");
        } else if (!gate.min && !gate.max && gate.beats.empty()) {
          g.Problem("margin", "margin goes with min, max or beats (the threshold it keeps its distance from)");
        }
      }
      g.RejectUnknownKeys();
      if (!g.valid() || gate.figure.empty()) continue;
      const std::string normalized = Normalized(gate.figure);
      if (normalized.empty()) {
        g.Problem("figure", "figure \"" + gate.figure +
                                "\": expected precision, recall, class_c_detection, psnr_db[.METHOD], color_mae.METHOD, "
                                "psnr_db_by_true_class.METHOD.CLASS, changed.psnr_db[.METHOD], arm_area.iou, "
                                "flicker.levels, ... (docs/commands.md, \"halfdr gate\")");
      }
      gate.figure = normalized;
      if (!gate.mode.empty() && !ValueNamed(kHiddenAreaModeNames, gate.mode)) {
        g.Problem("mode", "mode \"" + gate.mode + "\": expected " + NameChoice(kHiddenAreaModeNames));
      }
      if (!gate.beats.empty() && (!In(kMethods, gate.beats) || gate.beats == "pipeline")) {
        g.Problem("beats", "beats \"" + gate.beats + "\": expected past_only, homography or inpaint");
      }
      const std::vector<std::string> parts = Split(normalized);
      const bool pipeline_psnr = !normalized.empty() && std::find(parts.begin(), parts.end(), "pipeline") != parts.end() &&
                                 normalized.find("psnr_db") != std::string::npos;
      if (!gate.beats.empty() && !normalized.empty() && !pipeline_psnr) {
        g.Problem("beats", "beats goes with a PSNR of the pipeline (psnr_db, psnr_db_by_true_class.pipeline.CLASS, "
                           "changed.psnr_db)");
      }
      if (!gate.pool.empty() && std::find(std::begin(kPoolableFigures), std::end(kPoolableFigures), normalized) ==
                                    std::end(kPoolableFigures)) {
        g.Problem("pool", "pool goes with precision, recall or class_c_detection (ratios of pixel counts, which pool); "
                          "figure \"" + gate.figure + "\" does not pool");
      }
      if (!gate.pool.empty() && (!gate.scene.empty() || gate.max_drop || gate.max_drop_relative)) {
        g.Problem("pool", "a pooled gate names its runs by pool: alone (no scene:, no max_drop)");
      }
      if (!gate.min && !gate.max && gate.beats.empty() && !gate.max_drop && !gate.max_drop_relative) {
        g.Problem("gate " + std::to_string(i + 1) + " checks nothing: give min, max, beats or max_drop");
      }
      out.gates.push_back(gate);
    }
  }
  top.RejectUnknownKeys();
  problems.ThrowIfAny();
  return out;
}

bool GateApplies(const Gate& gate, const std::string& scene, const std::string& sensor) {
  return gate.pool.empty() && (gate.scene.empty() || gate.scene == scene) && (gate.sensor.empty() || gate.sensor == sensor);
}

void CheckGatesFit(const GateFile& file, const std::vector<RunFacts>& runs, const std::string& baseline_file) {
  ProblemList problems;
  const auto named = [](const RunFacts& run) { return run.id.empty() ? std::string("this run") : "run \"" + run.id + "\""; };
  int applied = 0;
  for (const Gate& g : file.gates) {
    bool about = false, evaluated = false;
    for (const RunFacts& run : runs) {
      if (!GateApplies(g, run.scene, run.sensor)) continue;
      about = true;
      if (!g.mode.empty() && std::find(run.modes.begin(), run.modes.end(), g.mode) == run.modes.end()) continue;
      evaluated = true;
      ++applied;
      if (!run.checked) continue;
      if (g.figure.rfind("changed.", 0) == 0 && !run.changes) {
        problems.Add(g.where + ": " + g.figure + " can never be evaluated in " + named(run) + ": scene \"" + run.scene +
                     "\" does not change after the past image");
      }
      if ((g.max_drop || g.max_drop_relative) && run.baseline == nullptr) {
        problems.Add(g.where + ": max_drop compares with a baseline run; " +
                     (baseline_file.empty() ? std::string("give --baseline EVAL.json")
                                            : named(run) + " is not in " + baseline_file));
      }
    }
    if (about && !evaluated) {
      problems.Add(g.where + ": the gate is on mode " + g.mode + ", which " +
                   (runs.size() == 1 ? "this run does not evaluate" : "no run of its scene and sensor evaluates") +
                   " (give --mode " + g.mode + " or all)");
    }
  }
  const bool pooled = std::any_of(file.gates.begin(), file.gates.end(), [](const Gate& g) { return !g.pool.empty(); });
  if (applied == 0 && !pooled && problems.empty()) {
    std::string scenes;
    for (const RunFacts& run : runs) {
      const std::string what = "\"" + run.scene + "\" (" + (run.sensor.empty() ? "?" : run.sensor) + ")";
      if (scenes.find(what) == std::string::npos) scenes += (scenes.empty() ? "" : ", ") + what;
    }
    problems.Add(file.file + ": no gate is about " + (runs.size() == 1 ? "this run's" : "the runs'") +
                 " scene and sensor: " + scenes + " (a gate's scene: and sensor: say which runs it is about)");
  }
  for (const RunFacts& run : runs) {
    if (run.baseline == nullptr) continue;
    const nlohmann::json& baseline = *run.baseline;
    const std::string where = "--baseline" + (run.id.empty() ? std::string() : " (run \"" + run.id + "\")");
    const std::string scene = baseline.value("scene", "");
    if (scene != run.scene) problems.Add(where + ": a run of scene \"" + scene + "\"; this run is of \"" + run.scene + "\"");
    const std::string sensor = baseline.contains("sensor") && baseline["sensor"].is_string() ? baseline["sensor"].get<std::string>() : "";
    if (!run.sensor.empty() && !sensor.empty() && sensor != run.sensor) {
      problems.Add(where + ": made with the " + sensor + " sensor; this run uses " + run.sensor);
    }
    const int frames = baseline.value("frames", 0);
    if (run.frames > 0 && frames != run.frames) {
      problems.Add(where + ": " + std::to_string(frames) + " frames; this run evaluates " + std::to_string(run.frames));
    }
  }
  problems.ThrowIfAny();
}

namespace {

// One gate checked on one mode's figures: each of its checks adds a result.
class ModeCheck {
 public:
  ModeCheck(const Gate& gate, const std::string& mode, const nlohmann::json& figures, std::vector<GateResult>* out)
      : g_(gate), figures_(figures), out_(out), value_(LookUpFigure(figures, gate.figure)), what_(mode + " " + gate.figure),
        undefined_(!value_.defined() && !value_.exact), why_(undefined_ ? WhyUndefined(figures, gate.figure) : ""),
        v_(value_.exact ? INFINITY : value_.value) {}

  // min: and max:.
  void Bounds() const {
    if (g_.min) {
      const std::string check = ">= " + Number(*g_.min);
      if (undefined_) {
        Undefined(check);
      } else {
        Add(check, v_ >= *g_.min, value_.exact ? "margin infinite" : MarginText(g_, figures_, v_ - *g_.min));
      }
    }
    if (g_.max) {
      const std::string check = "<= " + Number(*g_.max);
      if (undefined_) {
        Undefined(check);
      } else {
        Add(check, v_ <= *g_.max, value_.exact ? "infinite" : MarginText(g_, figures_, *g_.max - v_));
      }
    }
  }

  // beats: METHOD by: DB, the same figure of another method.
  void Beats() const {
    if (g_.beats.empty()) return;
    std::vector<std::string> parts = Split(g_.figure);
    std::replace(parts.begin(), parts.end(), std::string("pipeline"), g_.beats);
    std::string other_path;
    for (const std::string& p : parts) other_path += (other_path.empty() ? "" : ".") + p;
    const FigureValue other = LookUpFigure(figures_, other_path);
    const std::string check = "beats " + g_.beats + " by " + Number(g_.by);
    if (undefined_ || (!other.defined() && !other.exact)) {
      Add(check, false, "undefined: " + (undefined_ ? why_ : g_.beats + " " + WhyUndefined(figures_, other_path)), other);
    } else if (other.exact) {
      Add(check, false, g_.beats + " is exact", other);
    } else {
      Add(check, v_ - other.value >= g_.by,
          g_.beats + " " + Number(other.value) + (value_.exact ? "" : ", " + MarginText(g_, figures_, v_ - other.value - g_.by)),
          other);
    }
  }

  // max_drop: and max_drop_relative: against the baseline's figures of the same mode.
  void Drops(const nlohmann::json& base_figures) const {
    const FigureValue base = LookUpFigure(base_figures, g_.figure);
    const auto drop_check = [&](const std::string& check, double allowed, bool relative) {
      if (undefined_ || (!base.defined() && !base.exact)) {
        Add(check, false, undefined_ ? "undefined: " + why_ : "the baseline has no value", base);
        return;
      }
      if (base.exact) {
        Add(check, value_.exact, "the baseline is exact", base);
        return;
      }
      const double drop = value_.exact ? -INFINITY : base.value - v_;
      const double measure = relative ? drop / std::abs(base.value) : drop;
      Add(check, measure <= allowed, "baseline " + Number(base.value) + ", drop " + Number(measure), base);
    };
    if (g_.max_drop) drop_check("drops at most " + Number(*g_.max_drop) + " from the baseline", *g_.max_drop, false);
    if (g_.max_drop_relative) {
      drop_check("drops at most " + Number(100 * *g_.max_drop_relative) + " % from the baseline", *g_.max_drop_relative, true);
    }
  }

 private:
  void Add(const std::string& check, bool passed, const std::string& detail,
           std::optional<FigureValue> reference = std::nullopt) const {
    GateResult r;
    r.name = what_ + " " + check;
    r.where = g_.where;
    r.value = value_;
    r.reference = reference;
    r.passed = passed;
    r.message = what_ + " = " + Shown(value_) + " (gate " + check + (detail.empty() ? "" : ", " + detail) + "): " +
                (passed ? "passed" : "FAILED");
    out_->push_back(r);
  }
  void Undefined(const std::string& check) const {
    Add(check, !g_.undefined_ok.empty(), "undefined: " + why_ + (g_.undefined_ok.empty() ? "" : "; allowed: " + g_.undefined_ok));
  }

  const Gate& g_;
  const nlohmann::json& figures_;
  std::vector<GateResult>* out_;
  const FigureValue value_;
  const std::string what_;
  const bool undefined_;
  const std::string why_;
  const double v_;
};

// The modes a gate is checked in: its own (when the run evaluated it), else every one.
std::vector<std::string> GateModes(const Gate& g, const nlohmann::json& eval) {
  std::vector<std::string> modes;
  if (!g.mode.empty()) {
    // A run that does not evaluate the gate's mode (a sweep's run of another mode) is not
    // its business; CheckGatesFit says so before a run that should have.
    if (eval.contains("modes") && eval["modes"].contains(g.mode)) modes.push_back(g.mode);
  } else if (eval.contains("modes")) {
    for (const auto& [name, figures] : eval["modes"].items()) modes.push_back(name);
  }
  return modes;
}

}  // namespace

std::vector<GateResult> CheckGates(const GateFile& file, const nlohmann::json& eval, const nlohmann::json* baseline) {
  std::vector<GateResult> out;
  const std::string scene = eval.value("scene", "");
  const std::string sensor = eval.contains("sensor") && eval["sensor"].is_string() ? eval["sensor"].get<std::string>() : "";
  // A sweep's pooled figures (PooledEval) carry their group as "pool".
  const std::string pool = eval.value("pool", "");
  const nlohmann::json none = nlohmann::json::object();
  for (const Gate& g : file.gates) {
    const bool applies = pool.empty() ? GateApplies(g, scene, sensor) : g.pool == pool && (g.sensor.empty() || g.sensor == sensor);
    if (!applies) continue;
    for (const std::string& mode : GateModes(g, eval)) {
      const nlohmann::json& figures = eval.contains("modes") && eval["modes"].contains(mode) ? eval["modes"][mode] : none;
      const ModeCheck check(g, mode, figures, &out);
      check.Bounds();
      check.Beats();
      if ((g.max_drop || g.max_drop_relative) && baseline != nullptr) {
        check.Drops(baseline->contains("modes") && (*baseline)["modes"].contains(mode) ? (*baseline)["modes"][mode] : none);
      }
    }
  }
  return out;
}

std::string GatesJUnitXml(const std::vector<GateSuite>& suites) {
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
  for (const GateSuite& suite : suites) {
    const auto failures =
        std::count_if(suite.results.begin(), suite.results.end(), [](const GateResult& r) { return !r.passed; });
    xml << "  <testsuite name=\"" << Xml(suite.name) << "\" tests=\"" << suite.results.size() << "\" failures=\""
        << failures << "\" errors=\"0\" skipped=\"0\">\n";
    for (const GateResult& r : suite.results) {
      xml << "    <testcase classname=\"halfdr.gates\" name=\"" << Xml(r.name) << "\" file=\"" << Xml(r.where) << "\"";
      if (r.passed) {
        xml << "><system-out>" << Xml(r.message) << "</system-out></testcase>\n";
      } else {
        xml << "><failure message=\"" << Xml(r.message) << "\">" << Xml(r.where + ": " + r.message)
            << "</failure></testcase>\n";
      }
    }
    xml << "  </testsuite>\n";
  }
  xml << "</testsuites>\n";
  return xml.str();
}

std::string GatesMarkdown(const std::vector<GateSuite>& suites, const std::string& title) {
  std::size_t total = 0, failures = 0;
  for (const GateSuite& suite : suites) {
    total += suite.results.size();
    failures += static_cast<std::size_t>(
        std::count_if(suite.results.begin(), suite.results.end(), [](const GateResult& r) { return !r.passed; }));
  }
  const bool runs = suites.size() > 1;
  std::ostringstream md;
  md << "### " << title << ": "
     << (failures == 0 ? "every gate holds" : std::to_string(failures) + " of " + std::to_string(total) + " gates failed")
     << "\n\n" << (runs ? "| run " : "") << "| gate | value | result | detail |\n" << (runs ? "|---" : "")
     << "|---|---|---|---|\n";
  for (const GateSuite& suite : suites) {
    for (const GateResult& r : suite.results) {
      std::string detail = r.message.substr(r.message.find('(') + 1);
      detail = detail.substr(0, detail.rfind(')'));
      if (runs) md << "| " << Cell(suite.name) << " ";
      md << "| " << Cell(r.name) << " | " << Shown(r.value) << " | " << (r.passed ? "passed" : "**FAILED**") << " | "
         << Cell(detail) << " |\n";
    }
  }
  return md.str();
}

}  // namespace halfdr
