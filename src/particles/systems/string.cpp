#include "phase/particles/systems/string.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "phase/ode/number_format.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/viscous_drag.hpp"

namespace phase {

std::size_t addString(ParticleSystem& system, const StringOptions& o, const Vec3& origin,
                      bool pinTop) {
  if (o.particles < 2) {
    throw std::invalid_argument("string: particles must be at least 2, got " +
                                std::to_string(o.particles));
  }
  if (!(o.length > 0) || !std::isfinite(o.length)) {
    throw std::invalid_argument("string: length must be positive, got " + formatNumber(o.length));
  }
  if (!std::isfinite(o.angle)) throw std::invalid_argument("string: angle must be finite");
  const double segment = o.length / (o.particles - 1);
  const double angle = o.angle * std::numbers::pi / 180;
  const Vec3 direction(std::sin(angle), -std::cos(angle), 0);

  const std::size_t first = system.particleCount();
  for (int i = 0; i < o.particles; ++i) {
    Particle p;
    p.position = origin + (segment * i) * direction;
    p.mass = o.mass;
    p.pinned = pinTop && i == 0;
    system.addParticle(p);
  }
  auto springs = std::make_unique<Springs>();
  for (int i = 0; i + 1 < o.particles; ++i) {
    springs->add({static_cast<std::uint32_t>(first + i), static_cast<std::uint32_t>(first + i + 1),
                  o.stiffness, o.damping, segment});
  }
  system.addForce(std::move(springs));
  return first;
}

std::unique_ptr<ParticleSystem> makeString(const StringOptions& o) {
  auto system = std::make_unique<ParticleSystem>();
  addString(*system, o);
  system->addForce(std::make_unique<Gravity>());
  system->addForce(std::make_unique<ViscousDrag>(o.drag));
  return system;
}

}  // namespace phase
