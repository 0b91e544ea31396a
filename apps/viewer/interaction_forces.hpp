#pragma once
// Forces the viewer adds to a ParticleSystem once and switches on and off, since the library
// has no way to remove a force: a spring from a particle to the mouse cursor, and wind (for
// scenes without air of their own).
#include <cstddef>

#include "phase/particles/force.hpp"

namespace phase::viewer {

/// A damped spring pulling one particle towards the cursor while a drag is active.
class CursorSpring final : public Force {
 public:
  void grab(std::size_t particle, const Vec3& anchor) {
    particle_ = particle;
    anchor_ = anchor;
    active_ = true;
  }
  void moveTo(const Vec3& anchor) { anchor_ = anchor; }
  void release() { active_ = false; }
  bool active() const { return active_; }
  std::size_t particle() const { return particle_; }
  const Vec3& anchor() const { return anchor_; }
  /// Scales with the particle's mass so that a light and a heavy system both follow the
  /// cursor at a similar rate.
  void setStrength(double stiffness, double damping) {
    ks_ = stiffness;
    kd_ = damping;
  }

  void accumulate(const ParticleState& state, double, ForceAccumulator& forces) const override {
    if (!active_) return;
    const double m = state.mass(particle_);
    forces.add(particle_,
               m * (ks_ * (anchor_ - state.position(particle_)) - kd_ * state.velocity(particle_)));
  }
  double potentialEnergy(const ParticleState& state) const override {
    if (!active_) return 0;
    return 0.5 * state.mass(particle_) * ks_ * (anchor_ - state.position(particle_)).squaredNorm();
  }
  std::string_view name() const override { return "cursor spring"; }
  /// A zero-rest-length damped spring to an anchor that does not depend on the state:
  /// dF/dx = -m k_s I and dF/dv = -m k_d I on the dragged particle, symmetric and negative
  /// definite, so the same in both modes. The viewer moves the anchor between steps.
  bool hasJacobian() const override { return true; }
  void addJacobian(const ParticleState& state, double, ForceJacobian& jacobian) const override {
    if (!active_) return;
    const double m = state.mass(particle_);
    jacobian.add(particle_, particle_, (-m * ks_) * Mat3::Identity(),
                 (-m * kd_) * Mat3::Identity());
  }
  /// A scene's emitters and lifetimes remove particles: follow the dragged one to its new
  /// index, or let go when it is gone.
  void particlesRemoved(std::span<const std::size_t> newIndex) override {
    if (particle_ >= newIndex.size()) return;
    if (newIndex[particle_] == kRemoved) {
      active_ = false;
      particle_ = 0;
    } else {
      particle_ = newIndex[particle_];
    }
  }

 private:
  bool active_ = false;
  std::size_t particle_ = 0;
  Vec3 anchor_ = Vec3::Zero();
  double ks_ = 200, kd_ = 5;  // per kg: 1/s^2 and 1/s
};

/// Wind as a uniform acceleration along +x on every particle while on (pinned ones stay put:
/// the system zeroes their derivatives). Not conservative, so it has no potential energy.
class Wind final : public Force {
 public:
  bool on = false;
  double acceleration = 3;  ///< m/s^2

  void accumulate(const ParticleState& state, double, ForceAccumulator& forces) const override {
    if (!on) return;
    for (std::size_t i = 0; i < state.size(); ++i)
      forces.add(i, state.mass(i) * acceleration * Vec3::UnitX());
  }
  std::string_view name() const override { return "wind"; }
  /// A force that depends on neither positions nor velocities: its Jacobian is zero.
  bool hasJacobian() const override { return true; }
};

}  // namespace phase::viewer
