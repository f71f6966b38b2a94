#include "halfdr/common/yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "halfdr/common/files.h"
#include "halfdr/common/limits.h"


namespace halfdr::yaml {

namespace {

// A key given twice in one mapping: yaml-cpp keeps both and a lookup finds the first, so
// the second would be ignored silently.
//
// An alias (*name) is the very node its anchor (&name) marks, so the document is a graph:
// an alias inside the mapping or sequence it names makes a cycle, on which a walk never
// ends, and aliases of aliases can repeat a node exponentially often. So each mapping and
// sequence is looked at once, known by where it starts in the file (an alias has its
// anchor's position), and one that contains itself is an error. `path` holds the
// positions of the collections the walk is inside.
void FindDuplicateKeys(const std::string& file, const YAML::Node& node, std::set<int>* seen_nodes,
                       std::vector<int>* path, ProblemList* problems) {
  if (!node.IsSequence() && !node.IsMap()) return;
  const int position = node.Mark().pos;
  if (std::find(path->begin(), path->end(), position) != path->end()) {
    problems->Add(Where(file, node) + ": this " + (node.IsMap() ? "mapping" : "sequence") +
                  " contains an alias of itself (a cycle); an alias may only repeat a node outside it");
    return;
  }
  if (!seen_nodes->insert(position).second) return;
  path->push_back(position);
  if (node.IsSequence()) {
    for (const YAML::Node& item : node) FindDuplicateKeys(file, item, seen_nodes, path, problems);
  } else {
    std::map<std::string, YAML::Node> seen;
    for (const auto& entry : node) {
      if (entry.first.IsScalar()) {
        const auto [first, inserted] = seen.emplace(entry.first.Scalar(), entry.first);
        if (!inserted) {
          problems->Add(Where(file, entry.first) + ": duplicate key \"" + entry.first.Scalar() + "\" (first at line " +
                        std::to_string(first->second.Mark().line + 1) + "); a key may appear once in a mapping");
        }
      }
      FindDuplicateKeys(file, entry.second, seen_nodes, path, problems);
    }
  }
  path->pop_back();
}

// Where the text stops being UTF-8 (a byte that starts no character, a character cut
// short, an overlong form, a surrogate, beyond U+10FFFF), or npos. yaml-cpp reads such
// bytes as they are and writes them as U+FFFD, so a name read and written back would
// change.
std::size_t FirstNonUtf8(const std::string& text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    if (lead < 0x80) {
      length = 1;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
    }
    if (length == 0 || i + length > text.size()) return i;
    for (std::size_t k = 1; k < length; ++k) {
      if ((byte(i + k) & 0xC0) != 0x80) return i;
    }
    if (length > 2) {
      const unsigned char second = byte(i + 1);
      if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second > 0x9F) || (lead == 0xF0 && second < 0x90) ||
          (lead == 0xF4 && second > 0x8F)) {
        return i;
      }
    }
    i += length;
  }
  return std::string::npos;
}

// Where the text holds a control character YAML does not allow (C0 other than tab, line
// feed and carriage return, or DEL), or npos. yaml-cpp reads a NUL into a name and writes it
// back as bytes that are not UTF-8 (found by fuzz_dataset).
std::size_t FirstControlCharacter(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) return i;
  }
  return std::string::npos;
}

}  // namespace

YAML::Node LoadFile(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path);
  const std::size_t not_utf8 = FirstNonUtf8(text);
  const std::size_t control = FirstControlCharacter(text);
  if (const std::size_t bad = std::min(not_utf8, control); bad != std::string::npos) {
    const std::size_t line_start = text.rfind('\n', bad);
    const std::size_t column = bad - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
    const auto line = std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n') + 1;
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(text[bad]));
    throw InputError(path.string() + ":" + std::to_string(line) + ":" + std::to_string(column) +
                     (bad == control ? std::string(": a control character (byte ") + byte +
                                           "); YAML allows only tab, line feed and carriage return"
                                     : std::string(": not UTF-8 text (byte ") + byte + "); expected a YAML file in UTF-8"));
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path.string() + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw InputError(path.string() + ": the file is empty; expected a YAML mapping");
  }
  ProblemList problems;
  std::set<int> seen_nodes;
  std::vector<int> inside;
  FindDuplicateKeys(path.string(), root, &seen_nodes, &inside, &problems);
  problems.ThrowIfAny();
  return root;
}

