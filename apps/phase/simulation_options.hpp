#pragma once
// The options every simulating subcommand (run, compare, render, view) shares, bound to a
// SimulationSettings, and the record of which ones the user gave: a given option overrides the
// scene file's own value.
#include <CLI/CLI.hpp>
#include <utility>
#include <vector>

#include "settings.hpp"

namespace phase::cli {

class SimulationOptions {
 public:
  /// Adds system, --integrator, --dt, --rtol, --atol, --duration, --fps and --set to `command`.
  SimulationOptions(CLI::App& command, SimulationSettings& settings);

  /// Adds --out (the output folder).
  void addOutput(CLI::App& command);

  /// After parsing: records in settings.given which options were on the command line.
  void collect();

 private:
  void track(const char* key, CLI::Option* option);
  SimulationSettings& settings_;
  std::vector<std::pair<const char*, CLI::Option*>> options_;
};

}  // namespace phase::cli
