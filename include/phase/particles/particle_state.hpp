#pragma once
/// \file
/// Views of a phase-space vector in the lecture's layout [x1, v1, x2, v2, ...], three doubles
/// each: particle i's position is X[6i .. 6i+2], its velocity X[6i+3 .. 6i+5].

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <span>

namespace phase {

using Vec3 = Eigen::Vector3d;

/// Doubles per particle in a state vector: position and velocity, three each.
inline constexpr std::size_t kParticleStride = 6;

/// Particles per chunk of a per-particle loop shared among threads (phase/ode/threads.hpp):
/// below twice this, such a loop runs on the calling thread.
inline constexpr std::size_t kParticleGrain = 2048;

/// Read-only view of any state X (not only the system's current one) with the masses.
class ParticleState {
 public:
  ParticleState(std::span<const double> X, std::span<const double> mass) : X_(X), mass_(mass) {}

  std::size_t size() const { return mass_.size(); }
  Eigen::Map<const Vec3> position(std::size_t i) const {
    return Eigen::Map<const Vec3>(X_.data() + kParticleStride * i);
  }
  Eigen::Map<const Vec3> velocity(std::size_t i) const {
    return Eigen::Map<const Vec3>(X_.data() + kParticleStride * i + 3);
  }
  double mass(std::size_t i) const { return mass_[i]; }

 private:
  std::span<const double> X_;
  std::span<const double> mass_;
};

/// The per-particle force accumulators of one evaluation of f. They live in the
/// acceleration slots of dX/dt; the system divides by mass once every force has added its share.
class ForceAccumulator {
 public:
  explicit ForceAccumulator(std::span<double> dXdt) : dXdt_(dXdt) {}
  void add(std::size_t i, const Vec3& force) {
    Eigen::Map<Vec3>(dXdt_.data() + kParticleStride * i + 3) += force;
  }

 private:
  std::span<double> dXdt_;
};

}  // namespace phase