std::string Where(const std::string& file, const YAML::Node& node) {
  if (!node.IsDefined() || node.Mark().is_null()) return file;
  return file + ":" + std::to_string(node.Mark().line + 1);
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "<missing>";
  if (node.IsNull()) return "<empty>";
  if (node.IsMap()) return "<a mapping>";
  if (node.IsSequence()) return "<a sequence>";
  return "\"" + node.Scalar() + "\"";
}

MapReader::MapReader(YAML::Node node, std::string file, std::string context,
                     ProblemList* problems)
    : node_(std::move(node)),
      file_(std::move(file)),
      context_(std::move(context)),
      problems_(problems) {
  HALFDR_CHECK(problems_ != nullptr);
  if (!node_.IsMap()) {
    valid_ = false;
    problems_->Add(Prefix(node_) + "expected a mapping of keys to values, found " +
                   Describe(node_));
  }
}

std::string MapReader::Prefix(const YAML::Node& at) const {
  std::string prefix = Where(file_, at.IsDefined() ? at : node_) + ": ";
  if (!context_.empty()) prefix += context_ + ": ";
  return prefix;
}

bool MapReader::Has(const std::string& key) const {
  read_keys_.insert(key);
  const YAML::Node& const_node = node_;
  return valid_ && const_node[key].IsDefined();
}

YAML::Node MapReader::Child(const std::string& key) {
  read_keys_.insert(key);
  if (!valid_) return YAML::Node(YAML::NodeType::Undefined);
  // A const lookup does not insert the key into the map.
  const YAML::Node& const_node = node_;
  return const_node[key];
}

void MapReader::Problem(const std::string& key, const std::string& message) {
  const YAML::Node at = Child(key);
  problems_->Add(Prefix(at) + message);
}

void MapReader::Problem(const std::string& message) { problems_->Add(Prefix(node_) + message); }

MapReader MapReader::Map(const std::string& key, const std::string& child_context,
                         bool required) {
  const YAML::Node child = Child(key);
  const std::string context =
      context_.empty() ? child_context : (child_context.empty() ? context_ : child_context);
  if (!child.IsDefined()) {
    ProblemList ignored;
    MapReader absent(YAML::Node(YAML::NodeType::Map), file_, context,
                     required ? problems_ : &ignored);
    absent.valid_ = false;
    if (required && valid_) Problem("missing \"" + key + "\" (a mapping)");
    return absent;
  }
  return MapReader(child, file_, context, problems_);
}

std::optional<double> MapReader::ParseNumber(const std::string& key, const YAML::Node& value) {
  if (value.IsScalar()) {
    try {
      const double number = value.as<double>();
      if (std::isfinite(number)) return number;
    } catch (const YAML::Exception&) {
    }
  }
  problems_->Add(Prefix(value) + key + " (" + Describe(value) + ") should be a finite number");
  return std::nullopt;
}

double MapReader::Number(const std::string& key) {
  const YAML::Node value = Child(key);
  if (!valid_) return 0.0;
  if (!value.IsDefined()) {
    Problem("missing \"" + key + "\" (a number)");
    return 0.0;
  }
  return ParseNumber(key, value).value_or(0.0);
}

double MapReader::Number(const std::string& key, double fallback) {
  if (!Has(key)) {
    read_keys_.insert(key);
    return fallback;
  }
  return ParseNumber(key, Child(key)).value_or(fallback);
}

int MapReader::Integer(const std::string& key, int min, int max) {
  const YAML::Node value = Child(key);
  if (!valid_) return min;
  if (!value.IsDefined()) {
    Problem("missing \"" + key + "\" (an integer)");
    return min;
  }
  if (value.IsScalar()) {
    try {
      const long long number = value.as<long long>();
      if (number >= min && number <= max) return static_cast<int>(number);
    } catch (const YAML::Exception&) {
    }
  }
  problems_->Add(Prefix(value) + key + " (" + Describe(value) + ") should be a whole number in [" +
                 std::to_string(min) + ", " + std::to_string(max) + "]");
  return min;
}

int MapReader::Integer(const std::string& key, int fallback, int min, int max) {
  if (!Has(key)) {
    read_keys_.insert(key);
    return fallback;
  }
  return Integer(key, min, max);
}

std::uint64_t MapReader::Seed(const std::string& key, std::uint64_t fallback) {
  if (!Has(key)) return fallback;
  const YAML::Node value = Child(key);
  if (value.IsScalar() && !value.Scalar().empty() && value.Scalar()[0] != '-') {
    try {
      return value.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
    }
  }
  problems_->Add(Prefix(value) + key + " (" + Describe(value) + ") should be a whole number in [0, " +
                 std::to_string(std::numeric_limits<std::uint64_t>::max()) + "]");
  return fallback;
}

