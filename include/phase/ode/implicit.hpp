#pragma once
/// \file
/// Fixed-step implicit methods, each solving its nonlinear equations by simplified Newton:
///   backward_euler     X1 = X0 + h f(X1, t + h)                               order 1, L-stable
///   implicit_midpoint  X1 = X0 + h f((X0 + X1)/2, t + h/2)           order 2, A-stable, symplectic
///   crank_nicolson     X1 = X0 + h/2 (f(X0, t) + f(X1, t + h))                order 2, A-stable
///   bdf2               variable-step BDF2, started by one backward Euler step  order 2, L-stable
/// All four are written as one equation Z = B + gamma h f(Z, tau), with X1 an affine function
/// of Z, solved with the iteration matrix I - gamma h J, J = df/dX at the step's start.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "phase/ode/jacobian.hpp"
#include "phase/ode/linear_solver.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {

/// The StepFailure of an implicit method whose Newton iteration does not converge; the system
/// keeps its state from before the step.
class NewtonFailure : public StepFailure {
 public:
  explicit NewtonFailure(const std::string& message)
      : StepFailure(message, StepFailureKind::newton) {}
};

/// Work counters of methods that use Jacobians and linear systems.
struct SolverCounters {
  std::uint64_t jacobians = 0;         ///< Jacobian evaluations (analytic or differences)
  std::uint64_t factorizations = 0;    ///< iteration matrices factorised (or prepared, for CG)
  std::uint64_t linearSolves = 0;      ///< linear solves
  std::uint64_t linearIterations = 0;  ///< CG iterations (one per solve for a direct solver)
  std::uint64_t newtonIterations = 0;  ///< Newton iterations (bdf; 0 for methods that do not count)
  /// Newton iterations that did not converge and made the step fail (bdf: the step is retried
  /// with a smaller h), as CVODE's ncfn.
  std::uint64_t convergenceFailures = 0;
  /// Of the factorisations, those of a second-order system's velocity half (see
  /// LinearSolverOptions::reduceSecondOrder).
  std::uint64_t reducedFactorizations = 0;
};

/// Implemented by every stepper that has SolverCounters.
class CountsSolverWork {
 public:
  virtual ~CountsSolverWork() = default;
  virtual const SolverCounters& solverCounters() const = 0;
};

struct ImplicitOptions {
  /// Where J comes from; automatic: analytic when the system offers it.
  JacobianSource jacobian = JacobianSource::automatic;
  /// How I - gamma h J is solved; automatic: dense LU up to 200 unknowns, sparse LU above.
  LinearSolverOptions linear;
  /// Newton gives up (NewtonFailure) after this many iterations in one step.
  int maxNewtonIterations = 20;
  /// Simplified Newton keeps J from the step's start; when an iteration shrinks the correction
  /// by less than a factor 4, J is re-evaluated at the current iterate (full Newton). false:
  /// never re-evaluate within a step.
  bool refreshJacobian = true;
  /// Newton stops when max_i |dZ_i| <= newtonTolerance * max(1, max_i |Z_i|).
  double newtonTolerance = 1e-9;
};

/// The implicit method called `name` (backward_euler, implicit_midpoint, crank_nicolson,
/// bdf2); std::invalid_argument for another name or options out of range.
std::unique_ptr<Stepper> makeImplicitStepper(std::string_view name,
                                             const ImplicitOptions& options = {});

}  // namespace phase
