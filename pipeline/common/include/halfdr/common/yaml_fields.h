#pragma once

// Reading halfdr's YAML files (rigs, orbits, scenes) field by field, so that every problem
// names the file, the line, the field, the value and what was expected, all problems of a
// file are reported together, and unknown keys (typos) are errors rather than silently
// ignored:
//   rig.yaml:12: camera "left": width (-13) should be positive
//   rig.yaml:9: camera "left": unknown key "fxx"; expected one of: width, height, ...

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "halfdr/common/error.h"

namespace halfdr::yaml {

// Parses a YAML file. A missing file or a syntax error throws InputError naming the file
// and, for syntax errors, the line and column.
YAML::Node LoadFile(const std::filesystem::path& path);

// "file:line" of a node (1-based line), or just the file for nodes without a position.
std::string Where(const std::string& file, const YAML::Node& node);

// A YAML mapping read key by key. Problems go to the shared ProblemList; readers return a
// default value after a problem so that parsing goes on and finds the rest.
class MapReader {
 public:
  // context prefixes messages (e.g. `camera "left"`); it may be empty.
  MapReader(YAML::Node node, std::string file, std::string context, ProblemList* problems);

  bool valid() const { return valid_; }
  // Whether the key is present; asking makes it a known key for RejectUnknownKeys.
  bool Has(const std::string& key) const;
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  const std::string& context() const { return context_; }
  ProblemList* problems() const { return problems_; }

  // The raw child node (marked as read); an undefined node when absent.
  YAML::Node Child(const std::string& key);
  // A nested mapping; invalid (and a problem) when absent and required, or not a map.
  MapReader Map(const std::string& key, const std::string& child_context, bool required = true);

  double Number(const std::string& key);
  double Number(const std::string& key, double fallback);
  // A whole number in [min, max].
  int Integer(const std::string& key, int min, int max);
  int Integer(const std::string& key, int fallback, int min, int max);
  // A random seed: any whole number that fits 64 bits unsigned.
  std::uint64_t Seed(const std::string& key, std::uint64_t fallback);
  bool Boolean(const std::string& key, bool fallback);
  std::string String(const std::string& key);
  std::string String(const std::string& key, const std::string& fallback);
  // A sequence of numbers; expected_size 0 accepts any length.
  std::vector<double> Numbers(const std::string& key, std::size_t expected_size = 0);
  std::optional<std::vector<double>> OptionalNumbers(const std::string& key,
                                                     std::size_t expected_size = 0);
  std::vector<std::string> Strings(const std::string& key);

  // Adds a problem located at the key's value (or at the map when the key is absent).
  void Problem(const std::string& key, const std::string& message);
  // Adds a problem located at the map itself.
  void Problem(const std::string& message);

  // Adds one problem per key that no reader asked for, listing the keys that were.
  // Keys in also_known are accepted without being read.
  void RejectUnknownKeys(const std::vector<std::string>& also_known = {});

 private:
  std::string Prefix(const YAML::Node& at) const;
  std::optional<double> ParseNumber(const std::string& key, const YAML::Node& value);

  YAML::Node node_;
  std::string file_;
  std::string context_;
  ProblemList* problems_;
  bool valid_ = true;
  mutable std::set<std::string> read_keys_;
};

// Numbers as a flow sequence, each in its shortest form (FormatNumber).
void EmitNumbers(YAML::Emitter& out, const std::vector<double>& values);

// Scalar text of a node for messages ("abc", or <map>/<sequence>).
std::string Describe(const YAML::Node& node);

}  // namespace halfdr::yaml
