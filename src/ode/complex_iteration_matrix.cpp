#include "complex_iteration_matrix.hpp"

#include <algorithm>
#include <cmath>

#include "sparse_util.hpp"

namespace phase::detail {

bool ComplexIterationMatrix::factorize(const Eigen::SparseMatrix<double>& J,
                                       std::complex<double> shift) {
  const Eigen::Index n = J.rows();
  LinearSolverKind kind = linear_.kind;
  if (kind == LinearSolverKind::automatic) {
    kind = static_cast<std::size_t>(n) <= linear_.denseLimit ? LinearSolverKind::denseLU
                                                             : LinearSolverKind::sparseLU;
  }
  dense_ = kind == LinearSolverKind::denseLU;
  if (rhs_.size() != n) {
    rhs_.resize(n);
    x_.resize(n);
  }
  if (dense_) {
    if (matrix_.rows() != n) matrix_.resize(n, n);
    matrix_.setZero();
    for (Eigen::Index c = 0; c < J.outerSize(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(J, c); it; ++it)
        matrix_(it.row(), c) = -it.value();
    }
    for (Eigen::Index i = 0; i < n; ++i)
      matrix_(i, i) += shift;
    denseLU_.compute(matrix_);
    const auto diagonal = denseLU_.matrixLU().diagonal();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (diagonal(i) == 0.0 || !std::isfinite(std::abs(diagonal(i)))) return false;
    }
    return true;
  }
  const auto nnz = static_cast<std::size_t>(J.nonZeros());
  const bool sameStructure = outer_.size() == static_cast<std::size_t>(n) + 1 &&
                             inner_.size() == nnz &&
                             std::equal(outer_.begin(), outer_.end(), J.outerIndexPtr()) &&
                             std::equal(inner_.begin(), inner_.end(), J.innerIndexPtr());
  if (!sameStructure) {
    sparse_ = J.cast<std::complex<double>>();
    sparse_.makeCompressed();
    outer_.assign(J.outerIndexPtr(), J.outerIndexPtr() + n + 1);
    inner_.assign(J.innerIndexPtr(), J.innerIndexPtr() + nnz);
    diagonal_.resize(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i)
      diagonal_[static_cast<std::size_t>(i)] = entryIndex(J, i, i);  // J holds its diagonal
    sparseLU_.analyzePattern(sparse_);
  }
  const double* j = J.valuePtr();
  std::complex<double>* a = sparse_.valuePtr();
  for (std::size_t k = 0; k < nnz; ++k)
    a[k] = -j[k];
  for (Eigen::Index k : diagonal_)
    a[k] += shift;
  sparseLU_.factorize(sparse_);
  return sparseLU_.info() == Eigen::Success;
}

bool ComplexIterationMatrix::solve(std::span<const double> bRe, std::span<const double> bIm,
                                   std::span<double> xRe, std::span<double> xIm) {
  const auto n = static_cast<Eigen::Index>(bRe.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    rhs_(i) = {bRe[k], bIm[k]};
  }
  bool ok = true;
  if (dense_) {
    x_ = denseLU_.solve(rhs_);
  } else {
    x_ = sparseLU_.solve(rhs_);
    ok = sparseLU_.info() == Eigen::Success;
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    xRe[k] = x_(i).real();
    xIm[k] = x_(i).imag();
  }
  return ok;
}

}  // namespace phase::detail
