#pragma once
// Lines of `phase run`'s summary that the one-process and the MPI runs share. `where` follows
// the line's name: "" on one process, " (on rank 0)" under mpirun, where rank 0 does that work.
#include <cstdint>
#include <ostream>
#include <string>

#include "phase/scene/run_scene.hpp"

namespace phase::cli {

/// "  Jacobians ..., factorisations ..., linear-solver iterations ..." of an implicit method,
/// when it did any of that work.
void printSolverWork(std::ostream& out, const IntegrateStats& stats);

/// "  contacts N (H held in the solve, P projected between steps)" and what `more` adds.
void printContacts(std::ostream& out, const SceneRunStats& acted, const std::string& more);

/// "  steps split where Newton failed: ..." (fixed steps taken in halves), when any was.
void printSplitSteps(std::ostream& out, const IntegrateStats& stats, double dt);

/// "  strain limit: ..." (corrections, sweeps per step, steps left above tolerance), when the
/// limiter swept at all.
void printStrainLimit(std::ostream& out, const SceneRunStats& acted, std::uint64_t steps,
                      const char* where);

/// "  self-collision: ..." (impulses, impact-zone steps, rounds of strain limit after it).
void printSelfCollision(std::ostream& out, const SceneRunStats& acted, const char* where);

}  // namespace phase::cli
