// The adaptive loop behind phase::integrate: error-controlled steps as in Hairer's DOPRI5 and
// DOP853 codes (HNW I, section II.4), output from the dense output, events located on it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "drivers.hpp"
#include "phase/ode/algebra.hpp"
#include "phase/ode/auto_switching.hpp"
#include "phase/ode/controller.hpp"
#include "phase/ode/number_format.hpp"
#include "phase/ode/reduction.hpp"
#include "root_finding.hpp"

namespace phase::detail {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

std::string tooSmallMessage(double t, double h) {
  char buffer[320];
  std::snprintf(buffer, sizeof buffer,
                "step size h = %.3g at t = %.17g is below the resolution of t: the solution "
                "may be singular there, or the problem stiff (try a stiff method, auto, or looser "
                "tolerances)",
                h, t);
  return buffer;
}

/// The method's default controller with whatever the options set explicitly.
ControllerSettings controllerSettings(ControllerSettings settings, const IntegrateOptions& o) {
  if (o.controller && *o.controller != settings.kind) {
    settings.kind = *o.controller;
    settings.beta = ControllerSettings{}.beta;
  }
  if (o.controllerLimits) settings.limits = *o.controllerLimits;
  return settings;
}

class AdaptiveRun {
 public:
  AdaptiveRun(OdeSystem& system, ErrorControlledStepper& stepper, const IntegrateOptions& o)
      : system_(system),
        stepper_(stepper),
        o_(o),
        output_(o),
        controller_(makeController(controllerSettings(stepper.controller(), o))),
        q_(stepper.errorOrder()),
        switching_(dynamic_cast<const SwitchesMethods*>(&stepper)),
        gOld_(o.events.size()),
        gNew_(o.events.size()),
        ignoreUntil_(o.events.size(), -std::numeric_limits<double>::infinity()) {}

  IntegrateResult run(double t0, double t1);

 private:
  void resize(std::size_t n) {
    n_ = n;
    for (auto* v : {&x_, &xNew_, &error_, &scale_, &dense_, &xEvent_, &f0_, &f1_})
      v->assign(n, 0.0);
  }
  double atol(std::size_t i) const {
    return o_.atolPerComponent.empty() ? o_.atol : o_.atolPerComponent[i];
  }
  /// The system's dimension changed (particles born or removed, by an event's action or
  /// between steps): restart from its state with fresh buffers and no controller history.
  /// False (status failed) when per-component tolerances no longer fit.
  bool adoptNewDimension();
  double initialStep(double t0, double t1);
  /// Output times in (t, tEnd] (or the step end, every step) from the last accepted step:
  /// due up to tEnd: inside the step from the dense output, at tEnd xEnd (unless
  /// holdEnd); with output on every step, tEnd itself when includeEnd.
  void emitUpTo(double tEnd, std::span<const double> xEnd, bool includeEnd, bool holdEnd = false);
  void prepareDense();
  void evaluateEvents(double t, std::span<const double> X, std::vector<double>& g) const;
  /// Looks for event roots inside the accepted step [t, tNew]; records them. Returns true when
  /// the run must stop (terminal) or restart (an action changed the state) at tEvent_.
  bool handleEvents(double t, double tNew);

