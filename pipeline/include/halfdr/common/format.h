#pragma once

// Numbers as text, the same way in every message and every file halfdr writes.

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

}  // namespace halfdr
