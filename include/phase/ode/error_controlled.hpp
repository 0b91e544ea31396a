#pragma once
/// \file
/// What phase::integrate needs from a method to control its step size: an error estimate for
/// each trial step and a continuous extension (dense output) over each accepted one. Explicit
/// embedded Runge–Kutta pairs and Rosenbrock methods both provide it; the driver and the
/// step-size controllers know only this interface.

#include <cmath>
#include <cstddef>
#include <optional>
#include <span>

#include "phase/ode/algebra.hpp"
#include "phase/ode/controller.hpp"
#include "phase/ode/reduction.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {

class ErrorControlledStepper : public Stepper {
 public:
  /// False for a method that runs on the same engine without an error estimate (rk4 is an
  /// ExplicitRungeKutta too): integrate() then takes fixed steps with it.
  virtual bool hasErrorEstimate() const { return true; }

  /// The exponent the controller uses: the lower of the orders of the solution and of the
  /// embedded solution (an error estimate of order q shrinks as h^(q+1)).
  virtual int errorOrder() const = 0;

  /// The controller this method runs with unless IntegrateOptions says otherwise (its
  /// reference code's defaults). Default: Hairer's DOPRI5 settings.
  virtual ControllerSettings controllerDefaults() const { return {}; }

  /// The controller integrate() runs this method with unless IntegrateOptions says otherwise:
  /// the one set by setController (makeStepper does, from the controller options), else
  /// controllerDefaults().
  ControllerSettings controller() const {
    return controller_ ? *controller_ : controllerDefaults();
  }
  void setController(const ControllerSettings& settings) { controller_ = settings; }

  /// The run's tolerances, given once by integrate() before the first attempt (atol empty:
  /// `atolScalar` for every component). For a method whose own iterations need them (the
  /// Newton tolerances and weights of radau5 and bdf); the default ignores them.
  virtual void setTolerances(double rtol, double atolScalar, std::span<const double> atol) {
    (void)rtol;
    (void)atolScalar;
    (void)atol;
  }

  /// One trial step of size h from state x at time t: writes the candidate state at t + h to
  /// xNew and the local error estimate (solution minus embedded solution) to error. Only
  /// evaluates `system`; changes neither x nor the system. Nothing is kept until accept().
  /// A method may reuse f(x, t) from the previous call when t is the same (a retry after a
  /// rejection) or from accept() (FSAL) when t is the accepted step's end: call reset() when
  /// x was changed in between.
  virtual void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
                       std::span<double> xNew, std::span<double> error) = 0;

  /// The scalar the controller compares with 1 after attempt(): by default the weighted RMS
  /// norm sqrt(mean((error_i / scale_i)^2)) with scale_i = atol_i + rtol max(|x_i|, |xNew_i|).
  /// A method with a combined estimate (dop853) overrides it. The mean is over the global
  /// dimension when the state is split among processes (reduction.hpp).
  virtual double errorNorm(std::span<const double> error, std::span<const double> scale) const {
    return weightedRmsNorm(error, scale);
  }

  /// The last attempt is accepted: keep what the next step may reuse (an FSAL stage) and what
  /// interpolate() needs for the interval [t, t + h] of that attempt.
  virtual void accept(const OdeSystem& system) = 0;

  /// Evaluates whatever the continuous extension of the last accepted step needs beyond the
  /// step itself (dop853's three extra stages); the driver calls it once per step before the
  /// first interpolate() of that step, and only when it needs output there. Default: nothing.
  virtual void prepareInterpolation(const OdeSystem& system) { (void)system; }

  /// The state at time tau inside the last accepted step, from the method's own continuous
  /// extension (or a cubic Hermite one where the method has none).
  virtual void interpolate(double tau, std::span<double> out) const = 0;

  /// Optional, for a method that chooses its own steps (a multistep method also chooses its
  /// order: bdf). The driver calls it after every attempt, after accept() when accepted, with
  /// the attempt's h and error norm (infinite when attempt threw a StepFailure or gave a
  /// non-finite result). A value is the next step (the driver still caps it at hmax and
  /// stretches it to t1); nullopt, the default, leaves the step to the controller.
  virtual std::optional<double> proposeStep(double h, double err, bool accepted) {
    (void)h;
    (void)err;
    (void)accepted;
    return std::nullopt;
  }
  /// True for a method whose proposeStep() always answers: the controller's options do not
  /// apply to it (the registry then offers none). Default false.
  virtual bool choosesOwnSteps() const { return false; }

 private:
  std::optional<ControllerSettings> controller_;
};

}  // namespace phase