  OdeSystem& system_;
  ErrorControlledStepper& stepper_;
  const IntegrateOptions& o_;
  OutputSchedule output_;
  std::unique_ptr<StepSizeController> controller_;
  int q_;
  const SwitchesMethods* switching_;  // auto: restart the controller when it switches method
  std::uint64_t switchesSeen_ = 0;
  std::size_t n_ = 0;
  std::vector<double> x_, xNew_, error_, scale_, dense_, f0_, f1_;
  std::vector<double> xEvent_;  // the state at the event that stopped the step
  std::vector<double> gOld_, gNew_, ignoreUntil_;
  IntegrateResult result_;
  bool denseReady_ = false;
  std::uint64_t outputEvaluations_ = 0;
  // Set by handleEvents when it stops the step:
  double tEvent_ = 0;
  bool terminal_ = false;
};

double AdaptiveRun::initialStep(double t0, double t1) {
  // Hairer's HINIT: a step for which the explicit Euler step would be accurate to 1%, then
  // corrected by an estimate of the second derivative. Two evaluations of f.
  system_.evaluateDerivatives(x_, t0, f0_);
  double dnf = 0, dny = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const double sk = atol(i) + o_.rtol * std::abs(x_[i]);
    dnf += (f0_[i] / sk) * (f0_[i] / sk);
    dny += (x_[i] / sk) * (x_[i] / sk);
  }
  double norms[2] = {dnf, dny};  // over all processes when the state is split
  globalSums(norms);
  dnf = norms[0];
  dny = norms[1];
  double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
  h = std::min({h, o_.hmax, t1 - t0});
  for (std::size_t i = 0; i < n_; ++i)
    xNew_[i] = x_[i] + h * f0_[i];
  system_.evaluateDerivatives(xNew_, t0 + h, f1_);
  double der2 = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    const double sk = atol(i) + o_.rtol * std::abs(x_[i]);
    der2 += ((f1_[i] - f0_[i]) / sk) * ((f1_[i] - f0_[i]) / sk);
  }
  der2 = globalSum(der2);
  der2 = std::sqrt(der2) / h;
  const double der12 = std::max(der2, std::sqrt(dnf));
  const double h1 =
      der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 1.0 / stepper_.order());
  result_.stats.evaluations += 2;
  return std::min({100 * h, h1, o_.hmax});
}

bool AdaptiveRun::adoptNewDimension() {
  const std::size_t n = system_.dimension();
  if (!o_.atolPerComponent.empty() && o_.atolPerComponent.size() != n) {
    result_.status = IntegrateStatus::failed;
    result_.failure = IntegrateFailure::solverFailed;
    result_.message = "the system's dimension changed to " + std::to_string(n) +
                      " at t = " + formatNumber(result_.t) + ", but atolPerComponent has " +
                      std::to_string(o_.atolPerComponent.size()) + " values";
    return false;
  }
  resize(n);
  system_.getState(x_);
  stepper_.reset();
  controller_->reset();
  return true;
}

void AdaptiveRun::prepareDense() {
  if (denseReady_) return;
  const std::uint64_t before = stepper_.evaluations();
  stepper_.prepareInterpolation(system_);
  outputEvaluations_ += stepper_.evaluations() - before;
  denseReady_ = true;
}

void AdaptiveRun::emitUpTo(double tEnd, std::span<const double> xEnd, bool includeEnd,
                           bool holdEnd) {
  if (!output_.active()) return;
  if (output_.everyStep()) {
    if (includeEnd) output_.emit(tEnd, xEnd);
    return;
  }
  while (output_.due(tEnd)) {
    const double tOut = output_.nextTime();
    if (tOut == tEnd) {
      if (holdEnd) return;
      output_.emit(tOut, xEnd);
      continue;
    }
    prepareDense();
    stepper_.interpolate(tOut, dense_);
    output_.emit(tOut, dense_);
  }
}

void AdaptiveRun::evaluateEvents(double t, std::span<const double> X,
                                 std::vector<double>& g) const {
  for (std::size_t i = 0; i < o_.events.size(); ++i)
    g[i] = o_.events[i].g(t, X);
}

