#include "phase/particles/forces/gravity.hpp"

#include "phase/ode/threads.hpp"

namespace phase {

void Gravity::accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const {
  parallelFor(state.size(), kParticleGrain, [&](std::size_t begin, std::size_t end) {
    accumulateRange(state, t, forces, begin, end);
  });
}

void Gravity::accumulateRange(const ParticleState& state, double, ForceAccumulator& forces,
                              std::size_t begin, std::size_t end) const {
  const Vec3 g = g_;  // a local: the stores into forces cannot change it, so it stays in registers
  for (std::size_t i = begin; i < end; ++i)
    forces.add(i, state.mass(i) * g);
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
