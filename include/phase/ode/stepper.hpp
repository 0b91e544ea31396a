#pragma once
/// \file
/// A Stepper advances any OdeSystem by one step of size h. It reads the state, evaluates f
/// where its method needs to, and writes the new state back; it knows nothing else.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "phase/ode/method_options.hpp"
#include "phase/ode/ode_system.hpp"

namespace phase {

/// What kind of trouble stopped a step: each maps to its own IntegrateFailure when the run
/// cannot get past it.
enum class StepFailureKind {
  other,           ///< any other reason (IntegrateFailure::solverFailed)
  newton,          ///< Newton's iteration did not converge (IntegrateFailure::newtonFailed)
  singularMatrix,  ///< the iteration matrix is singular (IntegrateFailure::singularMatrix)
  linearSolver,    ///< an iterative linear solver did not converge (solverFailed)
};

/// Thrown by Stepper::step when the method cannot complete the step: Newton's iteration did not
/// converge, the iteration matrix is singular, a linear solve failed (kind() says which). The
/// system keeps the state it had before the step, so the caller may stop there or retry with a
/// smaller step; phase::integrate does one or the other (a fixed-step run fails with the
/// IntegrateFailure of the kind; an adaptive run rejects the step, and fails only after
/// kMaxConsecutiveStepFailures in a row at one time). The message says which method failed,
/// where, and what to try.
class StepFailure : public std::runtime_error {
 public:
  explicit StepFailure(const std::string& message, StepFailureKind kind = StepFailureKind::other)
      : std::runtime_error(message), kind_(kind) {}
  StepFailureKind kind() const noexcept { return kind_; }

 private:
  StepFailureKind kind_;
};

/// An adaptive run gives up after this many failed attempts in a row at one time, each with a
/// smaller step (CVODE's MXNCF: 10 convergence failures in one step).
inline constexpr int kMaxConsecutiveStepFailures = 10;

/// A fixed-step run takes a step on which Newton fails in halves, at most this many times
/// halved by default (IntegrateOptions::maxStepSplits, a scene's max_step_splits).
inline constexpr int kDefaultMaxStepSplits = 10;

class Stepper {
 public:
  virtual ~Stepper() = default;

  /// Advances `system` from time t to t + h: getState, the method's stages, setState.
  /// h must be finite and non-zero (std::invalid_argument otherwise). Throws StepFailure when
  /// the method cannot complete the step (the state is then unchanged). A stepper allocates
  /// only when the system's dimension differs from the previous step's.
  virtual void step(OdeSystem& system, double t, double h) = 0;

  /// The name makeStepper knows this method by.
  virtual std::string_view name() const = 0;

  /// Order of accuracy p: the global error falls as h^p.
  virtual int order() const = 0;

  /// Forgets what was carried over from the previous step (history, a reusable stage). Call it
  /// when the state was changed from outside between steps.
  virtual void reset() {}

  /// Evaluations of f made since construction or the last resetEvaluations().
  std::uint64_t evaluations() const noexcept { return evaluations_; }
  void resetEvaluations() noexcept { evaluations_ = 0; }

 protected:
  std::uint64_t evaluations_ = 0;
};

/// What the registry knows of a method without building it.
struct StepperInfo {
  std::string name;
  int order = 0;
  std::string description;
  /// Has an embedded error estimate, so integrate() can control its step size.
  bool adaptive = false;
  /// What the system must offer beyond OdeSystem: "" (nothing), "second-order system" or
  /// "mechanical system" (see second_order_system.hpp). step() on a system without it throws
  /// std::invalid_argument.
  std::string needs;
  /// The settings makeStepper(name, options) accepts for it, with their defaults: the
  /// family's own (Newton, linear solver, CG) and, for adaptive methods, the controller's.
  std::vector<MethodOptionSpec> options;
};

/// The method every default names: integrate()'s, a scene's, the command line's, the viewer's.
inline constexpr std::string_view kDefaultIntegrator = "dopri5";

/// The stepper called `name` (see stepperNames()), configured by `options` (see
/// StepperInfo::options). Throws std::invalid_argument whose message lists the valid names when
/// the name is unknown, the method's options with their defaults when an option is not one of
/// them, and the option, what it expects and what it got for a bad value.
std::unique_ptr<Stepper> makeStepper(std::string_view name, const MethodOptions& options = {});

/// The StepperInfo of `name`; std::invalid_argument listing the valid names for another.
const StepperInfo& stepperInfo(std::string_view name);

/// Names makeStepper accepts, in a stable order.
std::vector<std::string> stepperNames();

/// Name, order and a one-line description of every method, in the order of stepperNames().
const std::vector<StepperInfo>& stepperInfos();

/// True when `name` is a method with an error estimate (StepperInfo::adaptive); false for a
/// fixed-step method or an unknown name.
bool isAdaptive(std::string_view name);

/// Throws std::invalid_argument unless h is finite and non-zero.
void requireStepSize(double h);

}  // namespace phase
