#pragma once

// The results of one or more sweeps (sweep.h's output lines, e.g. one file per shard), read
// back and averaged along the axes of the grid: what `halfdr report` shows as tables, CSV
// files and plots.

#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "halfdr/common/error.h"
#include "halfdr/eval/figure_text.h"
#include "halfdr/sim/truth/sweep.h"

namespace halfdr::sim {

// An axis of a sweep grid: a key of the result lines.
struct Axis {
  const char* key;
  bool numeric;  // its values sort by value; the others keep the order they first appear in
  bool line;     // a quantity that plots as a line with x to scale (the others as points)
};
// The axes in the grid's nesting order. A seed is numeric but a name, not a quantity.
inline constexpr Axis kAxes[] = {{"scene", false, false}, {"sensor", false, false}, {"noise_level", true, true},
                                 {"mode", false, false}, {"seed", true, false}};
inline constexpr std::size_t kNumAxes = std::size(kAxes);

// A figure the report averages: a column name and where it is in a line's "figures".
struct Figure {
  std::string column;              // in the CSV files
  std::string label;               // in the tables and plots
  std::vector<std::string> path;   // the keys down to it
};

// The figures every report shows: precision, recall, class-c detection and the cover
// PSNRs of the pipeline and its baselines.
std::vector<Figure> FixedFigures();

// Appends to *out the paths of the numeric (or null) leaves under j, each prefixed by *path
// (which is left as it was).
void Leaves(const nlohmann::json& j, std::vector<std::string>* path, std::vector<std::vector<std::string>>* out);

// The value at path; NaN when absent, null (undefined, e.g. PSNR of an exact cover) or not
// a number.
double At(const nlohmann::json& j, const std::vector<std::string>& path);
// The figure at a path with its undefined kind (figure_text.h): "exact" or "n/a".
FigureValue FigureOf(const nlohmann::json& figures, const std::vector<std::string>& path);

// One run as a result line says it.
struct Result {
  std::string where;  // file:line
  std::string run;
  std::array<std::string, kNumAxes> axis;  // the value as text
  std::array<double, kNumAxes> axis_number{};  // the value, for the numeric axes
  std::string frames;  // empty when the line does not say
  std::string every;   // as JSON text; empty when the line does not say
  nlohmann::json figures;
};

// Appends the result lines of one sweep output to *results, and what is wrong with its
// lines to *problems. A last line without its newline that is not valid JSON is a run still
// being written (or interrupted): skipped, and `notify` is told so.
void ReadResults(const std::string& file, std::vector<Result>* results, ProblemList* problems, const Notify& notify);

// Every run of the results files, in their order. Throws InputError listing every problem:
// a file that cannot be read or is given twice, a line that is not a result, a run given
// twice (which would count twice in the means), no runs at all.
std::vector<Result> ReadAllResults(const std::vector<std::string>& files, const Notify& notify);

// The figures of a report: the fixed ones, then every number under "changed" in any run, in
// the order they first appear.
std::vector<Figure> ReportFigures(const std::vector<Result>& results);

// The distinct values of axis a: by value on a numeric axis (kAxes), else in the order
// they first appear.
std::vector<std::string> AxisValues(const std::vector<Result>& results, std::size_t a);

// A figure averaged over some runs.
struct Mean {
  int runs = 0;     // runs with this value
  int defined = 0;  // of them, runs where the figure is defined
  int exact = 0;    // of them, runs where it is a PSNR without error (null, reason kExact)
  double sum = 0;
  // The mean over the runs where the figure is defined; NaN when it is defined in none.
  double value() const { return defined > 0 ? sum / defined : NAN; }
  // The mean as tables show it (figure_text.h): "exact" when every run was exact.
  FigureValue figure() const { return {value(), defined == 0 && exact > 0 && exact == runs}; }
};

// The mean of figure f over the runs whose axis a has `value` (and axis b `group`, when
// given). A run where f is undefined (null, absent, not a number) counts in runs only.
Mean MeanOf(const std::vector<Result>& results, const Figure& f, std::size_t a, const std::string& value,
            std::optional<std::size_t> b = std::nullopt, const std::string& group = "");


// results.csv: a header, then one row per run: its id, axes, frames, every and figures.
std::string ResultsCsv(const std::vector<Result>& results, const std::vector<Figure>& figures);

// The figures of a sweep's runs pooled (every frame's pixels added up), as the gates read an
// evaluation: {"pool": group, "scene": group, "sensor": sensor, "runs": n, "modes": {mode:
// {"precision", "recall", "class_c_detection" and their pixel counts}}}. The lines must
// all be of one sensor and mode. Throws InputError naming a line that lacks a count.
nlohmann::json PooledEval(const std::vector<const Result*>& lines, const std::string& group, const std::string& sensor,
                          const std::string& mode);

}  // namespace halfdr::sim
