#include <cmath>
#include <vector>

#include "drivers.hpp"
#include "phase/ode/algebra.hpp"
#include "phase/ode/hermite.hpp"
#include "phase/ode/implicit.hpp"

namespace phase::detail {

IntegrateResult integrateFixed(OdeSystem& system, Stepper& stepper, double t0, double t1,
                               const IntegrateOptions& options) {
  IntegrateResult result;
  result.t = t0;
  OutputSchedule output(options);
  const std::uint64_t evaluationsBefore = stepper.evaluations();
  std::uint64_t outputEvaluations = 0;

  std::size_t n = system.dimension();
  std::vector<double> before(n), after(n), fBefore(n), fAfter(n), dense(n);
  system.getState(before);
  if (output.active()) {
    if (output.everyStep()) output.emit(t0, before);
    while (output.due(t0))
      output.emit(output.nextTime(), before);
  }

  // Step k starts at t0 + k*dt (not a running sum, so no drift in t); the last step is
  // shortened to end exactly on t1.
  const double span = t1 - t0;
  const auto steps = static_cast<std::uint64_t>(std::ceil(span / options.dt * (1 - 1e-12)));
  for (std::uint64_t k = 0; k < steps; ++k) {
    if (k >= options.maxSteps) {
      result.status = IntegrateStatus::failed;
      result.message = "too many steps: maxSteps = " + std::to_string(options.maxSteps) +
                       " reached at t = " + std::to_string(result.t);
      break;
    }
    const double tBegin = t0 + static_cast<double>(k) * options.dt;
    const double tEnd = (k + 1 == steps) ? t1 : t0 + static_cast<double>(k + 1) * options.dt;
    if (system.dimension() != n) {  // particles were born or removed since the last step
      n = system.dimension();
      for (auto* v : {&before, &after, &fBefore, &fAfter, &dense})
        v->resize(n);
      system.getState(before);
    }
    try {
      stepper.step(system, tBegin, tEnd - tBegin);
    } catch (const NewtonFailure& e) {  // the stepper left the state as it was
      result.status = IntegrateStatus::failed;
      result.message = e.what();
      break;
    }
    system.getState(after);
    if (!allFinite(after)) {
      system.setState(before);  // leave the user the last good state
      result.status = IntegrateStatus::failed;
      result.message = divergenceMessage(tEnd, k + 1);
      break;
    }
    ++result.stats.steps;
    result.t = tEnd;
    if (output.active()) {
      if (output.everyStep()) {
        output.emit(tEnd, after);
      } else if (output.due(tEnd)) {
        // Output times inside the step come from the cubic Hermite interpolant, which needs f
        // at both ends; an output time on the step's end is the state itself.
        bool haveSlopes = false;
        while (output.due(tEnd)) {
          const double tOut = output.nextTime();
          if (tEnd - tOut <= 1e-12 * std::max(1.0, std::abs(tEnd))) {
            output.emit(tOut, after);
            continue;
          }
          if (!haveSlopes) {
            system.evaluateDerivatives(before, tBegin, fBefore);
            system.evaluateDerivatives(after, tEnd, fAfter);
            outputEvaluations += 2;
            haveSlopes = true;
          }
          hermiteInterpolate(tBegin, before, fBefore, tEnd, after, fAfter, tOut, dense);
          output.emit(tOut, dense);
        }
      }
    }
    std::swap(before, after);
  }
  result.stats.evaluations = stepper.evaluations() - evaluationsBefore;
  result.stats.outputEvaluations = outputEvaluations;
  return result;
}

}  // namespace phase::detail
