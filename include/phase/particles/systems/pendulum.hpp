#pragma once
/// \file
/// A pendulum: one particle on a stiff spring to a fixed pivot at the origin, under gravity.
/// For small angles its period is 2 pi sqrt(L/g).

#include <memory>

#include "phase/particles/particle_system.hpp"

namespace phase {

struct PendulumOptions {
  double mass = 1;         ///< kg
  double stiffness = 1e4;  ///< N/m of the spring to the pivot
  double damping = 0;      ///< N s/m along the spring
  double drag = 0;         ///< kg/s, viscous drag
  double length = 1;       ///< m, rest length of the spring
  double angle = 10;       ///< degrees from the downward vertical at the start
};

/// Adds the bob and its spring to the pivot to `system`; returns the bob's index. The bob
/// starts at rest at distance `length` from the pivot. `drag` is not used here (drag acts on
/// the whole system). Throws std::invalid_argument for values out of range.
std::size_t addPendulum(ParticleSystem& system, const PendulumOptions& options,
                        const Vec3& pivot = Vec3::Zero());

/// A pendulum as a system of its own: addPendulum, gravity and the options' drag.
std::unique_ptr<ParticleSystem> makePendulum(const PendulumOptions& options = {});

}  // namespace phase
