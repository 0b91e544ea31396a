#pragma once
/// \file
/// An OdeSystem that knows its meaning well enough to report energy (and, for the few systems
/// that have one, the exact solution). The solver side never sees this interface.

#include <span>

#include "phase/ode/ode_system.hpp"

namespace phase {

/// Energy of a state, in joules.
struct Energy {
  double kinetic = 0;
  double potential = 0;
  double total() const { return kinetic + potential; }
};

class PhysicalSystem : public OdeSystem {
 public:
  /// Kinetic and potential energy of state X (any X of the system's dimension).
  virtual Energy energy(std::span<const double> X) const = 0;

  /// Writes the exact state at time t, starting from the initial state at t = 0, and returns
  /// true; returns false (writing nothing) when the system has no closed-form solution.
  virtual bool exactState(double t, std::span<double> X) const {
    (void)t;
    (void)X;
    return false;
  }
};

}  // namespace phase
