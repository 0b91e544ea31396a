#pragma once
#include "phase/particles/curl_noise.hpp"
#include "phase/particles/force.hpp"

namespace phase {

/// Air that swirls: adds c u(x, t) to every particle, u a curl-noise velocity field. Together
/// with ViscousDrag of the same coefficient c the drag becomes -c (v - u), drag against the
/// moving air rather than still air.
class Turbulence final : public Force {
 public:
  Turbulence(CurlNoise field, double coefficient);
  void accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const override;
  /// Adds to each particle from its own state alone.
  bool perParticle() const override { return true; }
  void accumulateRange(const ParticleState& state, double t, ForceAccumulator& forces,
                       std::size_t begin, std::size_t end) const override;
  /// Curl noise costs far more per particle than the other forces: a smaller grain.
  std::size_t rangeGrain() const override { return kParticleGrain / 8; }
  std::string_view name() const override { return "turbulence"; }
  /// In exact mode dF_i/dx_i = c du/dx; in definite mode nothing (du/dx is neither symmetric
  /// nor definite: its trace is zero), so baraff_witkin treats the swirl explicitly.
  bool hasJacobian() const override { return true; }
  void addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const override;
  const CurlNoise& field() const { return field_; }

 private:
  CurlNoise field_;
  double c_;
};

}  // namespace phase
