#pragma once
// Private to src/ode: the matrix alpha I - beta J of implicit and Rosenbrock methods, with its
// Jacobian and its linear solver. Allocates only when the dimension or the structure changes.
#include <Eigen/SparseCore>
#include <memory>
#include <span>
#include <vector>

#include "phase/ode/implicit.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/linear_solver.hpp"

namespace phase::detail {

class IterationMatrix {
 public:
  IterationMatrix(JacobianSource source, const LinearSolverOptions& linear)
      : jacobian_(source), linearOptions_(linear) {}

  /// J at (X, t); f0 = f(X, t).
  void evaluateJacobian(const OdeSystem& system, std::span<const double> X, double t,
                        std::span<const double> f0);

  /// The error weights and step that scale finite-difference increments (see
  /// JacobianEvaluator::setScale); used by the next evaluateJacobian().
  void setScale(std::span<const double> weights, double h) { jacobian_.setScale(weights, h); }
  void clearScale() { jacobian_.clearScale(); }

  /// Builds and factorises alpha I - beta J for the last J. False when singular.
  bool factorize(double alpha, double beta);

  /// x = (alpha I - beta J)^-1 b. False when an iterative solver did not converge.
  bool solve(std::span<const double> b, std::span<double> x);

  const Eigen::SparseMatrix<double>& jacobian() const { return *J_; }
  /// f evaluations made by finite-difference Jacobians so far.
  std::uint64_t jacobianEvaluations() const { return jacobian_.evaluations(); }
  SolverCounters& counters() { return counters_; }
  const SolverCounters& counters() const { return counters_; }

 private:
  JacobianEvaluator jacobian_;
  LinearSolverOptions linearOptions_;
  const Eigen::SparseMatrix<double>* J_ = nullptr;
  Eigen::SparseMatrix<double> A_;
  std::vector<Eigen::Index> diagonal_;
  std::unique_ptr<LinearSolver> solver_;
  std::size_t solverSize_ = 0;
  SolverCounters counters_;
};

}  // namespace phase::detail
