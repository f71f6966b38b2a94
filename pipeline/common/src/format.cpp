#include "halfdr/common/format.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "halfdr/common/error.h"

namespace halfdr {

namespace {

std::string NonFinite(double value) { return std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf"; }

}  // namespace

std::string FormatNumber(double value) {
  if (!std::isfinite(value)) return NonFinite(value);
  if (value == 0) value = 0;  // -0 reads back as 0 where it matters, and looks like a bug
  char text[32];
  const std::to_chars_result end = std::to_chars(text, text + sizeof text, value);
  HALFDR_CHECK(end.ec == std::errc());
  return std::string(text, end.ptr);
}

std::string FormatNumber(double value, int significant) {
  HALFDR_CHECK(significant >= 1 && significant <= 17);
  if (!std::isfinite(value)) return NonFinite(value);
  if (value == 0) value = 0;
  char text[32];
  const std::to_chars_result end =
      std::to_chars(text, text + sizeof text, value, std::chars_format::general, significant);
  HALFDR_CHECK(end.ec == std::errc());
  return std::string(text, end.ptr);
}

std::string FormatFixed(double value, int digits) {
  HALFDR_CHECK(digits >= 0 && digits <= 17);
  if (!std::isfinite(value)) return NonFinite(value);
  char text[352];  // the longest double in fixed notation, 309 digits, with 17 decimals
  std::to_chars_result end = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, digits);
  HALFDR_CHECK(end.ec == std::errc());
  std::string out(text, end.ptr);
  if (out[0] == '-' && out.find_first_not_of("-0.") == std::string::npos) out.erase(0, 1);
  return out;
}

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;  // strtod would skip it
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

bool ParseFiniteNumber(const std::string& text, double* value) { return ParseNumber(text, value) && std::isfinite(*value); }

}  // namespace halfdr
