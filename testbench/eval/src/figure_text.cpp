#include "halfdr/eval/figure_text.h"

#include "halfdr/common/csv.h"

#include <cmath>
#include <cstdio>

#include "halfdr/common/format.h"
#include "halfdr/eval/metrics.h"

namespace halfdr {

namespace {

// A double's +infinity is a PSNR without error.
FigureValue FromDouble(double value) { return {value, std::isinf(value) && value > 0}; }

}  // namespace

bool FigureValue::defined() const { return std::isfinite(value); }

FigureValue LookUpFigure(const nlohmann::json& figures, const std::string& path) {
  FigureValue out{NAN, false};
  const nlohmann::json* node = &figures;
  for (std::size_t begin = 0, end = 0; end != std::string::npos; begin = end + 1) {
    end = path.find('.', begin);
    const std::string key = path.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (!node->is_object() || !node->contains(key)) return out;
    node = &(*node)[key];
  }
  if (node->is_number()) {
    out.value = node->get<double>();
  } else if (node->is_null() && figures.contains("absent") && figures["absent"].is_object()) {
    const auto why = figures["absent"].find(path);
    out.exact = why != figures["absent"].end() && why->is_string() && why->get<std::string>() == kExact;
  }
  return out;
}

std::string TableText(const FigureValue& figure, int digits) {
  if (figure.exact) return "exact";
  return figure.defined() ? FormatFixed(figure.value, digits) : "n/a";
}

std::string TableText(double value, int digits) { return TableText(FromDouble(value), digits); }

std::string CsvText(const FigureValue& figure) {
  if (figure.exact) return "inf";
  if (!figure.defined()) return "n/a";
  return CsvNumber(figure.value);
}

std::string CsvText(double value) { return CsvText(FromDouble(value)); }

}  // namespace halfdr
