#include "halfdr/common/csv.h"

#include "halfdr/common/format.h"

namespace halfdr {

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string CsvNumber(double value) { return FormatNumber(value); }

CsvRow::CsvRow(const std::vector<std::string>& fields) {
  for (const std::string& field : fields) Text(field);
}

CsvRow& CsvRow::Text(const std::string& field) {
  Add(CsvField(field));
  return *this;
}

CsvRow& CsvRow::Number(double value) {
  Add(CsvNumber(value));
  return *this;
}

CsvRow& CsvRow::Integer(std::int64_t value) {
  Add(std::to_string(value));
  return *this;
}

void CsvRow::Add(const std::string& field) {
  if (!empty_) text_ += ',';
  text_ += field;
  empty_ = false;
}

}  // namespace halfdr
