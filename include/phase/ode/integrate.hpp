#pragma once
/// \file
/// Drive a system from t0 to t1: `phase::integrate(system, t0, t1, options)`.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "phase/ode/controller.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {

/// Called with a time and the state at that time; X is only valid during the call.
using Observer = std::function<void(double t, std::span<const double> X)>;

/// Which sign changes of an event function count.
enum class EventDirection {
  rising,   ///< g goes from negative to zero or positive
  falling,  ///< g goes from positive to zero or negative
  both,
};

/// A zero of g(t, X) that integrate() locates on the dense output of an adaptive method.
struct Event {
  /// The event function; its zero crossings are the events. Evaluated once per step and a
  /// few times more (on the interpolant) inside a step where its sign changes.
  std::function<double(double t, std::span<const double> X)> g;
  EventDirection direction = EventDirection::both;
  /// Stop the integration at the event (status event, r.t = its time).
  bool terminal = false;
  /// Optional: changes the state at the event (a bounce); the integration then restarts from
  /// the changed state, with nothing carried over from before it. During the call the system
  /// holds the state at the event, so the action may also change the system itself (add or
  /// remove particles): when its dimension changed, the run restarts from the system's state
  /// (changes to X are then ignored) and the new dimension.
  std::function<void(double t, std::span<double> X)> action;
  /// The event time is located to within this many seconds (times max(1, |t|)); > 0.
  double tolerance = 1e-12;
};

/// An event that happened: which one (index into IntegrateOptions::events) and when.
struct EventHit {
  std::size_t index = 0;
  double t = 0;
};

struct IntegrateOptions {
  /// The method, by a name from stepperNames(). An adaptive one (StepperInfo::adaptive)
  /// controls its step size unless `adaptive` is false.
  std::string method{kDefaultIntegrator};
  /// Fixed-step methods (or adaptive ones with adaptive = false): the step, required, > 0.
  /// Adaptive methods: the first step; 0 = chosen automatically (Hairer's algorithm).
  double dt = 0;
  /// false: an adaptive method takes fixed steps of dt, as any other method.
  bool adaptive = true;
  /// Tolerances of adaptive methods (> 0): the weighted RMS norm of each step's error
  /// estimate, with weights 1 / (atol_i + rtol max(|x_i|, |x_new_i|)), must stay <= 1.
  double rtol = 1e-6;
  double atol = 1e-9;
  /// Per-component absolute tolerances (dimension() values, each > 0); empty = atol for all.
  std::vector<double> atolPerComponent;
  /// Largest step an adaptive method may take (> 0; default: no limit).
  double hmax = std::numeric_limits<double>::infinity();
  /// The integration fails once this many steps were taken without reaching t1.
  std::uint64_t maxSteps = 100'000'000;
  /// The step-size controller of adaptive methods. Unset: the method's own default, that of
  /// its reference code (ErrorControlledStepper::controllerDefaults; PI with beta = 0.04 for
  /// dopri5, I for dop853; docs/adaptive.md lists them all). Set, it wins; PI then takes the
  /// method's beta where its default is PI, else 0.04.
  std::optional<ControllerKind> controller;
  /// The controller's safety factor and bounds on the step ratio. Unset: the method's own
  /// (dopri5: 0.9 and [0.2, 10]; dop853: 0.9 and [1/3, 6]).
  std::optional<ControllerLimits> controllerLimits;
  /// Times at which `observer` is called, ascending, inside [t0, t1]. They need not fall on
  /// step boundaries: the state there is interpolated, so output never shortens a step.
  /// Empty: the observer is called at t0 and after every step.
  std::vector<double> outputTimes;
  Observer observer;
  /// Event functions (adaptive methods only), see Event.
  std::vector<Event> events;
  /// Called after every accepted step, with the step's start and end, once the new state is in
  /// the system and the output up to the step's end (exclusive) was given. It may change the
  /// system: move particles (colliders), add or remove them (emitters). It returns true when it
  /// changed anything: the driver then reads the state (and dimension) again and resets the
  /// stepper, whose history no longer fits. Output at the step's end shows the changed state.
  std::function<bool(double tBegin, double tEnd)> betweenSteps;
  /// Fixed steps only. false: steps of exactly dt from t0 (the last one shortened to end on
  /// t1), output between them interpolated. true: each interval between consecutive output
  /// times is filled with whole steps of equal length, at most dt, so every output time is a
  /// step's end and is never interpolated (what betweenSteps that changes the state needs).
  bool stepsEndOnOutputTimes = false;
  /// Fixed steps only: a step on which the method's Newton iteration fails is taken as two
  /// halves instead, each of them split again where it fails, down to 2^maxStepSplits pieces
  /// (the between-steps hook and the output still act only at the ends of whole steps).
  /// 0: the run fails at the first such step.
  int maxStepSplits = kDefaultMaxStepSplits;
};

