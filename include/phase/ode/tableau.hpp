#pragma once
/// \file
/// Butcher tableaux as plain data. A new explicit Runge–Kutta method is one entry in
/// src/ode/tableaux.cpp, run by the one engine in explicit_rk.hpp.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "phase/ode/controller.hpp"

namespace phase {

/// An explicit s-stage Runge–Kutta method:
///   k_i = f(X + h * sum_{j<i} a_ij k_j,  t + c_i h),   X_next = X + h * sum_i b_i k_i.
struct ButcherTableau {
  std::string name;
  int order = 0;                  ///< order of the solution weights b
  int stages = 0;                 ///< s
  std::vector<double> a;          ///< s*s, row-major, strictly lower triangular
  std::vector<double> b;          ///< s weights of the solution
  std::vector<double> c;          ///< s nodes
  std::vector<double> bEmbedded;  ///< s weights of the embedded (error) solution; empty if none
  int embeddedOrder = 0;          ///< order of bEmbedded; 0 if none
  /// First Same As Last: the last stage is evaluated at the new state, so it is the next
  /// step's first stage and one evaluation per step is saved.
  bool fsal = false;

  /// A second embedded solution for a combined error estimate (dop853's third-order one, see
  /// ExplicitRungeKutta::errorNorm); empty if none.
  std::vector<double> bEmbedded2;
  int embeddedOrder2 = 0;  ///< order of bEmbedded2; 0 if none

  /// Stages evaluated only for dense output, after a step is accepted (dop853's three):
  /// k_{s+m} = f(X + h * sum_j aDense[m][j] k_j, t + cDense[m] h) with j < s + m; aDense is
  /// extraStages rows of (stages + extraStages) coefficients, row-major.
  int extraStages = 0;
  std::vector<double> aDense;
  std::vector<double> cDense;

  /// The continuous extension X(t + theta h) = X + h * sum_i b_i(theta) k_i over all
  /// stages + extraStages stages, with b_i(theta) = sum_p dense[p][i] theta^(p+1). Empty: the
  /// method has none. At theta = 1 it must reproduce b.
  std::vector<std::vector<double>> dense;
  int denseOrder = 0;  ///< order of accuracy of the continuous extension

  /// The step-size control the method runs with when IntegrateOptions leaves it unset: the
  /// defaults of the method's reference code (Hairer's DOPRI5: PI, beta = 0.04, ratio bounds
  /// [0.2, 10], safety 0.9; DOP853: I control, [1/3, 6], 0.9).
  ControllerSettings controller;

  double aAt(int i, int j) const { return a[static_cast<std::size_t>(i * stages + j)]; }
  int totalStages() const { return stages + extraStages; }
};

/// Every built-in explicit tableau, in the order `stepperNames()` lists them.
const std::vector<ButcherTableau>& explicitTableaux();

/// The built-in tableau called `name`, or nullptr.
const ButcherTableau* findTableau(std::string_view name);

/// Largest |sum_j a_ij - c_i| and |sum_i b_i - 1|: zero (to rounding) for a consistent
/// tableau. Used by the tests to catch a mistyped coefficient.
double consistencyDefect(const ButcherTableau& tableau);

}  // namespace phase
