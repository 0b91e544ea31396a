#include "phase/particles/forces/turbulence.hpp"

#include <stdexcept>

namespace phase {

Turbulence::Turbulence(CurlNoise field, double coefficient)
    : field_(std::move(field)), c_(coefficient) {
  if (!(coefficient >= 0)) throw std::invalid_argument("turbulence: coefficient must be >= 0");
}

void Turbulence::accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const {
  for (std::size_t i = 0; i < state.size(); ++i) {
    forces.add(i, c_ * field_.velocity(state.position(i), t));
  }
}

void Turbulence::addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const {
  if (jacobian.mode() != ForceJacobianMode::exact || c_ == 0) return;
  for (std::size_t i = 0; i < state.size(); ++i)
    jacobian.addPosition(i, i, c_ * field_.gradient(state.position(i), t));
}

}  // namespace phase
