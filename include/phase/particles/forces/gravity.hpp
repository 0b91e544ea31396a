#pragma once
#include "phase/particles/force.hpp"

namespace phase {

/// Uniform gravity F = m g on every particle. Default g: 9.81 m/s^2 down the y axis.
/// The same law with an upward g is buoyancy (smoke lighter than air): name it "buoyancy".
class Gravity final : public Force {
 public:
  explicit Gravity(const Vec3& g = Vec3(0, -9.81, 0), std::string_view label = "gravity")
      : g_(g), label_(label) {}
  void accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const override;
  /// Adds to each particle from its own state alone.
  bool perParticle() const override { return true; }
  void accumulateRange(const ParticleState& state, double t, ForceAccumulator& forces,
                       std::size_t begin, std::size_t end) const override;
  /// -m g . x, zero at the origin.
  double potentialEnergy(const ParticleState& state) const override;
  std::string_view name() const override { return label_; }
  /// Uniform gravity does not depend on the state: its Jacobian is zero.
  bool hasJacobian() const override { return true; }
  void addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const override;
  const Vec3& acceleration() const { return g_; }

 private:
  Vec3 g_;
  std::string_view label_;
};

}  // namespace phase
