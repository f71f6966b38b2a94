#include "halfdr/report/speed_targets.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <optional>

#include <nlohmann/json.hpp>

#include "halfdr/common/error.h"
#include "halfdr/common/files.h"

namespace halfdr {

namespace {

struct Target {
  const char* name;
  const char* unit;  // how the figure is printed: "x", "/s", "%", "ms"
  bool at_least;     // the goal is a minimum (else a maximum)
  double goal;
  // The figure from the times, or nothing when a benchmark it needs is missing.
  std::function<std::optional<double>(const BenchmarkTimes&)> figure;
  // The time of halfdr's own work the figure is made of (ms, the one benchmark of a ratio
  // that is halfdr's): what a dispatch comparison compares.
  std::function<std::optional<double>(const BenchmarkTimes&)> own_time;
};

std::optional<double> Time(const BenchmarkTimes& times, const std::string& name) {
  const auto found = times.find(name);
  if (found == times.end() || !(found->second > 0)) return std::nullopt;
  return found->second;
}

constexpr char kScratch[] = "BM_RenderSet/reuse_static_views:0/xtion_noise:0/real_time";
constexpr char kScratchNoisy[] = "BM_RenderSet/reuse_static_views:0/xtion_noise:1/real_time";

// The own time of a target that is one benchmark's time.
std::function<std::optional<double>(const BenchmarkTimes&)> TimeOf(std::string name) {
  return [name](const BenchmarkTimes& t) { return Time(t, name); };
}

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {
      {"render from scratch: raw Embree's time / the renderer's", "x", true, 0.6,
       [](const BenchmarkTimes& t) -> std::optional<double> {
         const auto raw = Time(t, "BM_RawPacketTracing/real_time");
         const auto render = Time(t, kScratch);
         if (!raw || !render) return std::nullopt;
         return *raw / *render;
       },
       TimeOf(kScratch)},
      {"render from scratch: sets per second", "/s", true, 60,
       [](const BenchmarkTimes& t) -> std::optional<double> {
         const auto render = Time(t, kScratch);
         if (!render) return std::nullopt;
         return 1e3 / *render;
       },
       TimeOf(kScratch)},
      {"render from scratch with the xtion noise: sets per second", "/s", true, 45,
       [](const BenchmarkTimes& t) -> std::optional<double> {
         const auto render = Time(t, kScratchNoisy);
         if (!render) return std::nullopt;
         return 1e3 / *render;
       },
       TimeOf(kScratchNoisy)},
      {"the noise model, share of a full render", "%", false, 20,
       [](const BenchmarkTimes& t) -> std::optional<double> {
         const auto clean = Time(t, kScratch);
         const auto noisy = Time(t, kScratchNoisy);
         if (!clean || !noisy) return std::nullopt;
         return 100 * (*noisy - *clean) / *clean;
       },
       [](const BenchmarkTimes& t) -> std::optional<double> {
         const auto clean = Time(t, kScratch);
         const auto noisy = Time(t, kScratchNoisy);
         if (!clean || !noisy) return std::nullopt;
         return *noisy - *clean;
       }},
      {"arm area, three views (frame 135)", "ms", false, 5,
       [](const BenchmarkTimes& t) { return Time(t, "BM_ArmArea/frame:135"); },
       TimeOf("BM_ArmArea/frame:135")},
      {"hidden area + fill, zero-crossing (frame 135)", "ms", false, 1.5,
       [](const BenchmarkTimes& t) { return Time(t, "BM_HiddenAreaFillBlend/paper_mode:0/frame:135"); },
       TimeOf("BM_HiddenAreaFillBlend/paper_mode:0/frame:135")},
      {"memory + color transfer (the pipeline's stage timers, paper scene)", "ms", false, 1,
       [](const BenchmarkTimes& t) { return Time(t, "BM_MemoryAndColors/manual_time"); },
       TimeOf("BM_MemoryAndColors/manual_time")},
      {"paper mode: the literal search's time / its own (frame 135)", "x", true, 10,
       [](const BenchmarkTimes& t) -> std::optional<double> {
         const auto literal = Time(t, "BM_LiteralPaperJ/frame:135");
         const auto paper = Time(t, "BM_HiddenAreaFillBlend/paper_mode:1/frame:135");
         if (!literal || !paper) return std::nullopt;
         return *literal / *paper;
       },
       TimeOf("BM_HiddenAreaFillBlend/paper_mode:1/frame:135")},
      {"halfdr run --scene (paper scene): frames per second", "/s", true, 60,
       [](const BenchmarkTimes& t) -> std::optional<double> {
         const auto frame = Time(t, "BM_RunFrames/iterations:3/manual_time");
         if (!frame) return std::nullopt;
         return 1e3 / *frame;
       },
       TimeOf("BM_RunFrames/iterations:3/manual_time")},
      {"halfdr eval (paper scene, both modes, every baseline): frames per second", "/s", true, 20,
       [](const BenchmarkTimes& t) -> std::optional<double> {
         const auto frame = Time(t, "BM_EvaluateFrames/iterations:3/manual_time");
         if (!frame) return std::nullopt;
         return 1e3 / *frame;
       },
       TimeOf("BM_EvaluateFrames/iterations:3/manual_time")},
      {"halfdr serve: a frame's arrival to its delivery, 1 client", "ms", false, 1e3 / 30,
       [](const BenchmarkTimes& t) { return Time(t, "BM_ServeDelivery/clients:1/pipeline:1/real_time"); },
       TimeOf("BM_ServeDelivery/clients:1/pipeline:1/real_time")},
      {"halfdr serve: a frame's arrival to its delivery, 4 clients", "ms", false, 1e3 / 30,
       [](const BenchmarkTimes& t) { return Time(t, "BM_ServeDelivery/clients:4/pipeline:1/real_time"); },
       TimeOf("BM_ServeDelivery/clients:4/pipeline:1/real_time")},
  };
  return targets;
}

std::string Format(double value, const char* unit) {
  char text[64];
  const std::string u = unit;
  if (u == "x") {
    std::snprintf(text, sizeof text, "%.2fx", value);
  } else if (u == "%") {
    std::snprintf(text, sizeof text, "%.0f %%", value);
  } else if (u == "/s") {
    std::snprintf(text, sizeof text, "%.1f /s", value);
  } else {
    std::snprintf(text, sizeof text, "%.2f %s", value, unit);
  }
  return text;
}

double ToMilliseconds(double value, const std::string& unit) {
  if (unit == "ns") return value * 1e-6;
  if (unit == "us") return value * 1e-3;
  if (unit == "s") return value * 1e3;
  return value;  // ms
}

}  // namespace