bool AdaptiveRun::handleEvents(double t, double tNew) {
  if (o_.events.empty()) return false;
  evaluateEvents(tNew, xNew_, gNew_);
  // Each event with a sign change of its kind is located; the earliest terminal one or one
  // with an action ends the step there, and only events up to it count.
  double stopAt = std::numeric_limits<double>::infinity();
  std::size_t stopper = 0;
  const std::size_t firstHit = result_.events.size();
  for (std::size_t i = 0; i < o_.events.size(); ++i) {
    const Event& e = o_.events[i];
    const double a = gOld_[i], b = gNew_[i];
    const bool rising = a < 0 && b >= 0, falling = a > 0 && b <= 0;
    const bool crosses = e.direction == EventDirection::rising    ? rising
                         : e.direction == EventDirection::falling ? falling
                                                                  : (rising || falling);
    if (!crosses) continue;
    prepareDense();
    const double tol = e.tolerance * std::max(1.0, std::abs(tNew));
    const auto phi = [&](double tau) {
      stepper_.interpolate(tau, dense_);
      return e.g(tau, dense_);
    };
    const double root = illinois(phi, t, a, tNew, b, tol);
    if (root <= ignoreUntil_[i]) continue;  // the event that restarted this step, again
    result_.events.push_back({i, root});
    if ((e.terminal || e.action) && root < stopAt) {
      stopAt = root;
      stopper = i;
    }
  }
  if (result_.events.size() > firstHit) {
    std::sort(result_.events.begin() + static_cast<std::ptrdiff_t>(firstHit), result_.events.end(),
              [](const EventHit& l, const EventHit& r) { return l.t < r.t; });
  }
  if (!std::isfinite(stopAt)) return false;
  // Events after the one that stops the step never happened.
  while (result_.events.size() > firstHit && result_.events.back().t > stopAt)
    result_.events.pop_back();
  tEvent_ = stopAt;
  terminal_ = o_.events[stopper].terminal;
  stepper_.interpolate(stopAt, xEvent_);
  emitUpTo(stopAt, xEvent_, true);  // the state just before any action
  if (o_.events[stopper].action) {
    system_.setState(xEvent_);  // the action may change the system itself (a new particle)
    o_.events[stopper].action(stopAt, xEvent_);
    // A crossing that the action leaves in place must not fire again at once.
    ignoreUntil_[stopper] =
        stopAt + 4 * o_.events[stopper].tolerance * std::max(1.0, std::abs(stopAt));
  }
  return true;
}

