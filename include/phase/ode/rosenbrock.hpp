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
///   rodas5p       Steinebach, "Construction of Rosenbrock-Wanner method Rodas5P and numerical
///                 benchmarks within the Julia Differential Equations package", BIT 63 (2023)
///                 27: order 5, embedded order 4, 8 stages, stiffly accurate, L-stable, own
///                 order-4 dense output.
/// df/dt is taken as zero when the system says it is autonomous (JacobianProvider::autonomous),
/// else by one forward difference in t per step.

#include <array>
#include <memory>
#include <string_view>
#include <vector>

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

/// A stiffly accurate Rosenbrock method of RODAS type in the form of Solving ODEs II, (VI.4.8)
/// (transformed variables u_i): (1/(gamma h) I - J) u_i = f(t + alpha_i h, x + sum_j a_ij u_j)
/// + sum_j (c_ij / h) u_j + gammaSum_i h df/dt, x1 = x + sum_j a_sj u_j + u_s (the last row of
/// a is the solution's weights), embedded solution x1 - u_s. Dense output
/// x(s) = (1 - s) x0 + s (x1 + (1 - s) (d_1 + s (d_2 + ...))), d_r = sum_j dense[r][j] u_j.
struct RodasTableau {
  static constexpr int kMaxStages = 8;
  const char* name;
  int order, embeddedOrder, stages;
  double gamma;
  std::array<double, kMaxStages> alpha, gammaSum;
  std::array<std::array<double, kMaxStages>, kMaxStages> a, c;  ///< strictly lower
  int denseColumns;  ///< the u_j the dense output uses (the first denseColumns)
  std::vector<std::array<double, kMaxStages>> dense;
};

/// The tableau of rodas4 or rodas5p (std::invalid_argument for another name).
const RodasTableau& rodasTableau(std::string_view name);

/// rosenbrock23, rodas4 or rodas5p (std::invalid_argument for another name).
std::unique_ptr<ErrorControlledStepper> makeRosenbrockStepper(
    std::string_view name, const RosenbrockOptions& options = {});

}  // namespace phase
