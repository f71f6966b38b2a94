#include "cli_checks.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>

#include "halfdr/common/error.h"
#include "halfdr/common/format.h"

namespace halfdr::cli {

namespace {

// An option's value checked by `accepts`; a value that is not a number passes here, and
// CLI11's conversion reports it.
CLI::Validator Check(std::function<bool(double)> accepts, const std::string& expected) {
  return CLI::Validator(
      [accepts, expected](std::string& text) -> std::string {
        double value = 0;
        if (!ParseNumber(text, &value)) return {};
        return accepts(value) ? std::string() : text + " should be " + expected;
      },
      "", "");
}

}  // namespace

CLI::Validator AtLeast(double min, bool whole) {
  return Check([min](double v) { return v >= min; },
               std::string(whole ? "a whole number" : "a number") + " >= " + FormatNumber(min));
}

CLI::Validator InRange(double min, double max, bool whole) {
  return Check([min, max](double v) { return v >= min && v <= max; },
               std::string(whole ? "a whole number" : "a number") + " in [" + FormatNumber(min) + ", " +
                   FormatNumber(max) + "]");
}

void RejectNonFiniteNumbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_name().rfind("FLOAT", 0) == 0) {
      option->check(Check([](double v) { return std::isfinite(v); }, "a finite number"));
    }
  }
  for (CLI::App* command : app.get_subcommands({})) RejectNonFiniteNumbers(*command);
}

void CheckOutputDirectory(const std::string& path, const std::string& option) {
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_directory(path, error)) {
    throw InputError(option + " " + path + ": is a file; expected a directory");
  }
}

void MakeOutputDirectory(const std::string& path, const std::string& option) {
  CheckOutputDirectory(path, option);
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw InputError(option + " " + path + ": cannot create the directory: " + error.message());
}

}  // namespace halfdr::cli
