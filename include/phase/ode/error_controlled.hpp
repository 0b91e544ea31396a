#pragma once
/// \file
/// What phase::integrate needs from a method to control its step size: an error estimate for
/// each trial step and a continuous extension (dense output) over each accepted one. Explicit
/// embedded Runge–Kutta pairs and Rosenbrock methods both provide it; the driver and the
/// step-size controllers know only this interface.

#include <span>

#include "phase/ode/stepper.hpp"

namespace phase {

class ErrorControlledStepper : public Stepper {
 public:
  /// The exponent the controller uses: the lower of the orders of the solution and of the
  /// embedded solution (an error estimate of order q shrinks as h^(q+1)).
  virtual int errorOrder() const = 0;

  /// One trial step of size h from state x at time t: writes the candidate state at t + h to
  /// xNew and the local error estimate (solution minus embedded solution) to error. Only
  /// evaluates `system`; changes neither x nor the system. Nothing is kept until accept().
  virtual void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
                       std::span<double> xNew, std::span<double> error) = 0;

  /// The last attempt is accepted: keep what the next step may reuse (an FSAL stage) and what
  /// interpolate() needs for the interval [t, t + h] of that attempt.
  virtual void accept(const OdeSystem& system) = 0;

  /// The state at time tau inside the last accepted step, from the method's own continuous
  /// extension (or a cubic Hermite one where the method has none).
  virtual void interpolate(double tau, std::span<double> out) const = 0;
};

}  // namespace phase
