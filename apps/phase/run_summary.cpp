#include "run_summary.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>

namespace phase::cli {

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
