#pragma once

// How a figure of the evaluation's JSON is read back and written in a table. In the JSON
// a figure without a value is null with its reason beside it (metrics.h, Scores::ToJson);
// tables for people write such a PSNR without any error "exact" and every other one
// "n/a"; CSV files write "inf" and "n/a" (both read as numbers by spreadsheet and data
// tools). docs/commands.md, "Undefined figures".

#include <string>

#include <nlohmann/json.hpp>

namespace halfdr {

struct FigureValue {
  double value = 0;     // NaN when the figure has none
  bool exact = false;   // a PSNR without error: null with the reason kExact
  bool defined() const;
};

// The figure at a dotted path ("psnr_db.past_only") of a figures object, and whether its
// reason under "absent" says exact. A missing figure is undefined.
FigureValue LookUpFigure(const nlohmann::json& figures, const std::string& path);

// For tables: the value with `digits` decimals, "exact" or "n/a".
std::string TableText(const FigureValue& figure, int digits);
std::string TableText(double value, int digits);
// For CSV: the value as CsvNumber writes it (halfdr/common/csv.h), "inf" (an exact figure) or "n/a".
std::string CsvText(const FigureValue& figure);
std::string CsvText(double value);

}  // namespace halfdr
