#pragma once
/// \file
/// A divergence-free turbulent velocity field: the curl of a smooth vector potential
/// (Bridson et al., "Curl-Noise for Procedural Fluid Flow", 2007). The potential is a sum of
/// travelling sine waves, psi(x, t) = sum_m a_m sin(k_m . x + w_m t + p_m), so its curl,
/// u = sum_m cos(k_m . x + w_m t + p_m) (k_m x a_m), has zero divergence exactly.

#include <vector>

#include "phase/particles/particle_state.hpp"

namespace phase {

class CurlNoise {
 public:
  /// speed: m/s, typical magnitude of u; scale: m, typical eddy size; modes: waves summed;
  /// period: s, how fast the pattern changes; seed: the pseudo-random waves.
  CurlNoise(double speed, double scale, int modes = 8, double period = 2, unsigned seed = 1);
  Vec3 velocity(const Vec3& x, double t) const;
  /// du/dx at (x, t) = -sum_m sin(k_m . x + w_m t + p_m) (k_m x a_m) k_m^T (trace zero).
  Eigen::Matrix3d gradient(const Vec3& x, double t) const;

 private:
  struct Mode {
    Vec3 k;      // wave vector
    Vec3 curlA;  // k x a, the velocity amplitude
    double omega;
    double phase;
  };
  std::vector<Mode> modes_;
};

}  // namespace phase
