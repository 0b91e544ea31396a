#pragma once
#include <cstdint>
#include <vector>

#include "phase/particles/force.hpp"

namespace phase {

/// One damped Hookean spring between particles i and j.
struct Spring {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  double stiffness = 0;   ///< k_s, N/m, > 0
  double damping = 0;     ///< k_d, N s/m, >= 0, acts along the spring
  double restLength = 0;  ///< m, >= 0
};

/// A set of damped Hookean springs between pairs of particles. Each pulls its two ends with
///   F_i = -[k_s (|l| - r) + k_d (l' . l) / |l|] l / |l|,  F_j = -F_i,  l = x_i - x_j.
/// Kept as one force over many springs so that a cloth is one object, not thousands.
class Springs final : public Force {
 public:
  /// Adds a spring; throws std::invalid_argument for i == j, k_s <= 0, k_d < 0 or r < 0.
  void add(const Spring& spring);
  void accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const override;
  /// Sum of k_s (|l| - r)^2 / 2.
  double potentialEnergy(const ParticleState& state) const override;
  void checkIndices(std::size_t particleCount) const override;
  /// Drops the springs with a removed end and renumbers the others.
  void particlesRemoved(std::span<const std::size_t> newIndex) override;
  std::string_view name() const override { return "springs"; }
  bool hasJacobian() const override { return true; }
  void addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const override;
  void addJacobianCouplings(
      std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) const override;
  const std::vector<Spring>& springs() const { return springs_; }

 private:
  void buildIncidence(std::size_t particleCount) const;

  std::vector<Spring> springs_;
  // For several threads (springs.cpp): each spring's force, then each particle gathers those of
  // its springs in spring order, which is the serial loop's order of additions. Rebuilt when
  // the springs or the particle count change; scratch, so evaluation stays const.
  mutable std::vector<double> springForce_;            // 3 per spring
  mutable std::vector<std::uint32_t> incidenceStart_;  // per particle, and one past the last
  mutable std::vector<std::uint32_t> incidence_;       // 2 s + (1 if the particle is s's j end)
  mutable std::size_t incidenceParticles_ = 0;
  mutable bool incidenceValid_ = false;
};

}  // namespace phase