IntegrateResult AdaptiveRun::run(double t0, double t1) {
  result_.t = t0;
  const std::uint64_t evaluationsBefore = stepper_.evaluations();
  resize(system_.dimension());
  if (!o_.atolPerComponent.empty() && o_.atolPerComponent.size() != n_) {
    throw std::invalid_argument("integrate: atolPerComponent has " +
                                std::to_string(o_.atolPerComponent.size()) +
                                " values, the system's dimension is " + std::to_string(n_));
  }
  system_.getState(x_);
  stepper_.reset();
  stepper_.setTolerances(o_.rtol, o_.atol, o_.atolPerComponent);
  if (output_.active()) {
    if (output_.everyStep()) output_.emit(t0, x_);
    while (output_.due(t0))
      output_.emit(output_.nextTime(), x_);
  }
  evaluateEvents(t0, x_, gOld_);

  double t = t0;
  int failuresInARow = 0;  // StepFailures since the last completed attempt
  double h = t1 > t0 ? (o_.dt > 0 ? std::min({o_.dt, o_.hmax}) : initialStep(t0, t1)) : 0.0;
  while (t < t1) {
    if (result_.stats.steps >= o_.maxSteps) {
      result_.status = IntegrateStatus::failed;
      result_.failure = IntegrateFailure::tooManySteps;
      result_.message = "too many steps: maxSteps = " + std::to_string(o_.maxSteps) +
                        " reached at t = " + formatNumber(t) +
                        " (raise maxSteps, loosen the tolerances or try a stiff method or auto)";
      break;
    }
    if (system_.dimension() != n_ && !adoptNewDimension()) break;
    // The last step ends exactly on t1; a step that would leave a sliver is stretched to it.
    const bool last = t + 1.01 * h >= t1;
    if (last) h = t1 - t;
    if (!(h > 10 * kEps * std::abs(t)) || t + h == t) {
      result_.status = IntegrateStatus::failed;
      result_.failure = IntegrateFailure::stepTooSmall;
      result_.message = tooSmallMessage(t, h);
      break;
    }
    bool attempted = true;
    try {
      stepper_.attempt(system_, t, x_, h, xNew_, error_);
      failuresInARow = 0;
    } catch (const StepFailure& e) {  // e.g. Newton did not converge: retry with a smaller h
      attempted = false;
      if (++failuresInARow >= kMaxConsecutiveStepFailures) {
        result_.status = IntegrateStatus::failed;
        result_.failure = integrateFailureOf(e.kind());
        result_.message = std::string(e.what()) + " [" +
                          std::to_string(kMaxConsecutiveStepFailures) +
                          " failed attempts in a row at t = " + formatNumber(t) +
                          ", the last with h = " + formatNumber(h) + "]";
        break;
      }
    }
    double err = std::numeric_limits<double>::infinity();
    if (attempted && allFinite(xNew_) && allFinite(error_)) {
      for (std::size_t i = 0; i < n_; ++i)
        scale_[i] = atol(i) + o_.rtol * std::max(std::abs(x_[i]), std::abs(xNew_[i]));
      err = stepper_.errorNorm(error_, scale_);
    }
    if (!(err <= 1)) {  // rejected (a non-finite attempt too: shrink as far as allowed)
      ++result_.stats.rejected;
      if (const auto proposal = stepper_.proposeStep(h, err, false)) {
        h = *proposal;  // a method that chooses its own steps (bdf)
      } else {
        h *= std::isfinite(err) ? controller_->rejected(err, q_) : controller_->limits().minFactor;
      }
      continue;
    }
    stepper_.accept(system_);
    denseReady_ = false;
    if (switching_ != nullptr && switching_->switching().switches != switchesSeen_) {
      // The next step is the other method's: its order and controller (this allocates, once
      // per switch).
      switchesSeen_ = switching_->switching().switches;
      q_ = stepper_.errorOrder();
      controller_ = makeController(controllerSettings(stepper_.controller(), o_));
    }
    ++result_.stats.steps;
    const double tNew = last ? t1 : t + h;
    if (handleEvents(t, tNew)) {
      result_.t = tEvent_;
      if (terminal_) {
        std::copy(xEvent_.begin(), xEvent_.end(), x_.begin());
        result_.status = IntegrateStatus::event;
        break;
      }
      // Restart from the event's (changed) state: nothing carries over from before it.
      t = tEvent_;
      stepper_.reset();
      if (system_.dimension() == n_) {
        std::copy(xEvent_.begin(), xEvent_.end(), x_.begin());
        system_.setState(x_);
      } else if (!adoptNewDimension()) {
        break;
      }
      evaluateEvents(t, x_, gOld_);
      continue;
    }
    // With a between-steps hook, output on the step's end waits for what the hook does.
    const bool hook = static_cast<bool>(o_.betweenSteps);
    emitUpTo(tNew, xNew_, !hook, hook);
    const double tStart = t;
    std::swap(x_, xNew_);
    std::swap(gOld_, gNew_);
    t = tNew;
    result_.t = t;
    system_.setState(x_);
    if (const auto proposal = stepper_.proposeStep(h, err, true)) {
      h = std::min(*proposal, o_.hmax);
    } else {
      h = std::min(h * controller_->accepted(err, q_), o_.hmax);
    }
    if (hook) {
      if (o_.betweenSteps(tStart, t)) {
        // Changed from outside: restart from the system's state, as after an event's action.
        stepper_.reset();
        if (system_.dimension() != n_) {
          if (!adoptNewDimension()) break;
        } else {
          system_.getState(x_);
        }
        evaluateEvents(t, x_, gOld_);
      }
      emitUpTo(t, x_, true);
    }
  }
  // (A run that failed on a changed dimension leaves the system's own state.)
  if (x_.size() == system_.dimension()) system_.setState(x_);
  result_.stats.evaluations += stepper_.evaluations() - evaluationsBefore - outputEvaluations_;
  result_.stats.outputEvaluations = outputEvaluations_;
  return std::move(result_);
}

}  // namespace

IntegrateResult integrateAdaptive(OdeSystem& system, ErrorControlledStepper& stepper, double t0,
                                  double t1, const IntegrateOptions& options) {
  AdaptiveRun run(system, stepper, options);
  return run.run(t0, t1);
}

}  // namespace phase::detail
