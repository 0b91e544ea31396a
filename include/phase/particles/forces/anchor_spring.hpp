#pragma once
#include <cstddef>

#include "phase/particles/force.hpp"

namespace phase {

/// A damped Hookean spring from particle i to a fixed point in space (a pendulum's pivot, a
/// mouse cursor). Same law as Springs with the anchor at rest.
class AnchorSpring final : public Force {
 public:
  /// Throws std::invalid_argument for k_s <= 0, k_d < 0 or restLength < 0.
  AnchorSpring(std::size_t particle, const Vec3& anchor, double stiffness, double damping,
               double restLength);
  void accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const override;
  double potentialEnergy(const ParticleState& state) const override;
  void checkIndices(std::size_t particleCount) const override;
  /// Follows its particle's new index; once the particle is removed the spring does nothing.
  void particlesRemoved(std::span<const std::size_t> newIndex) override;
  std::string_view name() const override { return "anchor spring"; }
  bool attached() const { return particle_ != kRemoved; }
  /// The particle's index (meaningless once !attached()).
  std::size_t particle() const { return particle_; }
  bool hasJacobian() const override { return true; }
  void addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const override;

  void setAnchor(const Vec3& anchor) { anchor_ = anchor; }
  const Vec3& anchor() const { return anchor_; }

 private:
  std::size_t particle_;
  Vec3 anchor_;
  double ks_, kd_, rest_;
};

}  // namespace phase
