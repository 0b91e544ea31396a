#include "phase/ode/integrate.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "drivers.hpp"
#include "phase/ode/auto_switching.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/reduction.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {
namespace {

void validate(double t0, double t1, const IntegrateOptions& o) {
  if (!std::isfinite(t0) || !std::isfinite(t1)) {
    throw std::invalid_argument("integrate: t0 and t1 must be finite");
  }
  if (t1 < t0) throw std::invalid_argument("integrate: t1 must not be before t0");
  if (!(o.rtol > 0) || !std::isfinite(o.rtol)) {
    throw std::invalid_argument("integrate: rtol must be positive and finite");
  }
  if (!(o.atol > 0) || !std::isfinite(o.atol)) {
    throw std::invalid_argument("integrate: atol must be positive and finite");
  }
  if (!(o.hmax > 0)) throw std::invalid_argument("integrate: hmax must be positive");
  for (double a : o.atolPerComponent) {
    if (!(a > 0) || !std::isfinite(a)) {
      throw std::invalid_argument("integrate: every atolPerComponent value must be positive");
    }
  }
  for (const auto& e : o.events) {
    if (!e.g) throw std::invalid_argument("integrate: an event has no function g");
    if (!(e.tolerance > 0)) throw std::invalid_argument("integrate: event tolerance must be > 0");
  }
  double previous = t0;
  for (double t : o.outputTimes) {
    if (!(t >= previous) || t > t1) {
      throw std::invalid_argument("integrate: output times must be ascending and inside [t0, t1]");
    }
    previous = t;
  }
}

IntegrateResult withSolverWork(IntegrateResult result, const Stepper& stepper) {
  recordSolverWork(stepper, result.stats);
  return result;
}

}  // namespace

void recordSolverWork(const Stepper& stepper, IntegrateStats& stats) {
  if (const auto* counting = dynamic_cast<const CountsSolverWork*>(&stepper)) {
    const SolverCounters& c = counting->solverCounters();
    stats.jacobians = c.jacobians;
    stats.factorizations = c.factorizations;
    stats.reducedFactorizations = c.reducedFactorizations;
    stats.linearIterations = c.linearIterations;
    stats.newtonIterations = c.newtonIterations;
    stats.convergenceFailures = c.convergenceFailures;
  }
  if (const auto* switching = dynamic_cast<const SwitchesMethods*>(&stepper)) {
    stats.switches = switching->switching().switches;
    stats.stiffSteps = switching->switching().stiffSteps;
    stats.stiffTime = switching->switching().stiffTime;
  }
}

std::string divergenceMessage(double t, std::uint64_t step) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer,
                "diverged at t = %.6g, step %llu: try a smaller step or another integrator", t,
                static_cast<unsigned long long>(step));
  return buffer;
}

IntegrateFailure integrateFailureOf(StepFailureKind kind) {
  switch (kind) {
    case StepFailureKind::newton:
      return IntegrateFailure::newtonFailed;
    case StepFailureKind::singularMatrix:
      return IntegrateFailure::singularMatrix;
    case StepFailureKind::other:
    case StepFailureKind::linearSolver:
      break;
  }
  return IntegrateFailure::solverFailed;
}

std::string_view toString(IntegrateFailure failure) {
  switch (failure) {
    case IntegrateFailure::none:
      return "none";
    case IntegrateFailure::diverged:
      return "diverged";
    case IntegrateFailure::stepTooSmall:
      return "step_too_small";
    case IntegrateFailure::tooManySteps:
      return "too_many_steps";
    case IntegrateFailure::solverFailed:
      return "solver_failed";
    case IntegrateFailure::newtonFailed:
      return "newton_failed";
    case IntegrateFailure::singularMatrix:
      return "singular_matrix";
  }
  return "unknown";
}

IntegrateResult integrate(OdeSystem& system, Stepper& stepper, double t0, double t1,
                          const IntegrateOptions& options) {
  validate(t0, t1, options);
  // A system split among processes sums its reductions over them for the whole run.
  const ReductionScope reductions(dynamic_cast<const Reduction*>(&system));
  const std::string name(stepper.name());
  auto* controlled = dynamic_cast<ErrorControlledStepper*>(&stepper);
  if (options.adaptive && controlled != nullptr && controlled->hasErrorEstimate()) {
    if (!(options.dt >= 0) || !std::isfinite(options.dt)) {
      throw std::invalid_argument("integrate: dt must be 0 (automatic) or a positive first step");
    }
    return withSolverWork(detail::integrateAdaptive(system, *controlled, t0, t1, options), stepper);
  }
  if (!options.events.empty()) {
    throw std::invalid_argument("integrate: events need an adaptive method ('" + name +
                                "' takes fixed steps)");
  }
  if (!(options.dt > 0) || !std::isfinite(options.dt)) {
    throw std::invalid_argument("integrate: method '" + name + "' takes a fixed step: set dt > 0");
  }
  return withSolverWork(detail::integrateFixed(system, stepper, t0, t1, options), stepper);
}

IntegrateResult integrate(OdeSystem& system, double t0, double t1,
                          const IntegrateOptions& options) {
  auto stepper = makeStepper(options.method);
  return integrate(system, *stepper, t0, t1, options);
}

}  // namespace phase
