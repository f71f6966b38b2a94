#pragma once

// One table of names per enum, written once beside the enum's header: it gives the enum's
// ToString, its parsing, and the lists the command line's choices and messages show.
//
//   inline constexpr std::array<EnumName<HiddenAreaMode>, 2> kHiddenAreaModeNames{{
//       {HiddenAreaMode::kPaper, "paper"}, {HiddenAreaMode::kZeroCrossing, "zero-crossing"}}};
//   NameOf(kHiddenAreaModeNames, mode)          // "paper"
//   ValueNamed(kHiddenAreaModeNames, "paper")   // HiddenAreaMode::kPaper; none for another name
//   Names(kHiddenAreaModeNames)                 // {"paper", "zero-crossing"}
//   NameChoice(kHiddenAreaModeNames)            // "paper or zero-crossing"

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace halfdr {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The value's name; "?" for a value the table does not hold.
template <typename Enum, std::size_t N>
constexpr const char* NameOf(const std::array<EnumName<Enum>, N>& names, Enum value) {
  for (const EnumName<Enum>& entry : names) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

// The value of that name; none for another text.
template <typename Enum, std::size_t N>
std::optional<Enum> ValueNamed(const std::array<EnumName<Enum>, N>& names, std::string_view text) {
  for (const EnumName<Enum>& entry : names) {
    if (text == entry.name) return entry.value;
  }
  return std::nullopt;
}

// Every name, in the table's order (the command line's choices).
template <typename Enum, std::size_t N>
std::vector<std::string> Names(const std::array<EnumName<Enum>, N>& names) {
  std::vector<std::string> all;
  for (const EnumName<Enum>& entry : names) all.emplace_back(entry.name);
  return all;
}

// "a, b or c", for messages.
inline std::string ChoiceText(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) text += (i == 0 ? "" : (i + 1 == names.size() ? " or " : ", ")) + names[i];
  return text;
}
template <typename Enum, std::size_t N>
std::string NameChoice(const std::array<EnumName<Enum>, N>& names) {
  return ChoiceText(Names(names));
}

}  // namespace halfdr
