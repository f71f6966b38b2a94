#pragma once

// Numbers as text, the same way in every message and every file halfdr writes, and read
// back from a field of a file or an option.

#include <string>

namespace halfdr {

// The shortest text that reads back as the same double: "570.3", "-13", "0.1", "1e-07";
// -0 is written "0", and non-finite values "nan", "inf" and "-inf".
std::string FormatNumber(double value);
// At most `significant` significant digits, for values a unit conversion made (a limit in
// radians shown in degrees): FormatNumber(119.99999999999999, 7) is "120".
std::string FormatNumber(double value, int significant);

// `digits` digits after the point: FormatFixed(2.345, 1) is "2.3"; a value that rounds to
// zero is written without a sign ("0.0", never "-0.0").
std::string FormatFixed(double value, int digits);

// True when the whole of `text` is one number (strtod's syntax, "nan" and "inf" included),
// stored in `value`; false for "", "1.5x" or " 2".
bool ParseNumber(const std::string& text, double* value);
// ParseNumber, and the number is finite: what a field of a data file must hold.
bool ParseFiniteNumber(const std::string& text, double* value);

}  // namespace halfdr
