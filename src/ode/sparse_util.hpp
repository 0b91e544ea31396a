#pragma once
// Private to src/ode: small helpers on compressed column-major Eigen sparse matrices.
#include <Eigen/SparseCore>
#include <algorithm>
#include <span>
#include <stdexcept>
#include <vector>

namespace phase::detail {

/// Index into m.valuePtr() of entry (row, col); throws std::logic_error if not structural.
template <class Scalar>
Eigen::Index entryIndex(const Eigen::SparseMatrix<Scalar>& m, Eigen::Index row, Eigen::Index col) {
  const auto* inner = m.innerIndexPtr();
  const auto* begin = inner + m.outerIndexPtr()[col];
  const auto* end = inner + m.outerIndexPtr()[col + 1];
  const auto* found = std::lower_bound(begin, end, static_cast<int>(row));
  if (found == end || *found != row) throw std::logic_error("sparse entry not in the structure");
  return found - inner;
}

/// y = A x for a compressed column-major A; allocates nothing.
inline void multiply(const Eigen::SparseMatrix<double>& A, std::span<const double> x,
                     std::span<double> y) {
  std::fill(y.begin(), y.end(), 0.0);
  const auto* outer = A.outerIndexPtr();
  const auto* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  for (Eigen::Index c = 0; c < A.cols(); ++c) {
    const double xc = x[static_cast<std::size_t>(c)];
    if (xc == 0.0) continue;
    for (auto e = outer[c]; e < outer[c + 1]; ++e)
      y[static_cast<std::size_t>(inner[e])] += values[e] * xc;
  }
}

/// Remembers the compressed structure (outer and inner indices) of a matrix, to tell when a
/// later matrix has another one: a sparse LU analysed for one structure, or an index map built
/// from it, must be rebuilt then.
class StructureKey {
 public:
  /// True when A has the structure last remembered (never before the first remember()).
  template <class Scalar>
  bool same(const Eigen::SparseMatrix<Scalar>& A) const {
    const auto cols = static_cast<std::size_t>(A.outerSize());
    const auto nnz = static_cast<std::size_t>(A.nonZeros());
    return A.isCompressed() && outer_.size() == cols + 1 && inner_.size() == nnz &&
           std::equal(outer_.begin(), outer_.end(), A.outerIndexPtr()) &&
           std::equal(inner_.begin(), inner_.end(), A.innerIndexPtr());
  }
  /// Remembers A's structure (A compressed). Allocates.
  template <class Scalar>
  void remember(const Eigen::SparseMatrix<Scalar>& A) {
    outer_.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1);
    inner_.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
  }
  /// remember(A), returning whether its structure differed from the one remembered.
  template <class Scalar>
  bool changed(const Eigen::SparseMatrix<Scalar>& A) {
    if (same(A)) return false;
    remember(A);
    return true;
  }
  std::span<const int> outer() const { return outer_; }
  std::span<const int> inner() const { return inner_; }

 private:
  std::vector<int> outer_, inner_;
};

}  // namespace phase::detail
