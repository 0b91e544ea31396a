#include "phase/particles/force_jacobian.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace phase {

void ForceJacobian::add(Eigen::SparseMatrix<double>& m, std::size_t i, std::size_t j,
                        const Mat3& block) {
  // The structure is made of whole 3x3 blocks, so in each of the block's three columns its
  // three rows are consecutive: one binary search per column finds them.
  const auto* outer = m.outerIndexPtr();
  const auto* inner = m.innerIndexPtr();
  double* values = m.valuePtr();
  const auto row = static_cast<Eigen::SparseMatrix<double>::StorageIndex>(3 * i);
  for (std::size_t c = 0; c < 3; ++c) {
    const std::size_t column = 3 * j + c;
    const auto* begin = inner + outer[column];
    const auto* end = inner + outer[column + 1];
    const auto* found = std::lower_bound(begin, end, row);
    if (end - found < 3 || *found != row) {
      throw std::logic_error("force Jacobian block (" + std::to_string(i) + ", " +
                             std::to_string(j) + ") is not in the structure");
    }
    double* v = values + (found - inner);
    v[0] += block(0, static_cast<Eigen::Index>(c));
    v[1] += block(1, static_cast<Eigen::Index>(c));
    v[2] += block(2, static_cast<Eigen::Index>(c));
  }
}

}  // namespace phase
