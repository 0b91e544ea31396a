#pragma once
#include "phase/particles/force.hpp"

namespace phase {

/// Viscous drag F = -k_d v on every particle (k_d in kg/s, >= 0).
class ViscousDrag final : public Force {
 public:
  explicit ViscousDrag(double coefficient);
  void accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const override;
  /// Adds to each particle from its own state alone.
  bool perParticle() const override { return true; }
  void accumulateRange(const ParticleState& state, double t, ForceAccumulator& forces,
                       std::size_t begin, std::size_t end) const override;
  std::string_view name() const override { return "drag"; }
  /// dF_i/dv_i = -k_d I.
  bool hasJacobian() const override { return true; }
  void addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const override;
  double coefficient() const { return kd_; }

 private:
  double kd_;
};

}  // namespace phase
