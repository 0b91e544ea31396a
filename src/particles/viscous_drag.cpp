#include "phase/particles/forces/viscous_drag.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include "phase/ode/number_format.hpp"

#include "phase/ode/threads.hpp"

namespace phase {

ViscousDrag::ViscousDrag(double coefficient) : kd_(coefficient) {
  if (!(coefficient >= 0) || !std::isfinite(coefficient)) {
    throw std::invalid_argument("drag: coefficient must be >= 0, got " + formatNumber(coefficient));
  }
}

void ViscousDrag::accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const {
  parallelFor(state.size(), kParticleGrain, [&](std::size_t begin, std::size_t end) {
    accumulateRange(state, t, forces, begin, end);
  });
}

void ViscousDrag::accumulateRange(const ParticleState& state, double, ForceAccumulator& forces,
                                  std::size_t begin, std::size_t end) const {
  const double kd = kd_;  // a local: the stores into forces cannot change it
  for (std::size_t i = begin; i < end; ++i)
    forces.add(i, -kd * state.velocity(i));
}

void ViscousDrag::addJacobian(const ParticleState& state, double, ForceJacobian& jacobian) const {
  const Mat3 block = -kd_ * Mat3::Identity();
  for (std::size_t i = 0; i < state.size(); ++i)
    jacobian.addVelocity(i, i, block);
}

}  // namespace phase
