#pragma once
// phase.ParticleSystem: phase::ParticleSystem with the colliders of a scene beside it (they act
// between steps, so phase.integrate needs to find them: ode_system.cpp looks for this class).
#include "phase/particles/collider.hpp"
#include "phase/particles/particle_system.hpp"

namespace phase::python {

class PythonParticles final : public ParticleSystem {
 public:
  Colliders colliders;
};

}  // namespace phase::python
