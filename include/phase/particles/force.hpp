#pragma once
/// \file
/// A force is a small object that adds its share to the force accumulators for a given state
/// (Witkin & Baraff, "Physically Based Modeling", particle dynamics). Forces compose: the
/// system sums them. One force per header under forces/.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "phase/particles/force_jacobian.hpp"
#include "phase/particles/particle_state.hpp"

namespace phase {

class Force {
 public:
  virtual ~Force() = default;

  /// Adds this force's contribution for state X (any state, not only the current one).
  virtual void accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const = 0;

  /// True when the force is per particle: its share on particle i depends on particle i's
  /// own position, velocity and mass (and t) alone, and it adds to particle i alone. The
  /// system then calls accumulateRange on chunks of particles inside its own per-particle
  /// passes, while the chunk is in cache, instead of accumulate: one pass over memory for all
  /// such forces instead of one each. The sum on each particle keeps the order of forces_.
  virtual bool perParticle() const { return false; }

  /// For a per-particle force: adds its share to particles [begin, end) only, on the calling
  /// thread (the system shares the chunks). Never called unless perParticle() is true. Must
  /// not throw.
  virtual void accumulateRange(const ParticleState& state, double t, ForceAccumulator& forces,
                               std::size_t begin, std::size_t end) const {
    (void)state;
    (void)t;
    (void)forces;
    (void)begin;
    (void)end;
  }

  /// For a per-particle force: the fewest particles per chunk worth a thread of their own
  /// (smaller for a costly force). The system's fused pass uses the smallest of its forces'.
  virtual std::size_t rangeGrain() const { return kParticleGrain; }

  /// Potential energy stored in this force at state X, in joules; 0 for dissipative forces.
  virtual double potentialEnergy(const ParticleState& state) const {
    (void)state;
    return 0;
  }

  /// Throws std::invalid_argument if the force names a particle index >= particleCount.
  virtual void checkIndices(std::size_t particleCount) const { (void)particleCount; }

  /// Particles were removed: newIndex[i] is particle i's new index, or kRemoved. A force that
  /// names particles drops the parts that refer to removed ones and renumbers the rest.
  virtual void particlesRemoved(std::span<const std::size_t> newIndex) { (void)newIndex; }
  static constexpr std::size_t kRemoved = static_cast<std::size_t>(-1);

  virtual std::string_view name() const = 0;

  /// True when the force implements addJacobian. A force without one is treated explicitly by
  /// the implicit methods that use the system's analytic Jacobian (baraff_witkin, and the
  /// Newton and Rosenbrock methods by default): its share enters f but not dF/dx, dF/dv, as
  /// if its Jacobian were zero (see ParticleSystem::hasForceJacobians and docs/stiff.md). A
  /// stiff force should therefore have one: without it, it still limits the stable step.
  virtual bool hasJacobian() const { return false; }

  /// Adds this force's blocks dF_i/dx_j and dF_i/dv_j at state X. Blocks on the diagonal
  /// (i == j) are always in the structure; others only for the pairs given by
  /// addJacobianCouplings.
  virtual void addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const {
    (void)state;
    (void)t;
    (void)jacobian;
  }

  /// Appends the pairs (i, j), i != j, of particles whose blocks addJacobian may add (each
  /// pair once, in either order: the structure is made symmetric). Every force whose share on
  /// one particle depends on another particle lists those pairs, with or without a Jacobian:
  /// the same pairs make the sparsity pattern that finite differences are coloured by.
  virtual void addJacobianCouplings(
      std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) const {
    (void)pairs;
  }
};

}  // namespace phase