void ReadBenchmarkTimes(const std::string& json_path, BenchmarkTimes* times) {
  std::string text = ReadTextFile(json_path, "Google Benchmark's JSON output");
  // Google Benchmark writes NaN and Infinity bare (a counter's coefficient of variation when
  // it is 0 every time), which JSON has no word for.
  for (const char* word : {"-Infinity", "Infinity", "NaN"}) {
    const std::string bare = std::string(": ") + word;
    for (std::size_t at = text.find(bare); at != std::string::npos; at = text.find(bare, at)) {
      text.replace(at, bare.size(), ": null");
    }
  }
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(json_path + ": not Google Benchmark's JSON output");
  }
  if (!doc.contains("benchmarks") || !doc["benchmarks"].is_array()) {
    throw InputError(json_path + ": not Google Benchmark's JSON output (no \"benchmarks\" list)");
  }
  // With --benchmark_repetitions, the median of the repetitions (Google Benchmark's
  // aggregate); else the one run.
  BenchmarkTimes medians;
  for (const nlohmann::json& b : doc["benchmarks"]) {
    if (!b.contains("name") || !b.contains("real_time") || !b["real_time"].is_number()) continue;
    const double ms = ToMilliseconds(b["real_time"].get<double>(), b.value("time_unit", std::string("ns")));
    if (b.value("run_type", std::string("iteration")) == "iteration") {
      (*times)[b["name"].get<std::string>()] = ms;
    } else if (b.value("aggregate_name", std::string()) == "median" && b.contains("run_name")) {
      medians[b["run_name"].get<std::string>()] = ms;
    }
  }
  for (const auto& [name, ms] : medians) (*times)[name] = ms;
}

