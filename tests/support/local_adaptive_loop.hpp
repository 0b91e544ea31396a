#pragma once
// A minimal step-size loop over the ErrorControlledStepper interface, for tests and the stiff
// benchmark only, until the library's adaptive driver lands: weighted RMS error norm and an
// elementary controller h *= clamp(0.9 err^(-1/(q+1)), 0.2, 5). Not part of the library.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "phase/ode/error_controlled.hpp"

namespace phase::test {

struct LoopResult {
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  bool ok = true;
};

/// Integrates from the system's state at t0 to t1; atol per component (one value: all).
inline LoopResult integrateAdaptive(OdeSystem& system, ErrorControlledStepper& stepper, double t0,
                                    double t1, double rtol, std::span<const double> atol,
                                    double h0) {
  const std::size_t n = system.dimension();
  std::vector<double> x(n), xNew(n), error(n);
  system.getState(x);
  LoopResult result;
  double t = t0, h = h0;
  const double exponent = 1.0 / (stepper.errorOrder() + 1);
  while (t < t1) {
    if (result.accepted + result.rejected > 1'000'000 || h < 1e-14 * std::max(1.0, t)) {
      result.ok = false;
      break;
    }
    const bool last = t + h >= t1;
    const double step = last ? t1 - t : h;
    stepper.attempt(system, t, x, step, xNew, error);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double scale =
          atol[atol.size() == 1 ? 0 : i] + rtol * std::max(std::abs(x[i]), std::abs(xNew[i]));
      sum += (error[i] / scale) * (error[i] / scale);
    }
    const double norm = std::sqrt(sum / static_cast<double>(n));
    const double factor =
        std::isfinite(norm) ? std::clamp(0.9 * std::pow(std::max(norm, 1e-10), -exponent), 0.2, 5.0)
                            : 0.2;
    if (norm <= 1.0) {
      stepper.accept(system);
      t = last ? t1 : t + step;
      std::swap(x, xNew);
      ++result.accepted;
    } else {
      ++result.rejected;
    }
    h = step * factor;
  }
  system.setState(x);
  return result;
}

}  // namespace phase::test
