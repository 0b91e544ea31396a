#pragma once
/// \file
/// radau5: the implicit Runge–Kutta method Radau IIA of order 5 (three stages, stiffly
/// accurate, L-stable) as in Hairer & Wanner's RADAU5 (Solving ODEs II, section IV.8), an
/// ErrorControlledStepper for the adaptive driver of phase::integrate.
///   - simplified Newton on the stage system transformed by the eigenvectors of A^-1: one real
///     n x n matrix (gamma/h I - J) and one complex one ((alpha - i beta)/h I - J) per
///     factorisation, J kept over many steps (re-evaluated only after a step whose Newton
///     contraction rate exceeded `jacobianReuse`, or when a step failed);
///   - its own error estimate of order 3, filtered by (gamma/h I - J)^-1, filtered once more
///     on the first step and after a rejection;
///   - dense output from the collocation polynomial;
///   - Gustafsson's predictive step control (ControllerKind::gustafsson), RADAU5's limits.
/// A Newton iteration that does not converge throws NewtonFailure; the driver retries with a
/// smaller step. As RADAU5 does, the method works internally with rtol' = 0.1 rtol^(2/3) and
/// atol' = atol rtol'/rtol (its order-3 estimate overstates the order-5 step's error), so the
/// error reached is near rtol rather than far below it; fixed steps (step()) iterate Newton to
/// rtol 1e-10, atol 1e-12.

#include <memory>
#include <string_view>

#include "phase/ode/error_controlled.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/linear_solver.hpp"

namespace phase {

struct RadauOptions {
  /// Where J comes from; automatic: analytic when the system offers it.
  JacobianSource jacobian = JacobianSource::automatic;
  /// How the two matrices are solved: a direct kind (dense LU up to denseLimit, sparse LU
  /// above); the conjugate-gradient kinds are refused (the matrices are not symmetric).
  LinearSolverOptions linear;
  /// Newton gives up after this many iterations (RADAU5's NIT).
  int maxNewtonIterations = 7;
  /// J is kept for the next step when the last Newton contraction rate was at most this
  /// (RADAU5's THET). RADAU5's default is 1e-3 (J on most steps here); 0.03 cuts the
  /// Jacobians 3 to 8 times on the stiff test problems for 5 to 20 % more f evaluations
  /// (docs/stiff.md); 0.1, Hairer's advice for expensive Jacobians, cuts them further.
  double jacobianReuse = 0.03;
};

/// radau5 (std::invalid_argument for another name or an iterative linear solver).
std::unique_ptr<ErrorControlledStepper> makeRadauStepper(std::string_view name = "radau5",
                                                         const RadauOptions& options = {});

}  // namespace phase
