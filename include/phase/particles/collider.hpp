#pragma once
/// \file
/// Colliders keep particles out of solid shapes. An implicit step that honours block
/// constraints (baraff_witkin) holds the particles in contact inside its solve (Baraff & Witkin
/// 1998, section 5: ParticleSystem::blockConstraints, once the colliders are attached with
/// ParticleSystem::setContactColliders). Between steps, on the particle side, every particle
/// found inside a collider is put back on its surface and its velocity relative to the
/// collider loses its inward part (restitution) and some of its tangential part (Coulomb
/// friction): all of the contact handling for the other methods, a fail-safe for those.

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
  /// m: a particle less than this inside a collider (a contact of the solve ends on the
  /// surface up to rounding) is left alone between steps.
  static constexpr double kContactSlop = 1e-12;

  void add(std::unique_ptr<Collider> collider) { colliders_.push_back(std::move(collider)); }
  bool empty() const { return colliders_.empty(); }
  const std::vector<std::unique_ptr<Collider>>& all() const { return colliders_; }

  /// Projects every non-pinned particle found inside a collider at time t (deeper than
  /// kContactSlop) onto its surface and applies the contact response: the fail-safe, counted
  /// in the system's contactStats().failSafeProjections. Returns the number of contacts
  /// resolved since the last call: those projections plus the particle-steps the system's
  /// implicit steps held in their solve (contactStats().solveContacts).
  /// Attaches these colliders to the system as its contact colliders (setContactColliders).
  std::size_t resolve(ParticleSystem& system, double t) const;

 private:
  std::vector<std::unique_ptr<Collider>> colliders_;
};

}  // namespace phase
