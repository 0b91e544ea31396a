#include "phase/particles/forces/turbulence.hpp"

#include <stdexcept>

#include "phase/ode/threads.hpp"

namespace phase {

Turbulence::Turbulence(CurlNoise field, double coefficient)
    : field_(std::move(field)), c_(coefficient) {
  if (!(coefficient >= 0)) throw std::invalid_argument("turbulence: coefficient must be >= 0");
}

void Turbulence::accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const {
  parallelFor(state.size(), rangeGrain(), [&](std::size_t begin, std::size_t end) {
    accumulateRange(state, t, forces, begin, end);
  });
}

void Turbulence::accumulateRange(const ParticleState& state, double t, ForceAccumulator& forces,
                                 std::size_t begin, std::size_t end) const {
  for (std::size_t i = begin; i < end; ++i)
    forces.add(i, c_ * field_.velocity(state.position(i), t));
}

void Turbulence::addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const {
  if (jacobian.mode() != ForceJacobianMode::exact || c_ == 0) return;
  for (std::size_t i = 0; i < state.size(); ++i)
    jacobian.addPosition(i, i, c_ * field_.gradient(state.position(i), t));
}

}  // namespace phase
