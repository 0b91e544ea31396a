#pragma once
// The subcommands of `phase`. Each returns the process exit code and throws UsageError or
// RunFailure for the caller to report.
#include <ostream>
#include <string>
#include <vector>

#include "progress.hpp"
#include "settings.hpp"

namespace phase::cli {

/// The output folder when neither --out nor the scene names one.
inline constexpr const char* kDefaultOutput = "out";

/// `formats`: --format values (csv, vtk, obj); see frame_export.hpp.
/// `progress`: where the progress line and step-count warning go (progress.hpp); none by default.
int runCommand(const SimulationSettings& settings, std::ostream& out,
               const std::vector<std::string>& formats = {}, const ProgressOptions& progress = {});
/// `phase run` started by mpirun (run_distributed.cpp; only built with MPI): the scene split
/// among the ranks, states.csv and energy.csv gathered on rank 0, vtk as per-rank pieces.
int runDistributedCommand(const SimulationSettings& settings, std::ostream& out,
                          const std::vector<std::string>& formats);
/// `plotsDir`: --plots; empty for none (see compare_plots.hpp).
int compareCommand(const SimulationSettings& settings, std::ostream& out,
                   const std::string& plotsDir = "", const ProgressOptions& progress = {});
int systemsCommand(std::ostream& out);

/// The whole command line: parses argv, runs the subcommand, reports errors on `err` as one
/// line, and returns the exit code (0 ok, 1 failed run, 2 bad input).
int runCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace phase::cli
