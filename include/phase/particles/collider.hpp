#pragma once
/// \file
/// Colliders keep particles out of solid shapes. They act between steps, on the particle side:
/// after a step, every particle found inside a collider is put back on its surface and its
/// velocity relative to the collider loses its inward part (restitution) and some of its
/// tangential part (Coulomb friction). The ODE solver never knows.

#include <memory>
#include <string_view>
#include <vector>

#include "phase/particles/particle_state.hpp"

namespace phase {

class ParticleSystem;

/// How a contact responds.
struct ContactMaterial {
  /// Fraction of the inward normal speed returned outward: 0 stops the particle against the
  /// surface, 1 bounces it back at the speed it came in. In [0, 1].
  double restitution = 0;
  /// Coulomb friction coefficient (>= 0): the tangential speed shrinks by at most
  /// friction * the normal speed change, never past zero.
  double friction = 0;
};

class Collider {
 public:
  virtual ~Collider() = default;

  /// Signed distance from x to the surface at time t (negative inside) and the outward unit
  /// normal at the nearest surface point.
  virtual double distance(const Vec3& x, double t, Vec3& normal) const = 0;

  /// The collider's own velocity at surface point x at time t (zero for a fixed one).
  virtual Vec3 velocity(const Vec3& x, double t) const {
    (void)x;
    (void)t;
    return Vec3::Zero();
  }

  virtual std::string_view name() const = 0;
  const ContactMaterial& material() const { return material_; }

 protected:
  explicit Collider(const ContactMaterial& material);

 private:
  ContactMaterial material_;
};

/// The colliders of a scene, applied to a particle system after each step.
class Colliders {
 public:
  void add(std::unique_ptr<Collider> collider) { colliders_.push_back(std::move(collider)); }
  bool empty() const { return colliders_.empty(); }
  const std::vector<std::unique_ptr<Collider>>& all() const { return colliders_; }

  /// Projects every non-pinned particle found inside a collider at time t onto its surface and
  /// applies the contact response. Returns the number of contacts resolved.
  std::size_t resolve(ParticleSystem& system, double t) const;

 private:
  std::vector<std::unique_ptr<Collider>> colliders_;
};

}  // namespace phase
