#pragma once
/// \file
/// The String demo: a chain of masses joined by damped springs, the top end pinned, under
/// gravity and viscous drag.

#include <memory>

#include "phase/particles/particle_system.hpp"

namespace phase {

struct StringOptions {
  int particles = 10;      ///< masses in the chain, the pinned top one included (>= 2)
  double mass = 0.1;       ///< kg per particle
  double stiffness = 500;  ///< N/m per spring
  double damping = 0.05;   ///< N s/m per spring, along the spring
  double drag = 0.01;      ///< kg/s, viscous drag on every particle
  double length = 2;       ///< m, total rest length of the chain
  double angle = 90;       ///< degrees from the downward vertical at the start (90: horizontal)
};

/// Adds the chain's particles and springs (one Springs force) to `system` and returns the index
/// of its top particle, placed at `origin` and pinned when `pinTop`. The chain starts straight,
/// at rest length, at `angle` from the downward vertical, and at rest. `drag` is not used here
/// (drag acts on the whole system). Throws std::invalid_argument for values out of range.
std::size_t addString(ParticleSystem& system, const StringOptions& options,
                      const Vec3& origin = Vec3::Zero(), bool pinTop = true);

/// The String demo as a system of its own: addString, gravity and the options' drag.
std::unique_ptr<ParticleSystem> makeString(const StringOptions& options = {});

}  // namespace phase
