#include "iteration_matrix.hpp"

#include "sparse_util.hpp"

namespace phase::detail {

void IterationMatrix::evaluateJacobian(const OdeSystem& system, std::span<const double> X, double t,
                                       std::span<const double> f0) {
  J_ = &jacobian_.evaluate(system, X, t, f0);
  ++counters_.jacobians;
  const auto n = static_cast<std::size_t>(J_->rows());
  const bool sameStructure =
      A_.rows() == J_->rows() && A_.nonZeros() == J_->nonZeros() &&
      std::equal(J_->innerIndexPtr(), J_->innerIndexPtr() + J_->nonZeros(), A_.innerIndexPtr()) &&
      std::equal(J_->outerIndexPtr(), J_->outerIndexPtr() + n + 1, A_.outerIndexPtr());
  if (!sameStructure) {
    A_ = *J_;  // J's structure includes the diagonal, so alpha I - beta J has J's structure
    diagonal_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      diagonal_[i] = entryIndex(A_, k, k);
    }
  }
  if (!solver_ || solverSize_ != n) {
    solver_ = makeLinearSolver(linearOptions_, n);
    solverSize_ = n;
  }
}

bool IterationMatrix::factorize(double alpha, double beta) {
  const double* j = J_->valuePtr();
  double* a = A_.valuePtr();
  for (Eigen::Index k = 0; k < A_.nonZeros(); ++k)
    a[k] = -beta * j[k];
  for (Eigen::Index k : diagonal_)
    a[k] += alpha;
  ++counters_.factorizations;
  return solver_->factorize(A_);
}

bool IterationMatrix::solve(std::span<const double> b, std::span<double> x) {
  const bool ok = solver_->solve(b, x);
  ++counters_.linearSolves;
  counters_.linearIterations += static_cast<std::uint64_t>(solver_->iterations());
  return ok;
}

}  // namespace phase::detail
