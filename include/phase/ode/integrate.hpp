#pragma once
/// \file
/// Drive a system from t0 to t1: `phase::integrate(system, t0, t1, options)`.

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "phase/ode/ode_system.hpp"

namespace phase {

/// Called with a time and the state at that time; X is only valid during the call.
using Observer = std::function<void(double t, std::span<const double> X)>;

struct IntegrateOptions {
  /// The method, by a name from stepperNames().
  std::string method = "rk4";
  /// Fixed step for a fixed-step method (required, > 0).
  double dt = 0;
  /// Relative and absolute tolerances of adaptive methods (> 0).
  double rtol = 1e-6;
  double atol = 1e-9;
  /// Largest step an adaptive method may take (> 0; default: no limit).
  double hmax = std::numeric_limits<double>::infinity();
  /// The integration fails once this many steps were taken without reaching t1.
  std::uint64_t maxSteps = 100'000'000;
  /// Times at which `observer` is called, ascending, inside [t0, t1]. They need not fall on
  /// step boundaries: the state there is interpolated, so output never shortens a step.
  /// Empty: the observer is called at t0 and after every step.
  std::vector<double> outputTimes;
  Observer observer;
};

enum class IntegrateStatus {
  finished,  ///< reached t1
  event,     ///< a terminal event stopped the integration at r.t
  failed,    ///< see r.message; the system holds the last good state, at r.t
};

struct IntegrateStats {
  std::uint64_t steps = 0;        ///< accepted steps
  std::uint64_t rejected = 0;     ///< rejected steps (adaptive methods)
  std::uint64_t evaluations = 0;  ///< evaluations of f made by the method
  /// Extra evaluations of f made only to interpolate output between steps (the cubic Hermite
  /// interpolant of methods without a continuous extension of their own needs f at both ends).
  std::uint64_t outputEvaluations = 0;
};

struct IntegrateResult {
  double t = 0;  ///< where the integration stopped
  IntegrateStatus status = IntegrateStatus::finished;
  std::string message;  ///< why it failed; empty otherwise
  IntegrateStats stats;
  bool ok() const { return status != IntegrateStatus::failed; }
};

/// Advances `system` from t0 to t1 (t1 >= t0) with `options.method`. The final state is in the
/// system. Bad options (unknown method, dt <= 0 for a fixed-step method, tolerances <= 0,
/// output times out of order or outside [t0, t1]) throw std::invalid_argument. A state that
/// becomes non-finite ends the run with status failed and the message
/// "diverged at t = ..., step ...: try a smaller step or another integrator".
IntegrateResult integrate(OdeSystem& system, double t0, double t1, const IntegrateOptions& options);

}  // namespace phase
