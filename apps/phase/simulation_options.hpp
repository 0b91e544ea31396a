#pragma once
// The options every simulating subcommand (run, compare, render, view) shares, bound to a
// SimulationSettings: each given option sets its field of the overrides, so it wins over the
// scene file's own value, and an option not given leaves the scene's.
#include <CLI/CLI.hpp>

#include "settings.hpp"

namespace phase::cli {

class SimulationOptions {
 public:
  /// Adds system, --integrator, --dt, --rtol, --atol, --duration, --fps, --threads, --option
  /// and --set to
  /// `command`.
  SimulationOptions(CLI::App& command, SimulationSettings& settings);

  /// Adds --out (the output folder).
  void addOutput(CLI::App& command);

 private:
  SimulationSettings& settings_;
};

}  // namespace phase::cli
