#include "run_summary.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>

namespace phase::cli {

void printSolverWork(std::ostream& out, const IntegrateStats& stats) {
  if (stats.jacobians + stats.linearIterations == 0) return;
  const auto steps = std::max<std::uint64_t>(stats.steps, 1);
  const std::string reduced =
      stats.reducedFactorizations > 0
          ? fmt::format(" ({} of the velocities alone)", stats.reducedFactorizations)
          : "";
  fmt::print(out,
             "  Jacobians {}, factorisations {}{}, linear-solver iterations {} ({:.3g} per step)\n",
             stats.jacobians, stats.factorizations, reduced, stats.linearIterations,
             static_cast<double>(stats.linearIterations) / static_cast<double>(steps));
}

void printContacts(std::ostream& out, const SceneRunStats& acted, const std::string& more) {
  fmt::print(out, "  contacts {} ({} held in the solve, {} projected between steps){}\n",
             acted.contacts, acted.contacts - acted.failSafeProjections, acted.failSafeProjections,
             more);
}

void printSplitSteps(std::ostream& out, const IntegrateStats& stats, double dt) {
  if (stats.splitSteps == 0) return;
  fmt::print(out,
             "  steps split where Newton failed: {} of {}, into pieces down to dt/{} = {:.3g} s\n",
             stats.splitSteps, stats.steps, 1ULL << stats.deepestSplit,
             dt / static_cast<double>(1ULL << stats.deepestSplit));
}

void printStrainLimit(std::ostream& out, const SceneRunStats& acted, std::uint64_t steps,
                      const char* where) {
  if (acted.strainSweeps == 0) return;
  fmt::print(out,
             "  strain limit{}: {} corrections, {:.3g} sweeps per step, {} steps left above "
             "tolerance\n",
             where, acted.strainCorrections,
             static_cast<double>(acted.strainSweeps) /
                 static_cast<double>(std::max<std::uint64_t>(steps, 1)),
             acted.strainUnconverged);
}

void printSelfCollision(std::ostream& out, const SceneRunStats& acted, const char* where) {
  fmt::print(out,
             "  self-collision{}: {} impulses, {} steps with impact zones, {} rounds of strain "
             "limit after it, {} steps left past the limit by it\n",
             where, acted.selfCollisionImpulses, acted.impactZoneSteps, acted.strainCollisionRounds,
             acted.stepsPastStrainLimit);
}

}  // namespace phase::cli
