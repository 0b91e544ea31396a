#include "phase/particles/forces/anchor_spring.hpp"

#include <stdexcept>
#include <string>

#include "spring_law.hpp"

namespace phase {

AnchorSpring::AnchorSpring(std::size_t particle, const Vec3& anchor, double stiffness,
                           double damping, double restLength)
    : particle_(particle), anchor_(anchor), ks_(stiffness), kd_(damping), rest_(restLength) {
  detail::checkSpringConstants(stiffness, damping, restLength, "anchor spring");
}

void AnchorSpring::accumulate(const ParticleState& state, double, ForceAccumulator& forces) const {
  if (!attached()) return;
  forces.add(particle_, detail::springForce(state.position(particle_) - anchor_,
                                            state.velocity(particle_), ks_, kd_, rest_));
}

void AnchorSpring::addJacobian(const ParticleState& state, double, ForceJacobian& jacobian) const {
  Mat3 dFdl, dFdw;
  detail::springJacobian(state.position(particle_) - anchor_, state.velocity(particle_), ks_, kd_,
                         rest_, jacobian.mode() == ForceJacobianMode::definite, dFdl, dFdw);
  jacobian.addPosition(particle_, particle_, dFdl);
  jacobian.addVelocity(particle_, particle_, dFdw);
}

double AnchorSpring::potentialEnergy(const ParticleState& state) const {
  if (!attached()) return 0;
  return detail::springEnergy(state.position(particle_) - anchor_, ks_, rest_);
}

void AnchorSpring::checkIndices(std::size_t particleCount) const {
  if (particle_ >= particleCount) {
    throw std::invalid_argument("anchor spring names particle " + std::to_string(particle_) +
                                ", past the last (" + std::to_string(particleCount) +
                                " particles)");
  }
}

void AnchorSpring::particlesRemoved(std::span<const std::size_t> newIndex) {
  if (attached()) particle_ = newIndex[particle_];
}

}  // namespace phase
