#pragma once
// Right-hand sides of the non-stiff reference problems in tests/data, written once
// for the tests and the work-precision bench, the closed-form Kepler orbit, and the harmonic
// oscillator.
#include <cmath>
#include <span>
#include <vector>

#include "phase/ode/ode_system.hpp"

namespace phase::reference {

/// x' = v, v' = -x from (1, 0): x = cos t, v = -sin t.
inline auto oscillator() {
  return makeOdeSystem(
      [](std::span<const double> X, double, std::span<double> dX) {
        dX[0] = X[1];
        dX[1] = -X[0];
      },
      {1.0, 0.0});
}

/// The two-body problem with mu = 1: y = (q1, q2, p1, p2).
inline void kepler(const double* y, double* dy) {
  const double r2 = y[0] * y[0] + y[1] * y[1], r3 = r2 * std::sqrt(r2);
  dy[0] = y[2];
  dy[1] = y[3];
  dy[2] = -y[0] / r3;
  dy[3] = -y[1] / r3;
}

/// The Kepler orbit (a = 1, eccentricity e) from its pericenter at t = 0, exactly: Kepler's
/// equation E - e sin E = t solved by Newton's method.
inline std::vector<double> keplerState(double e, double t) {
  double E = t;
  for (int k = 0; k < 50; ++k)
    E -= (E - e * std::sin(E) - t) / (1 - e * std::cos(E));
  const double d = 1 - e * std::cos(E), s = std::sqrt(1 - e * e);
  return {std::cos(E) - e, s * std::sin(E), -std::sin(E) / d, s * std::cos(E) / d};
}

/// kepler() as an OdeSystem starting at y0.
inline auto keplerSystem(std::vector<double> y0) {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) { kepler(y.data(), dy.data()); },
      std::move(y0));
}

/// The restricted three-body problem of the Arenstorf orbit (mass ratio mu), in the rotating
/// frame: y = (x, y, x', y').
inline void arenstorf(double mu, const double* y, double* dy) {
  const double mup = 1 - mu;
  const double d1 = std::pow((y[0] + mu) * (y[0] + mu) + y[1] * y[1], 1.5);
  const double d2 = std::pow((y[0] - mup) * (y[0] - mup) + y[1] * y[1], 1.5);
  dy[0] = y[2];
  dy[1] = y[3];
  dy[2] = y[0] + 2 * y[3] - mup * (y[0] + mu) / d1 - mu * (y[0] - mup) / d2;
  dy[3] = y[1] - 2 * y[2] - mup * y[1] / d1 - mu * y[1] / d2;
}

}  // namespace phase::reference
