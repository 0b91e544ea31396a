#pragma once
// `phase compare --plots DIR`: PNG plots drawn by gnuplot from data files written beside them:
// energy.png (total energy against time, one curve per integrator) and convergence.png (error
// at the end against step size, log-log, with slopes 1, 2 and 4 for reference).
#include <filesystem>
#include <ostream>
#include <string>

#include "settings.hpp"

namespace phase::cli {

class ComparePlots {
 public:
  /// Does nothing when `folder` is empty. Otherwise checks that gnuplot is on PATH (UsageError
  /// if not), before the comparison does any work.
  ComparePlots(const SimulationSettings& settings, std::string folder);

  /// Runs the integrators again for the plots' data, writes the data, scripts and PNGs, and
  /// names them on `out`. Throws RunFailure when gnuplot fails.
  void write(std::ostream& out) const;

 private:
  const SimulationSettings& settings_;
  std::filesystem::path folder_;
};

}  // namespace phase::cli
