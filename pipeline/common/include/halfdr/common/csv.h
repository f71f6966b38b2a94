#pragma once

// CSV, as every file halfdr writes it (a dataset's frames.csv, eval's per_frame.csv, a sweep
// report's results.csv and by_*.csv; docs/formats.md): fields joined by commas, one line
// each row, a field quoted with its quotes doubled when it holds a comma, a quote or a line
// break (RFC 4180), and one number policy: the shortest text that reads back to the same
// double (FormatNumber), so that no figure or joint angle loses a bit on its way out.

#include <cstdint>
#include <string>
#include <vector>

namespace halfdr {

// A field: the text as it is, or quoted when it holds a comma, quote or line break.
std::string CsvField(const std::string& text);

// A number as a field: the shortest text that reads back to the same double ("nan", "inf"
// and "-inf" for those; FormatNumber).
std::string CsvNumber(double value);

// One row, built field by field; Line() is its text with the line break.
class CsvRow {
 public:
  CsvRow() = default;
  // A header (or any row of text fields).
  explicit CsvRow(const std::vector<std::string>& fields);

  CsvRow& Text(const std::string& field);
  CsvRow& Number(double value);
  CsvRow& Integer(std::int64_t value);

  std::string Line() const { return text_ + "\n"; }

 private:
  void Add(const std::string& field);

  std::string text_;
  bool empty_ = true;
};

}  // namespace halfdr
