#include "phase/particles/collider.hpp"

#include <cmath>
#include <stdexcept>

#include "phase/particles/particle_system.hpp"

namespace phase {

Collider::Collider(const ContactMaterial& material) : material_(material) {
  if (!(material.restitution >= 0 && material.restitution <= 1)) {
    throw std::invalid_argument("collider: restitution must be in [0, 1]");
  }
  if (!(material.friction >= 0) || !std::isfinite(material.friction)) {
    throw std::invalid_argument("collider: friction must be >= 0");
  }
}

std::size_t Colliders::resolve(ParticleSystem& system, double t) const {
  system.setContactColliders(this);
  std::size_t contacts = 0;
  for (std::size_t i = 0; i < system.particleCount(); ++i) {
    if (system.pinned(i) || system.ghost(i)) continue;  // a ghost's owner resolves it
    const ParticleState state(system.state(), system.masses());
    Vec3 x = state.position(i);
    Vec3 v = state.velocity(i);
    bool touched = false;
    for (const auto& collider : colliders_) {
      Vec3 n;
      const double d = collider->distance(x, t, n);
      if (d >= -kContactSlop) continue;
      touched = true;
      x -= d * n;  // back onto the surface along the normal
      // Response in the collider's frame: reflect the inward normal speed by the restitution,
      // and let friction take tangential speed in proportion to the normal impulse.
      const Vec3 vc = collider->velocity(x, t);
      Vec3 relative = v - vc;
      const double vn = relative.dot(n);
      if (vn < 0) {
        const ContactMaterial& m = collider->material();
        const Vec3 tangential = relative - vn * n;
        const double speed = tangential.norm();
        const double loss = m.friction * (1 + m.restitution) * (-vn);
        const Vec3 kept = speed > loss ? Vec3(tangential * (1 - loss / speed)) : Vec3(Vec3::Zero());
        relative = kept - m.restitution * vn * n;
        v = vc + relative;
      }
    }
    if (touched) {
      system.setPosition(i, x);
      system.setVelocity(i, v);
      ++contacts;
    }
  }
  system.countFailSafeProjections(contacts);
  // The contacts the solve held since the last call count as resolved too (SceneRunStats::
  // contacts: contacts handled, in the solve or here).
  return contacts + system.takeSolveContactsSinceResolve();
}

}  // namespace phase
