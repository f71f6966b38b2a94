#pragma once

// The pipeline's parameters by name (docs/method.md#parameters): one table that the
// command line (--max-e-px ...), the parameters file and the JSON outputs share, with each
// parameter's accepted range. Disparities are in pixels, so that the defaults fit any rig.
//
// The parameters file (YAML):
//   params:
//     mode: zero-crossing     # or paper
//     alpha: 0.5
//     margin_px: 0
//     max_depth_m: 0          # 0: no far limit
//     max_e_px: 1.5           # paper mode
//     max_e_prime_px: 4
//     max_step_px: 1          # zero-crossing mode
//     memory: 1               # 0: the past image alone fills (background_memory.h)
//     max_age_s: 1
// Every key is optional (the default stays); an unknown key or a value out of range is an
// error naming the file, the line, the value and the range.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "halfdr/method/half_dr.h"

namespace halfdr {

struct NumericParam {
  const char* name;  // the file's key; the command-line option is --name with '-' for '_'
  const char* help;
  double min;
  double max;
  bool min_inclusive;
  bool integer;
  double (*get)(const HalfDrParams&);
  void (*set)(HalfDrParams*, double);
  const char* alias = nullptr;  // an older command-line name, e.g. "--margin"

  // "--max-e-px"
  std::string option() const;
  // "(0, 100] px of disparity", for messages and help.
  std::string range() const;
  // Empty when `value` is accepted, else "max_e_px (-1): expected a number in (0, 100]".
  std::string Problem(double value) const;
};

// Every numeric parameter, in the order the file and the JSON list them.
const std::vector<NumericParam>& NumericParams();

// Every parameter's problem (out of range), one line each.
std::vector<std::string> ParamProblems(const HalfDrParams& params);

// Reads a parameters file over `defaults`; *mode_given (when not null) says whether it set
// the mode. Throws InputError listing every problem with the file and line.
HalfDrParams LoadParams(const std::filesystem::path& path, HalfDrParams defaults, bool* mode_given = nullptr);

// Every parameter by name, the mode included, as summary.json and the eval JSON write them.
nlohmann::json ParamsToJson(const HalfDrParams& params);

}  // namespace halfdr
