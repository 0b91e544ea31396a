#pragma once
/// \file
/// A source of short-lived particles (smoke): so many per second, each with a lifetime, born
/// in a small ball with a random spread of velocity. Between steps it adds particles and the
/// system removes the expired ones, so the phase-space dimension changes and the solver simply
/// follows it.

#include <random>

#include "phase/particles/particle_system.hpp"

namespace phase {

struct EmitterOptions {
  Vec3 position = Vec3::Zero();  ///< m, centre of the birth ball
  double radius = 0.05;          ///< m, radius of the birth ball (>= 0)
  double rate = 100;             ///< particles per second (>= 0)
  double lifetime = 2;           ///< s (> 0)
  Vec3 velocity = Vec3::Zero();  ///< m/s, mean initial velocity
  double spread = 0.2;           ///< m/s, radius of the ball of random velocity offsets (>= 0)
  double mass = 1e-3;            ///< kg per particle (> 0)
  unsigned seed = 1;             ///< pseudo-random sequence, so runs repeat exactly
};

class Emitter {
 public:
  /// Throws std::invalid_argument for an option out of range.
  explicit Emitter(const EmitterOptions& options);

  /// Adds the particles born during (t0, t1] (rate * (t1 - t0) on average, the remainder
  /// carried over), each expiring `lifetime` after its birth. Returns how many.
  std::size_t emit(ParticleSystem& system, double t0, double t1);

  const EmitterOptions& options() const { return options_; }

 private:
  Vec3 randomInBall(double radius);
  EmitterOptions options_;
  std::mt19937 rng_;
  double carried_ = 0;  // fractional particles owed from earlier intervals
};

}  // namespace phase
