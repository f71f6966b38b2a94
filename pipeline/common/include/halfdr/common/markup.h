#pragma once

// Text inside HTML, SVG and XML that halfdr writes (reports, charts, JUnit files).

#include <string>

namespace halfdr {

// The text with & < > " escaped.
std::string EscapeMarkup(const std::string& text);

}  // namespace halfdr
