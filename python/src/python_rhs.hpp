#pragma once
// An OdeSystem whose f (and optionally df/dy) is a Python callable: what phase.solve_ivp
// integrates. solve_ivp runs the C++ driver with the GIL held (each call of f needs it); a call
// of f takes it only when its thread does not hold it, checks for Ctrl-C, calls Python and
// checks what came back.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "phase/ode/jacobian.hpp"
#include "phase/ode/ode_system.hpp"

namespace phase::python {

/// A fresh 1-D float64 array holding a copy of x (SciPy hands f a new array at each call, so a
/// function that keeps y keeps what it was given). Needs the GIL.
pybind11::array_t<double> copyToArray(std::span<const double> x);

/// Converts `value` (what a Python callable returned) to n doubles in out: TypeError for
/// complex or non-numeric results, ValueError naming `what` and the shapes for a wrong shape.
void readVector(const pybind11::handle& value, std::span<double> out, const char* what);

/// Raises KeyboardInterrupt (as a C++ exception that pybind11 turns back into it) when Ctrl-C
/// was pressed since the last check. Needs the GIL.
void checkSignals();

/// Ctrl-C while C++ runs a C++ system (no Python in the loop, the GIL released): poll() is
/// called after every step; at most every 20 ms of wall time it takes the GIL and checks for
/// signals (raising KeyboardInterrupt as checkSignals does); otherwise it only reads the clock.
class SignalPoll {
 public:
  void poll();

 private:
  std::chrono::steady_clock::time_point next_ = std::chrono::steady_clock::now();
};

class PythonRhsSystem final : public OdeSystem, public JacobianProvider {
 public:
  /// f(t, y, *args) -> dy/dt. `direction` is +1, or -1 for integration backwards: the driver
  /// then integrates in s = -t, so f is called at t = -s and its result negated.
  /// jac: None, a callable jac(t, y, *args) -> (n, n) array, or a constant (n, n) array.
  /// sparsity: None or an (n, n) array whose non-zeros are where df/dy may be non-zero.
  PythonRhsSystem(pybind11::object f, pybind11::tuple args, std::vector<double> y0,
                  double direction, pybind11::object jac, pybind11::object sparsity);

  std::size_t dimension() const override { return state_.size(); }
  void getState(std::span<double> X) const override;
  void setState(std::span<const double> X) override;
  void evaluateDerivatives(std::span<const double> X, double s,
                           std::span<double> dXdt) const override;

  Eigen::SparseMatrix<double> jacobianPattern() const override;
  bool hasJacobian() const override { return hasJacobian_; }
  void jacobian(std::span<const double> X, double s, Eigen::SparseMatrix<double>& J) const override;

  std::span<const double> state() const { return state_; }
  double direction() const { return direction_; }
  std::uint64_t evaluations() const { return nfev_; }
  std::uint64_t jacobianEvaluations() const { return njev_; }

 private:
  pybind11::object f_, args_, jac_;
  std::vector<double> state_;
  double direction_;
  bool hasJacobian_ = false;
  bool constantJacobian_ = false;
  std::vector<double> jacobianValues_;  // n x n row-major: the constant one, or scratch
  std::vector<unsigned char> pattern_;  // n x n row-major, 1 where df/dy may be non-zero
  mutable std::uint64_t nfev_ = 0, njev_ = 0;
};

}  // namespace phase::python
