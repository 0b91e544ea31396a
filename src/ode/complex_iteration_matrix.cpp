#include "complex_iteration_matrix.hpp"

#include <algorithm>
#include <cmath>

#include "sparse_util.hpp"

namespace phase::detail {

void ComplexIterationMatrix::choose(Eigen::Index n) {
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
}

bool ComplexIterationMatrix::denseFactorized() {
  denseLU_.compute(matrix_);
  const auto diagonal = denseLU_.matrixLU().diagonal();
  for (Eigen::Index i = 0; i < diagonal.size(); ++i) {
    if (diagonal(i) == 0.0 || !std::isfinite(std::abs(diagonal(i)))) return false;
  }
  return true;
}

bool ComplexIterationMatrix::factorizeReduced(const Sparse& S) {
  const Eigen::Index n = S.rows();
  choose(n);
  if (dense_) {
    matrix_ = S;
    return denseFactorized();
  }
  const auto nnz = static_cast<std::size_t>(S.nonZeros());
  if (key_.changed(S)) {
    sparse_ = S;
    sparseLU_.analyzePattern(sparse_);
  } else {
    std::copy(S.valuePtr(), S.valuePtr() + nnz, sparse_.valuePtr());
  }
  sparseLU_.factorize(sparse_);
  return sparseLU_.info() == Eigen::Success;
}

bool ComplexIterationMatrix::factorize(const Eigen::SparseMatrix<double>& J,
                                       std::complex<double> shift, std::size_t secondOrderWidth) {
  reduced_ = false;
  if (secondOrderWidth > 0) {
    if (!reduction_.sameStructure(J)) reduction_.analyse(J, secondOrderWidth);
    if (reduction_.applies(J)) {
      reduced_ = true;
      reduction_.assemble(J, shift, 1.0);
      b_.resize(static_cast<std::size_t>(J.rows()));
      full_.resize(b_.size());
      return factorizeReduced(reduction_.reduced());
    }
  }
  const Eigen::Index n = J.rows();
  choose(n);
  if (dense_) {
    if (matrix_.rows() != n) matrix_.resize(n, n);
    matrix_.setZero();
    for (Eigen::Index c = 0; c < J.outerSize(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(J, c); it; ++it)
        matrix_(it.row(), c) = -it.value();
    }
    for (Eigen::Index i = 0; i < n; ++i)
      matrix_(i, i) += shift;
    return denseFactorized();
  }
  const auto nnz = static_cast<std::size_t>(J.nonZeros());
  if (key_.changed(J)) {
    sparse_ = J.cast<std::complex<double>>();
    sparse_.makeCompressed();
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
  if (reduced_) {
    for (std::size_t i = 0; i < b_.size(); ++i)
      b_[i] = {bRe[i], bIm[i]};
    const auto rhs = reduction_.reduceRhs(b_);
    std::copy(rhs.begin(), rhs.end(), rhs_.data());
  } else {
    for (Eigen::Index i = 0; i < rhs_.size(); ++i) {
      const auto k = static_cast<std::size_t>(i);
      rhs_(i) = {bRe[k], bIm[k]};
    }
  }
  bool ok = true;
  if (dense_) {
    x_ = denseLU_.solve(rhs_);
  } else {
    x_ = sparseLU_.solve(rhs_);
    ok = sparseLU_.info() == Eigen::Success;
  }
  std::span<const std::complex<double>> x(x_.data(), static_cast<std::size_t>(x_.size()));
  if (reduced_) {
    reduction_.expand(b_, x, full_);
    x = full_;
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    xRe[i] = x[i].real();
    xIm[i] = x[i].imag();
  }
  return ok;
}

}  // namespace phase::detail