bool MapReader::Boolean(const std::string& key, bool fallback) {
  const YAML::Node value = Child(key);
  if (!valid_ || !value.IsDefined()) return fallback;
  if (value.IsScalar()) {
    try {
      return value.as<bool>();
    } catch (const YAML::Exception&) {
    }
  }
  problems_->Add(Prefix(value) + key + " (" + Describe(value) + ") should be true or false");
  return fallback;
}

std::string MapReader::String(const std::string& key) {
  const YAML::Node value = Child(key);
  if (!valid_) return {};
  if (!value.IsDefined()) {
    Problem("missing \"" + key + "\" (a string)");
    return {};
  }
  if (!value.IsScalar()) {
    problems_->Add(Prefix(value) + key + " (" + Describe(value) + ") should be a string");
    return {};
  }
  return value.Scalar();
}

std::string MapReader::String(const std::string& key, const std::string& fallback) {
  if (!Has(key)) {
    read_keys_.insert(key);
    return fallback;
  }
  return String(key);
}

std::optional<std::vector<double>> MapReader::OptionalNumbers(const std::string& key,
                                                              std::size_t expected_size) {
  const YAML::Node value = Child(key);
  if (!valid_ || !value.IsDefined()) return std::nullopt;
  const std::string expected =
      expected_size == 0 ? "a sequence of numbers"
                         : "a sequence of " + std::to_string(expected_size) + " numbers";
  if (!value.IsSequence()) {
    problems_->Add(Prefix(value) + key + " (" + Describe(value) + ") should be " + expected);
    return std::vector<double>(expected_size, 0.0);
  }
  if (expected_size != 0 && value.size() != expected_size) {
    problems_->Add(Prefix(value) + key + " has " + std::to_string(value.size()) +
                   " values; expected " + std::to_string(expected_size));
    return std::vector<double>(expected_size, 0.0);
  }
  std::vector<double> numbers;
  for (std::size_t i = 0; i < value.size(); ++i) {
    numbers.push_back(
        ParseNumber(key + "[" + std::to_string(i) + "]", value[i]).value_or(0.0));
  }
  return numbers;
}

std::vector<double> MapReader::Numbers(const std::string& key, std::size_t expected_size) {
  if (valid_ && !Has(key)) {
    Problem("missing \"" + key + "\" (" +
            (expected_size == 0 ? std::string("a sequence of numbers")
                                : "a sequence of " + std::to_string(expected_size) + " numbers") +
            ")");
    return std::vector<double>(expected_size, 0.0);
  }
  return OptionalNumbers(key, expected_size).value_or(std::vector<double>(expected_size, 0.0));
}

std::vector<std::string> MapReader::Strings(const std::string& key) {
  const YAML::Node value = Child(key);
  if (!valid_) return {};
  if (!value.IsDefined()) {
    Problem("missing \"" + key + "\" (a sequence of strings)");
    return {};
  }
  if (!value.IsSequence()) {
    problems_->Add(Prefix(value) + key + " (" + Describe(value) +
                   ") should be a sequence of strings");
    return {};
  }
  std::vector<std::string> strings;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].IsScalar()) {
      problems_->Add(Prefix(value[i]) + key + "[" + std::to_string(i) + "] (" +
                     Describe(value[i]) + ") should be a string");
      continue;
    }
    strings.push_back(value[i].Scalar());
  }
  return strings;
}

void MapReader::RejectUnknownKeys(const std::vector<std::string>& also_known) {
  if (!valid_) return;
  std::set<std::string> known = read_keys_;
  known.insert(also_known.begin(), also_known.end());
  std::string expected;
  for (const std::string& key : known) expected += (expected.empty() ? "" : ", ") + key;
  for (const auto& entry : node_) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : "<non-scalar key>";
    if (known.count(key) != 0) continue;
    problems_->Add(Where(file_, entry.first) + ": " + (context_.empty() ? "" : context_ + ": ") +
                   "unknown key \"" + key + "\"; expected one of: " + expected);
  }
}

void EmitNumbers(YAML::Emitter& out, const std::vector<double>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double value : values) out << FormatNumber(value);
  out << YAML::EndSeq;
}

}  // namespace halfdr::yaml
