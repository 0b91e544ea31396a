#pragma once
// Private to src/ode: the matrix alpha I - beta J of implicit and Rosenbrock methods, with its
// Jacobian and its linear solver. Allocates only when the dimension or the structure changes.
#include <Eigen/SparseCore>
#include <memory>
#include <span>
#include <vector>

#include "gmres.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/linear_solver.hpp"
#include "second_order_reduction.hpp"

namespace phase::detail {

class IterationMatrix {
 public:
  IterationMatrix(JacobianSource source, const LinearSolverOptions& linear)
      : jacobian_(source),
        linearOptions_(linear),
        matrixFree_(linear.kind == LinearSolverKind::gmres) {}

  /// True for LinearSolverKind::gmres: no J; the caller uses setPreconditionerPoint() where it
  /// would evaluate J and setLinearization() before each solve().
  bool matrixFree() const { return matrixFree_; }

  /// J at (X, t); f0 = f(X, t). std::invalid_argument when matrixFree().
  void evaluateJacobian(const OdeSystem& system, std::span<const double> X, double t,
                        std::span<const double> f0);

  /// The error weights and step that scale finite-difference increments (see
  /// JacobianEvaluator::setScale); used by the next evaluateJacobian().
  void setScale(std::span<const double> weights, double h, double rtol = 0) {
    jacobian_.setScale(weights, h, rtol);
    // Matrix-free: GMRES's inner product and the difference increments (allocates only when
    // n changes). Not copied otherwise (rosenbrock's first setScale comes after its first step).
    if (matrixFree_) weights_.assign(weights.begin(), weights.end());
  }
  void clearScale() { jacobian_.clearScale(); }
  /// Forward or central finite differences (JacobianEvaluator::setDifferenceScheme).
  void setDifferenceScheme(DifferenceScheme scheme) { jacobian_.setDifferenceScheme(scheme); }

  /// Matrix-free: where the system's preconditioner is set up by the next factorize() (X is
  /// copied). Counts no Jacobian.
  void setPreconditionerPoint(const OdeSystem& system, std::span<const double> X, double t);

  /// Matrix-free: the next solve()s are with alpha I - beta J(X, t), J v approximated from
  /// f(X + sigma v, t) - fX, until GMRES's weighted residual is at most krylovTolerance times
  /// newtonTolerance. X and fX must stay unchanged and alive until the last such solve().
  void setLinearization(const OdeSystem& system, std::span<const double> X, double t,
                        std::span<const double> fX, double alpha, double beta,
                        double newtonTolerance);

  /// Builds and factorises alpha I - beta J for the last J. False when singular. Matrix-free:
  /// sets up the system's preconditioner for alpha I - beta J (if any; true otherwise).
  bool factorize(double alpha, double beta);

  /// x = (alpha I - beta J)^-1 b. False when an iterative solver did not converge.
  bool solve(std::span<const double> b, std::span<double> x);

  const Eigen::SparseMatrix<double>& jacobian() const { return *J_; }
  /// The block width w of the last J's system when it is a SecondOrderSystem whose state the
  /// direct solvers may reduce to its velocities (second_order_reduction.hpp); 0 otherwise.
  std::size_t secondOrderWidth() const { return reducible_ ? width_ : 0; }
  /// f evaluations made by finite-difference Jacobians so far.
  std::uint64_t jacobianEvaluations() const { return jacobian_.evaluations(); }
  /// f evaluations made by matrix-free products J v so far.
  std::uint64_t directionalEvaluations() const { return directionalEvaluations_; }
  SolverCounters& counters() { return counters_; }
  const SolverCounters& counters() const { return counters_; }

 private:
  JacobianEvaluator jacobian_;
  LinearSolverOptions linearOptions_;
  const Eigen::SparseMatrix<double>* J_ = nullptr;
  Eigen::SparseMatrix<double> A_;
  StructureKey structure_;  // J's structure, which A_ and diagonal_ were built for
  std::vector<Eigen::Index> diagonal_;
  std::unique_ptr<LinearSolver> solver_;
  std::size_t solverSize_ = 0;
  // The velocity-half system of a second-order J (used while reduced_ is true).
  bool reducible_ = false, reduced_ = false;
  std::size_t width_ = 0;
  SecondOrderReduction<double> reduction_;
  std::unique_ptr<LinearSolver> reducedSolver_;
  std::vector<double> reducedX_;
  SolverCounters counters_;

  // Matrix-free Newton–Krylov.
  class KrylovOperator final : public Gmres::Operator {
   public:
    explicit KrylovOperator(IterationMatrix& m) : m_(m) {}
    void apply(std::span<const double> v, std::span<double> Av) override;
    void precondition(std::span<const double> r, std::span<double> z) override;

   private:
    IterationMatrix& m_;
  };
  bool matrixFree_ = false;
  std::vector<double> weights_;
  const OdeSystem* system_ = nullptr;
  const PreconditionerProvider* preconditioner_ = nullptr;  // of the last factorize()
  double preconditionerScale_ = 1;                          // P^-1 of alpha I - beta J
  std::vector<double> preconditionerX_;
  double preconditionerT_ = 0;
  std::span<const double> linearX_, linearF_;
  double linearT_ = 0, alpha_ = 1, beta_ = 0, krylovTolerance_ = 0, xNorm_ = 1;
  std::vector<double> perturbed_, fPerturbed_;
  Gmres gmres_;
  std::uint64_t directionalEvaluations_ = 0;
};

}  // namespace phase::detail
