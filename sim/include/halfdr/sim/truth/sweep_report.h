#pragma once

// The report of one or more sweeps' results (`halfdr report`; docs/commands.md): a page of
// tables and plots against each axis of the grid, and its CSV files.

#include <filesystem>
#include <string>
#include <vector>

#include "halfdr/sim/truth/sweep_results.h"

namespace halfdr::sim {

// Writes into dir (made when absent): index.html, with a table of means per axis, plots
// against each axis with more than one value and the table of every run; results.csv
// (every run) and by_<axis>.csv (the means per value). `files` are the results files the
// page says the runs come from. Throws InputError when dir cannot be made or written.
void WriteSweepReport(const std::vector<Result>& results, const std::vector<std::string>& files,
                      const std::filesystem::path& dir);

}  // namespace halfdr::sim
