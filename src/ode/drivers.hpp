#pragma once
// Private to src/ode: the integration loops behind phase::integrate, and what they share.

#include <string>

#include "phase/ode/error_controlled.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"

namespace phase::detail {

/// Walks options.outputTimes (or every step when there are none) as a driver advances.
class OutputSchedule {
 public:
  OutputSchedule(const IntegrateOptions& options) : options_(options) {}
  bool active() const { return static_cast<bool>(options_.observer); }
  bool everyStep() const { return options_.outputTimes.empty(); }
  /// True while a requested output time t_out <= t remains.
  bool due(double t) const {
    return next_ < options_.outputTimes.size() && options_.outputTimes[next_] <= t;
  }
  double nextTime() const { return options_.outputTimes[next_]; }
  void emit(double t, std::span<const double> X) {
    options_.observer(t, X);
    if (!everyStep()) ++next_;
  }

 private:
  const IntegrateOptions& options_;
  std::size_t next_ = 0;
};

/// Error-controlled steps of `stepper` with options.rtol/atol, dense output and events.
IntegrateResult integrateAdaptive(OdeSystem& system, ErrorControlledStepper& stepper, double t0,
                                  double t1, const IntegrateOptions& options);

/// Fixed steps of options.dt with `stepper`, the last one shortened to end on t1.
IntegrateResult integrateFixed(OdeSystem& system, Stepper& stepper, double t0, double t1,
                               const IntegrateOptions& options);

}  // namespace phase::detail
