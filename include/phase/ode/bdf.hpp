#pragma once
/// \file
/// `bdf`: the backward differentiation formulas of orders 1 to 5 with variable order and step,
/// as an ErrorControlledStepper (events, output times, hmax from phase::integrate's driver).
/// Form: Shampine & Reichelt's quasi-constant step size in backward differences ("The MATLAB
/// ODE Suite", 1997; ode15s and SciPy's BDF with the NDF coefficient kappa = 0, i.e. plain
/// BDF): the history is re-sampled onto an equally spaced grid whenever h changes, so each
/// step solves the constant-step formula
///   d - (h / gamma_k) f(t_n+1, y_pred + d) + psi = 0,   gamma_k = 1 + 1/2 + ... + 1/k,
/// whose leading coefficient h / gamma_k depends on h and k only (a fixed-leading-coefficient
/// form, as in CVODE). Local error estimate d / (k + 1); the order k - 1, k or k + 1 and the
/// step ratio are chosen after k + 1 steps of equal size (proposeStep).
/// Newton: modified, with the iteration matrix I - c J kept over many steps (CVODE's rules):
/// refactorised when c = h / gamma_k moved by more than 30 % from the factorised one, or 20
/// steps after the last factorisation; J re-evaluated when Newton fails with an old J, and
/// after 50 steps. A Newton failure with a fresh J fails the attempt (the driver retries with
/// h / 4). Dense output: the interpolating polynomial of the history.

#include <memory>

#include "phase/ode/error_controlled.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/linear_solver.hpp"

namespace phase {

struct BdfOptions {
  /// Where J comes from; automatic: analytic when the system offers it.
  JacobianSource jacobian = JacobianSource::automatic;
  /// How I - c J is solved; automatic: dense LU up to 200 unknowns, sparse LU above.
  LinearSolverOptions linear;
  /// The highest order used, 1 to 5 (1: backward Euler with error control).
  int maxOrder = 5;
};

/// bdf with these options (std::invalid_argument for maxOrder outside 1..5).
std::unique_ptr<ErrorControlledStepper> makeBdfStepper(const BdfOptions& options = {});

}  // namespace phase
