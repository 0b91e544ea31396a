#include "phase/particles/emitter.hpp"

#include <cmath>
#include <stdexcept>

namespace phase {

Emitter::Emitter(const EmitterOptions& o) : options_(o), rng_(o.seed) {
  if (!(o.radius >= 0) || !(o.rate >= 0) || !(o.lifetime > 0) || !(o.spread >= 0) ||
      !(o.mass > 0) || !o.position.allFinite() || !o.velocity.allFinite() ||
      !std::isfinite(o.rate) || !std::isfinite(o.lifetime)) {
    throw std::invalid_argument(
        "emitter: radius, rate and spread must be >= 0, lifetime and mass > 0, all finite");
  }
}

Vec3 Emitter::randomInBall(double radius) {
  std::uniform_real_distribution<double> u(-1, 1);
  Vec3 p;
  do {
    p = Vec3(u(rng_), u(rng_), u(rng_));
  } while (p.squaredNorm() > 1);
  return radius * p;
}

std::size_t Emitter::emit(ParticleSystem& system, double t0, double t1) {
  const double owed = carried_ + options_.rate * (t1 - t0);
  const auto count = static_cast<std::size_t>(std::floor(owed));
  carried_ = owed - static_cast<double>(count);
  for (std::size_t k = 0; k < count; ++k) {
    // Births spread evenly over the interval, so the lifetimes stagger as in continuous time.
    const double birth = t0 + (t1 - t0) * (static_cast<double>(k) + 1) / static_cast<double>(count);
    Particle p;
    p.position = options_.position + randomInBall(options_.radius);
    p.velocity = options_.velocity + randomInBall(options_.spread);
    p.mass = options_.mass;
    p.expiresAt = birth + options_.lifetime;
    p.bornAt = birth;
    system.addParticle(p);
  }
  return count;
}

}  // namespace phase
