#pragma once
/// \file
/// Linearly implicit (Rosenbrock) methods with an embedded error estimate and a continuous
/// extension, as ErrorControlledSteppers for the adaptive driver of phase::integrate. Each step
/// factorises one matrix (I - gamma h J, J = df/dX at the step's start) and needs no Newton
/// iteration; J must be exact (analytic, or finite differences) for the stated order.
///   rosenbrock23  Shampine & Reichelt, "The MATLAB ODE Suite" (1997), MATLAB's ode23s:
///                 order 2, error estimate of order 3, L-stable, FSAL, own interpolant.
///   rodas4        Hairer & Wanner, Solving ODEs II (1996), section VI.4, RODAS (rodas.f,
///                 METH = 1): order 4, embedded order 3, stiffly accurate, L-stable,
///                 own order-3 dense output.
/// df/dt is taken as zero when the system says it is autonomous (JacobianProvider::autonomous),
/// else by one forward difference in t per step.

#include <memory>
#include <string_view>

#include "phase/ode/error_controlled.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/linear_solver.hpp"

namespace phase {

struct RosenbrockOptions {
  /// Where J comes from; automatic: analytic when the system offers it.
  JacobianSource jacobian = JacobianSource::automatic;
  /// How I - gamma h J is solved; automatic: dense LU up to 200 unknowns, sparse LU above.
  LinearSolverOptions linear;
};

/// rosenbrock23 or rodas4 (std::invalid_argument for another name).
std::unique_ptr<ErrorControlledStepper> makeRosenbrockStepper(
    std::string_view name, const RosenbrockOptions& options = {});

}  // namespace phase
