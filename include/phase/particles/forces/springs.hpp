#pragma once
#include <cstdint>
#include <vector>

#include "phase/particles/force.hpp"
#include "phase/particles/pair_jacobian.hpp"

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
  void buildChunks(std::size_t particleCount) const;

  std::vector<Spring> springs_;
  // For several threads (springs.cpp): the springs are cut into fixed chunks. A chunk adds its
  // springs' forces straight to the particles whose springs all lie in it (in spring order, as
  // the serial loop does); the ends at the other particles, the boundary, go to a buffer that
  // is added afterwards per boundary particle in spring order. Rebuilt when the springs or the
  // particle count change; scratch, so evaluation stays const.
  mutable std::size_t chunks_ = 0;                    // chunkCount(springs, grain)
  mutable std::vector<std::uint32_t> deferredTip_;    // 2 s + (1 for s's j end), increasing
  mutable std::vector<std::uint32_t> chunkDeferred_;  // chunk c's are [c], [c + 1]) of those
  mutable std::vector<double> deferredForce_;         // 3 per deferred end, in that order
  mutable std::vector<std::uint32_t> boundary_;       // the boundary particles, increasing
  mutable std::vector<std::uint32_t> boundaryStart_;  // per boundary particle, and one past
  mutable std::vector<std::uint32_t> boundaryEnd_;    // its deferred ends, in spring order
  mutable std::size_t chunkParticles_ = 0;
  mutable bool chunksValid_ = false;
  // Into block matrices (the Baraff–Witkin step) the Jacobian is gathered, not scattered.
  mutable PairJacobianScatter scatter_;
};

}  // namespace phase
