#pragma once
// Private to src/ode: the complex matrix (alpha + i beta) I - J of radau5's complex stage pair,
// factorised by a dense or a sparse complex LU (as LinearSolverOptions chooses for the real
// matrix). The dense path allocates only when the dimension changes; the sparse one analyses
// the pattern once per structure (Eigen's numeric factorisation allocates, as for real LU).
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <complex>
#include <span>
#include <vector>

#include "phase/ode/linear_solver.hpp"
#include "second_order_reduction.hpp"

namespace phase::detail {

class ComplexIterationMatrix {
 public:
  /// Dense or sparse LU by `linear` (automatic: dense up to denseLimit unknowns); iterative
  /// kinds are refused by the caller.
  explicit ComplexIterationMatrix(const LinearSolverOptions& linear) : linear_(linear) {}

  /// Builds and factorises shift I - J. False when singular (or not finite). With
  /// secondOrderWidth w > 0 (IterationMatrix::secondOrderWidth), through the velocity half
  /// where J allows it (second_order_reduction.hpp).
  bool factorize(const Eigen::SparseMatrix<double>& J, std::complex<double> shift,
                 std::size_t secondOrderWidth = 0);

  /// (xRe + i xIm) = (shift I - J)^-1 (bRe + i bIm). False when the sparse solve failed.
  /// True when the last factorize() went through the velocity half.
  bool reduced() const { return reduced_; }

  bool solve(std::span<const double> bRe, std::span<const double> bIm, std::span<double> xRe,
             std::span<double> xIm);

 private:
  using Sparse = Eigen::SparseMatrix<std::complex<double>>;
  void choose(Eigen::Index n);  // dense or sparse for n unknowns; sizes rhs_ and x_
  bool denseFactorized();       // LU of matrix_; false when singular
  bool factorizeReduced(const Sparse& S);
  LinearSolverOptions linear_;
  bool dense_ = true;
  Eigen::MatrixXcd matrix_;
  Eigen::PartialPivLU<Eigen::MatrixXcd> denseLU_;
  Sparse sparse_;
  std::vector<Eigen::Index> diagonal_;
  StructureKey key_;  // the structure sparseLU_ was analysed for
  Eigen::SparseLU<Sparse, Eigen::COLAMDOrdering<int>> sparseLU_;
  Eigen::VectorXcd rhs_, x_;
  bool reduced_ = false;
  SecondOrderReduction<std::complex<double>> reduction_;
  std::vector<std::complex<double>> b_, full_;  // the reduced solve's full-size vectors
};

}  // namespace phase::detail
