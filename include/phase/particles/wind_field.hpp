#pragma once
/// \file
/// The velocity of the air: a steady wind with gusts that travel downwind.

#include "phase/particles/particle_state.hpp"

namespace phase {

struct WindField {
  Vec3 velocity = Vec3::Zero();  ///< m/s, the mean wind
  double gustAmplitude = 0;      ///< fraction of the mean speed a gust adds or takes (>= 0)
  double gustPeriod = 1;         ///< s between gust peaks at a fixed point (> 0)
  double gustWavelength = 5;     ///< m between gust peaks along the wind (> 0)

  /// w(x, t) = velocity * (1 + gustAmplitude * sin(2 pi (t / gustPeriod - s / gustWavelength))),
  /// s the distance of x along the wind direction.
  Vec3 at(const Vec3& x, double t) const;
  /// dw/dx at (x, t): velocity times the gust's rate of change along the wind, a rank-one
  /// matrix (zero without gusts).
  Eigen::Matrix3d gradient(const Vec3& x, double t) const;
};

}  // namespace phase