/// Why a run failed (IntegrateResult::failure); r.message says it in words.
enum class IntegrateFailure {
  none,            ///< the run did not fail
  diverged,        ///< the state became non-finite (fixed steps); the last good state is kept
  stepTooSmall,    ///< an adaptive step fell below the resolution of t: a stiff problem, or a
                   ///< singularity
  tooManySteps,    ///< maxSteps steps were taken without reaching t1
  solverFailed,    ///< the method could not complete a step for a reason not named below (an
                   ///< iterative linear solver did not converge), or the run could not go on
                   ///< (tolerances that no longer fit)
  newtonFailed,    ///< Newton's iteration did not converge: at a fixed step, or at an adaptive
                   ///< one kMaxConsecutiveStepFailures times in a row, each with a smaller step
  singularMatrix,  ///< the iteration matrix (I - gamma h J and the like) was singular, as above
};

/// The IntegrateFailure a step failure of this kind ends a run with.
IntegrateFailure integrateFailureOf(StepFailureKind kind);

/// "none", "diverged", "step_too_small", "too_many_steps", "solver_failed", "newton_failed",
/// "singular_matrix": the name the command line and Python report a failure by.
std::string_view toString(IntegrateFailure failure);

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
  /// Linear algebra of implicit, Rosenbrock and Baraff-Witkin methods (0 for explicit ones):
  /// Jacobian evaluations, iteration matrices factorised, and iterative-solver iterations.
  std::uint64_t jacobians = 0;
  std::uint64_t factorizations = 0;
  std::uint64_t linearIterations = 0;
  /// Of the factorisations, those of a second-order system's velocity half alone
  /// (LinearSolverOptions::reduceSecondOrder).
  std::uint64_t reducedFactorizations = 0;
  /// Newton iterations, and Newton solves that failed and made a step fail (bdf).
  std::uint64_t newtonIterations = 0;
  std::uint64_t convergenceFailures = 0;
  /// auto only (see auto_switching.hpp): changes of method, and the accepted steps (at fixed
  /// steps: whole steps and pieces of split ones) and the length of t the stiff method took.
  std::uint64_t switches = 0;
  std::uint64_t stiffSteps = 0;
  double stiffTime = 0;
  /// Fixed steps only: steps taken in pieces because Newton failed on them whole, and the
  /// most halvings one of them needed (see IntegrateOptions::maxStepSplits).
  std::uint64_t splitSteps = 0;
  int deepestSplit = 0;
  /// The pieces those split steps were taken in (so the method stepped steps - splitSteps +
  /// splitPieces times; auto's stiffSteps counts those).
  std::uint64_t splitPieces = 0;
};

struct IntegrateResult {
  double t = 0;  ///< where the integration stopped
  IntegrateStatus status = IntegrateStatus::finished;
  IntegrateFailure failure = IntegrateFailure::none;  ///< set when status is failed
  std::string message;                                ///< why it failed; empty otherwise
  IntegrateStats stats;
  std::vector<EventHit> events;  ///< every event that happened, in time order
  bool ok() const { return status != IntegrateStatus::failed; }
};

/// "diverged at t = ..., step ...: try a smaller step or another integrator": the one wording
/// used wherever a state stops being finite (integrate, and so the scene runner and viewer).
std::string divergenceMessage(double t, std::uint64_t step);

class Stepper;
/// Copies what `stepper` counts beyond f (Jacobians, factorisations, linear-solver
/// iterations; see CountsSolverWork) into `stats`, for drivers that step by hand (the scene
/// runner); integrate() does it itself. A stepper that counts nothing leaves them as they are.
void recordSolverWork(const Stepper& stepper, IntegrateStats& stats);

/// Advances `system` from t0 to t1 (t1 >= t0) with `stepper`, which keeps what it carries
/// between calls (a caller that steps on, like the viewer, keeps its history);
/// options.method is not used. Otherwise as the overload below.
IntegrateResult integrate(OdeSystem& system, Stepper& stepper, double t0, double t1,
                          const IntegrateOptions& options);

/// Advances `system` from t0 to t1 (t1 >= t0) with `options.method`. The final state is in the
/// system. Bad options (unknown method, dt <= 0 for a fixed-step method, tolerances <= 0 or
/// NaN, output times out of order or outside [t0, t1], events with a fixed step) throw
/// std::invalid_argument. A failed run says why in r.failure and r.message: a fixed-step state
/// that becomes non-finite (diverged: "diverged at t = ..., step ...: try a smaller step or
/// another integrator"; the last good state is kept), an adaptive step below the resolution of
/// t (stepTooSmall: "step size h = ... at t = ... is below the resolution of t: ..."), maxSteps
/// steps (tooManySteps), a fixed step the method could not complete (solverFailed: the
/// StepFailure's message). An adaptive method's StepFailure is a rejected step: it is retried
/// with a smaller one.
IntegrateResult integrate(OdeSystem& system, double t0, double t1, const IntegrateOptions& options);

}  // namespace phase
