#include "phase/particles/systems/pendulum.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/viscous_drag.hpp"

namespace phase {

std::size_t addPendulum(ParticleSystem& system, const PendulumOptions& o, const Vec3& pivot) {
  if (!(o.length > 0) || !std::isfinite(o.length)) {
    throw std::invalid_argument("pendulum: length must be positive");
  }
  if (!std::isfinite(o.angle)) throw std::invalid_argument("pendulum: angle must be finite");
  const double angle = o.angle * std::numbers::pi / 180;
  Particle bob;
  bob.position = pivot + o.length * Vec3(std::sin(angle), -std::cos(angle), 0);
  bob.mass = o.mass;
  const std::size_t index = system.addParticle(bob);
  system.addForce(std::make_unique<AnchorSpring>(index, pivot, o.stiffness, o.damping, o.length));
  return index;
}

std::unique_ptr<ParticleSystem> makePendulum(const PendulumOptions& o) {
  auto system = std::make_unique<ParticleSystem>();
  addPendulum(*system, o);
  system->addForce(std::make_unique<Gravity>());
  system->addForce(std::make_unique<ViscousDrag>(o.drag));
  return system;
}

}  // namespace phase
