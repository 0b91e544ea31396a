#include "phase/particles/force_jacobian.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace phase {

ForceJacobian::ForceJacobian(Eigen::SparseMatrix<double>& dFdx, Eigen::SparseMatrix<double>& dFdv,
                             ForceJacobianMode mode)
    : dFdx_(dFdx), dFdv_(dFdv), mode_(mode) {
  if (dFdx.nonZeros() != dFdv.nonZeros() || dFdx.cols() != dFdv.cols() || !dFdx.isCompressed() ||
      !dFdv.isCompressed()) {
    throw std::logic_error("force Jacobians: dF/dx and dF/dv must share one compressed structure");
  }
}

Eigen::Index ForceJacobian::blockOffset(const Eigen::SparseMatrix<double>& m, std::size_t i,
                                        std::size_t j) {
  // The structure is made of whole 3x3 blocks, so the three columns of block column j have
  // the same rows: one binary search in the first finds the block's three rows in all three.
  const auto* outer = m.outerIndexPtr();
  const auto* inner = m.innerIndexPtr();
  const auto row = static_cast<Eigen::SparseMatrix<double>::StorageIndex>(3 * i);
  const auto* begin = inner + outer[3 * j];
  const auto* end = inner + outer[3 * j + 1];
  const auto* found = std::lower_bound(begin, end, row);
  if (end - found < 3 || *found != row) {
    throw std::logic_error("force Jacobian block (" + std::to_string(i) + ", " + std::to_string(j) +
                           ") is not in the structure");
  }
  return found - begin;
}

void ForceJacobian::add(Eigen::SparseMatrix<double>& m, std::size_t i, std::size_t j,
                        const Mat3& block) {
  const Eigen::Index offset = blockOffset(m, i, j);
  for (std::size_t c = 0; c < 3; ++c) {
    double* v = m.valuePtr() + m.outerIndexPtr()[3 * j + c] + offset;
    for (Eigen::Index r = 0; r < 3; ++r)
      v[r] += block(r, static_cast<Eigen::Index>(c));
  }
}

void ForceJacobian::add(std::size_t i, std::size_t j, const Mat3& position, const Mat3& velocity) {
  const Eigen::Index offset = blockOffset(dFdx_, i, j);
  for (std::size_t c = 0; c < 3; ++c) {
    const Eigen::Index start = dFdx_.outerIndexPtr()[3 * j + c] + offset;
    double* x = dFdx_.valuePtr() + start;
    double* v = dFdv_.valuePtr() + start;  // the same structure
    for (Eigen::Index r = 0; r < 3; ++r) {
      x[r] += position(r, static_cast<Eigen::Index>(c));
      v[r] += velocity(r, static_cast<Eigen::Index>(c));
    }
  }
}

}  // namespace phase