std::vector<TargetResult> EvaluateTargets(const BenchmarkTimes& times) {
  std::vector<TargetResult> results;
  for (const Target& t : Targets()) {
    TargetResult r;
    r.target = t.name;
    r.goal = std::string(t.at_least ? ">= " : "<= ") + Format(t.goal, t.unit);
    const std::optional<double> figure = t.figure(times);
    if (!figure) {
      r.measured = "not run";
      r.met = "-";
    } else {
      r.measured = Format(*figure, t.unit);
      r.met = (t.at_least ? *figure >= t.goal : *figure <= t.goal) ? "yes" : "no";
    }
    results.push_back(r);
  }
  return results;
}

std::string FormatTargets(const std::vector<TargetResult>& results) {
  std::size_t width = 6;
  for (const TargetResult& r : results) width = std::max(width, r.target.size());
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %12s  %12s  %s\n", static_cast<int>(width), "target", "measured", "goal", "met");
  out += line;
  for (const TargetResult& r : results) {
    std::snprintf(line, sizeof line, "%-*s  %12s  %12s  %s\n", static_cast<int>(width), r.target.c_str(),
                  r.measured.c_str(), r.goal.c_str(), r.met.c_str());
    out += line;
  }
  return out;
}

std::vector<DispatchComparison> CompareDispatch(const BenchmarkTimes& free, const BenchmarkTimes& avx2) {
  const std::vector<TargetResult> free_rows = EvaluateTargets(free);
  const std::vector<TargetResult> avx2_rows = EvaluateTargets(avx2);
  std::vector<DispatchComparison> rows;
  for (std::size_t i = 0; i < Targets().size(); ++i) {
    DispatchComparison row;
    row.target = free_rows[i].target;
    row.free = free_rows[i].measured;
    row.avx2 = avx2_rows[i].measured;
    const std::optional<double> a = Targets()[i].own_time(free);
    const std::optional<double> b = Targets()[i].own_time(avx2);
    if (a && b && *a > 0 && *b > 0) {
      const double slower = *a / *b - 1;
      char text[32];
      std::snprintf(text, sizeof text, "%+.1f %%", 100 * slower);
      row.slower = text;
      row.within = slower <= kDispatchTolerance;
    }
    rows.push_back(row);
  }
  return rows;
}

std::string FormatDispatchComparison(const std::vector<DispatchComparison>& rows) {
  std::size_t width = 6;
  for (const DispatchComparison& r : rows) width = std::max(width, r.target.size());
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-*s  %12s  %12s  %8s  %s\n", static_cast<int>(width), "target", "free", "avx2",
                "slower", "within 5 %");
  out += line;
  int outside = 0;
  for (const DispatchComparison& r : rows) {
    if (!r.within) ++outside;
    std::snprintf(line, sizeof line, "%-*s  %12s  %12s  %8s  %s\n", static_cast<int>(width), r.target.c_str(), r.free.c_str(),
                  r.avx2.c_str(), r.slower.c_str(), r.slower == "-" ? "-" : r.within ? "yes" : "no");
    out += line;
  }
  out += outside == 0 ? std::string("no target is slower under the free dispatch than under AVX2 by more than 5 %\n")
                      : std::to_string(outside) + " target(s) slower under the free dispatch than under AVX2 by more than 5 %\n";
  return out;
}

}  // namespace halfdr
