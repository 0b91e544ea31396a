// The one fixed-step loop: integrate() with a fixed step, and through it the scene runner (with
// colliders and emitters as the between-steps hook) and the viewer.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "drivers.hpp"
#include "phase/ode/algebra.hpp"
#include "phase/ode/hermite.hpp"
#include "phase/ode/number_format.hpp"

namespace phase::detail {
namespace {

/// An interval filled with `steps` steps of length h, the last one ending exactly on `end`.
struct Segment {
  double start, end, h;
  std::uint64_t steps;
};

/// Steps of dt from t0 over [t0, t1]; or, when steps end on output times, each interval between
/// output times filled with whole steps of at most dt.
std::vector<Segment> segments(double t0, double t1, const IntegrateOptions& options) {
  std::vector<double> ends;
  if (options.stepsEndOnOutputTimes) {
    for (double t : options.outputTimes) {
      if (t > (ends.empty() ? t0 : ends.back())) ends.push_back(t);
    }
  }
  if (ends.empty() || ends.back() < t1) ends.push_back(t1);
  std::vector<Segment> all;
  double start = t0;
  for (double end : ends) {
    const double span = end - start;
    const auto steps = static_cast<std::uint64_t>(std::ceil(span / options.dt * (1 - 1e-12)));
    const double h = options.stepsEndOnOutputTimes ? span / static_cast<double>(steps) : options.dt;
    if (steps > 0) all.push_back({start, end, h, steps});
    start = end;
  }
  return all;
}

}  // namespace

IntegrateResult integrateFixed(OdeSystem& system, Stepper& stepper, double t0, double t1,
                               const IntegrateOptions& options) {
  IntegrateResult result;
  result.t = t0;
  OutputSchedule output(options);
  const std::uint64_t evaluationsBefore = stepper.evaluations();
  std::uint64_t outputEvaluations = 0;

  std::size_t n = system.dimension();
  std::vector<double> before(n), after(n), fBefore(n), fAfter(n), dense(n);
  const auto resize = [&] {
    n = system.dimension();
    for (auto* v : {&before, &after, &fBefore, &fAfter, &dense})
      v->resize(n);
  };
  system.getState(before);
  if (output.active()) {
    if (output.everyStep()) output.emit(t0, before);
    while (output.due(t0))
      output.emit(output.nextTime(), before);
  }
  const auto fail = [&](IntegrateFailure why, std::string message) {
    result.status = IntegrateStatus::failed;
    result.failure = why;
    result.message = std::move(message);
  };

  // The step from tBegin to tEnd; where the method's Newton iteration fails on it, its two
  // halves, and so on down to 2^maxStepSplits pieces (the between-steps hook and the output
  // still see only whole steps).
  std::function<void(double, double, int)> advance = [&](double tBegin, double tEnd, int depth) {
    try {
      stepper.step(system, tBegin, tEnd - tBegin);
      if (depth > 0) ++result.stats.splitPieces;
    } catch (const StepFailure& e) {
      if (e.kind() != StepFailureKind::newton || depth >= options.maxStepSplits) throw;
      if (depth == 0) ++result.stats.splitSteps;
      const double middle = tBegin + 0.5 * (tEnd - tBegin);
      advance(tBegin, middle, depth + 1);
      advance(middle, tEnd, depth + 1);
      result.stats.deepestSplit = std::max(result.stats.deepestSplit, depth + 1);
    }
  };

  // One step from tBegin to tEnd, with its output and the hook; false when the run must stop.
  std::uint64_t taken = 0;
  const auto step = [&](double tBegin, double tEnd) {
    if (taken >= options.maxSteps) {
      fail(IntegrateFailure::tooManySteps,
           "too many steps: maxSteps = " + std::to_string(options.maxSteps) +
               " reached at t = " + formatNumber(result.t));
      return false;
    }
    if (system.dimension() != n) {  // changed from outside since the last step
      resize();
      system.getState(before);
    }
    const std::uint64_t splitBefore = result.stats.splitSteps;
    try {
      advance(tBegin, tEnd, 0);
    } catch (const StepFailure& e) {
      // The stepper left the state as it was; a failed piece leaves it where the piece began.
      system.setState(before);
      std::string message = e.what();
      if (result.stats.splitSteps != splitBefore) {
        message += " (in a piece of the step from t = " + formatNumber(tBegin) + " to " +
                   formatNumber(tEnd) + ", which was halved up to " +
                   std::to_string(options.maxStepSplits) + " times where Newton failed)";
      }
      fail(integrateFailureOf(e.kind()), std::move(message));
      return false;
    }
    system.getState(after);
    if (!allFinite(after)) {
      system.setState(before);  // leave the user the last good state
      fail(IntegrateFailure::diverged, divergenceMessage(tEnd, taken + 1));
      return false;
    }
    ++taken;
    ++result.stats.steps;
    result.t = tEnd;
    // Output inside the step comes from the cubic Hermite interpolant, which needs f at both
    // ends; output on the step's end is the state itself, after the hook acted.
    const auto onEnd = [&](double t) { return tEnd - t <= 1e-12 * std::max(1.0, std::abs(tEnd)); };
    if (output.active() && !output.everyStep()) {
      bool haveSlopes = false;
      while (output.due(tEnd) && !onEnd(output.nextTime())) {
        if (!haveSlopes) {
          system.evaluateDerivatives(before, tBegin, fBefore);
          system.evaluateDerivatives(after, tEnd, fAfter);
          outputEvaluations += 2;
          haveSlopes = true;
        }
        hermiteInterpolate(tBegin, before, fBefore, tEnd, after, fAfter, output.nextTime(), dense);
        output.emit(output.nextTime(), dense);
      }
    }
    if (options.betweenSteps && options.betweenSteps(tBegin, tEnd)) {
      stepper.reset();
      if (system.dimension() != n) resize();
      system.getState(after);
    }
    if (output.active()) {
      if (output.everyStep()) output.emit(tEnd, after);
      while (output.due(tEnd))
        output.emit(output.nextTime(), after);
    }
    std::swap(before, after);
    return true;
  };

  // Step k of a segment starts at start + k*h (not a running sum, so no drift in t); its last
  // step ends exactly on the segment's end.
  for (const Segment& s : segments(t0, t1, options)) {
    bool going = true;
    for (std::uint64_t k = 0; going && k < s.steps; ++k) {
      const double tBegin = s.start + static_cast<double>(k) * s.h;
      const double tEnd = (k + 1 == s.steps) ? s.end : s.start + static_cast<double>(k + 1) * s.h;
      going = step(tBegin, tEnd);
    }
    if (!going) break;
  }
  result.stats.evaluations = stepper.evaluations() - evaluationsBefore;
  result.stats.outputEvaluations = outputEvaluations;
  return result;
}

}  // namespace phase::detail
