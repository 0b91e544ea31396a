#pragma once
/// \file
/// Butcher tableaux as plain data. A new explicit Runge–Kutta method is one entry in
/// src/ode/tableaux.cpp, run by the one engine in explicit_rk.hpp.

#include <span>
#include <string>
#include <string_view>
#include <vector>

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

  double aAt(int i, int j) const { return a[static_cast<std::size_t>(i * stages + j)]; }
};

/// Every built-in explicit tableau, in the order `stepperNames()` lists them.
const std::vector<ButcherTableau>& explicitTableaux();

/// The built-in tableau called `name`, or nullptr.
const ButcherTableau* findTableau(std::string_view name);

/// Largest |sum_j a_ij - c_i| and |sum_i b_i - 1|: zero (to rounding) for a consistent
/// tableau. Used by the tests to catch a mistyped coefficient.
double consistencyDefect(const ButcherTableau& tableau);

}  // namespace phase
