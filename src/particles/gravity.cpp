#include "phase/particles/forces/gravity.hpp"

namespace phase {

void Gravity::accumulate(const ParticleState& state, double, ForceAccumulator& forces) const {
  for (std::size_t i = 0; i < state.size(); ++i)
    forces.add(i, state.mass(i) * g_);
}

void Gravity::addJacobian(const ParticleState&, double, ForceJacobian&) const {}

double Gravity::potentialEnergy(const ParticleState& state) const {
  double energy = 0;
  for (std::size_t i = 0; i < state.size(); ++i) {
    energy -= state.mass(i) * g_.dot(state.position(i));
  }
  return energy;
}

}  // namespace phase
