#pragma once
// Private to src/ode: small helpers on compressed column-major Eigen sparse matrices.
#include <Eigen/SparseCore>
#include <algorithm>
#include <span>
#include <stdexcept>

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

}  // namespace phase::detail
