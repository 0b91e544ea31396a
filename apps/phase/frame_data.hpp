#pragma once
// One frame of a system as the export formats see it: points with velocity, mass and pinned,
// springs as lines, triangles as faces (none yet: no built-in system has a cloth).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "phase/particles/physical_system.hpp"

namespace phase::cli {

struct FrameData {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<double, 3>> velocities;
  std::vector<double> masses;        ///< empty when the system has no masses
  std::vector<std::uint8_t> pinned;  ///< empty when the system has no masses
  std::vector<std::array<std::uint32_t, 2>> lines;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// The frame of `system` at (t, X). A ParticleSystem gives its particles and its Springs; any
/// other system gives a point per three coordinates, its velocity read from f(X, t).
FrameData frameData(const PhysicalSystem& system, double t, std::span<const double> X);

}  // namespace phase::cli
