#pragma once

// Checks of command-line values whose messages say what was given and what is expected,
// in the words of halfdr's other errors:
//   halfdr: error: --every: 0 should be a whole number >= 1
//   halfdr: error: --noise-level: nan should be a finite number

#include <string>

#include <CLI/CLI.hpp>

namespace halfdr::cli {

// A number (or, with whole, a whole number) of at least `min`.
CLI::Validator AtLeast(double min, bool whole = false);
// A number (or, with whole, a whole number) in [min, max].
CLI::Validator InRange(double min, double max, bool whole = false);

// Adds a finite-number check to every floating-point option of the app and of all its
// subcommands, so that nan and inf stop at the command line, before any range check.
void RejectNonFiniteNumbers(CLI::App& app);

// InputError when an output directory given with `option` exists as a file; checked with the
// other options, before any input is opened.
void CheckOutputDirectory(const std::string& path, const std::string& option);

// Creates an output directory (and its parents) given with `option`; InputError when the path
// is a file or cannot be created:
//   halfdr: error: --out rig.yaml: is a file; expected a directory
void MakeOutputDirectory(const std::string& path, const std::string& option);

}  // namespace halfdr::cli
