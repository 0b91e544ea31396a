#pragma once
// Private to src/ode: the Illinois variant of regula falsi, which locates event times on the
// dense output (Dowell & Jarratt, BIT 11 (1971)). Superlinear, and it never leaves its bracket.
#include <cmath>

namespace phase::detail {

/// A zero of phi in [a, b], where phi(a) = fa and phi(b) = fb have opposite signs (or fb is
/// zero), to within tol. Returns a point on b's side of the crossing (phi there has fb's sign
/// or is zero), so the state there is past the event.
template <class Phi>
double illinois(Phi&& phi, double a, double fa, double b, double fb, double tol) {
  int side = 0;  // which end was kept last time: halving its value is Illinois' fix
  for (int iteration = 0; iteration < 200 && b - a > tol && fb != 0; ++iteration) {
    double c = (a * fb - b * fa) / (fb - fa);
    // A secant point at (or outside) an end makes no progress: bisect instead.
    if (!(c > a && c < b) || iteration % 8 == 7) c = 0.5 * (a + b);
    const double fc = phi(c);
    if (fc == 0) return c;
    if ((fc > 0) == (fb > 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  return b;
}

}  // namespace phase::detail
