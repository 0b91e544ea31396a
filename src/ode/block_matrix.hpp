#pragma once
// Private to src/ode: a square sparse matrix kept as dense w x w blocks in block-row order
// (BSR), with the structure built once from a compressed column-major Eigen pattern. Each
// entry of the pattern gets a fixed slot in values(), so a step scatters its new values by
// index and multiplies without searching or allocating. BlockJacobi is the matching
// preconditioner: the inverses of the diagonal blocks.
#include <Eigen/SparseCore>
#include <cstddef>
#include <span>
#include <vector>

namespace phase::detail {

class BlockMatrix {
 public:
  /// Builds the block structure covering every entry of `pattern` (square, compressed,
  /// dimension a multiple of w) and every diagonal block; all values start at zero.
  void build(const Eigen::SparseMatrix<double>& pattern, std::size_t w);

  std::size_t blockWidth() const { return w_; }
  std::size_t blocks() const { return rowStart_.empty() ? 0 : rowStart_.size() - 1; }
  /// Slot in values() of pattern entry k (k indexes the pattern's valuePtr()).
  std::span<const std::size_t> slotOfEntry() const { return slotOfEntry_; }
  /// Slot in values() of element (0, 0) of diagonal block b; element (i, j) is i w + j later.
  std::size_t diagonalSlot(std::size_t b) const { return diagonalSlot_[b]; }
  std::span<double> values() { return values_; }
  std::span<const double> values() const { return values_; }

  /// y = A x (x and y must not overlap); allocates nothing.
  void multiply(std::span<const double> x, std::span<double> y) const;

 private:
  template <std::size_t W>
  void multiplyBlocks(std::span<const double> x, std::span<double> y) const;

  std::size_t w_ = 0;
  std::vector<std::size_t> rowStart_;  // block-row b holds blocks rowStart_[b] .. [b + 1]
  std::vector<std::size_t> column_;    // block column of each block
  std::vector<std::size_t> slotOfEntry_, diagonalSlot_;
  std::vector<double> values_;  // block k, element (i, j) at k w^2 + i w + j
};

/// Block-Jacobi preconditioner with a 0/1 filter per DOF: apply() returns
/// z = S D^-1 S r, D the diagonal blocks of A with the rows and columns of filtered-out DOFs
/// replaced by those of the identity. A block that is not positive definite, or every block
/// when `diagonalOnly`, uses the reciprocals of its diagonal instead (plain Jacobi).
class BlockJacobi {
 public:
  /// Allocates only when the number or width of the blocks changes.
  void factor(const BlockMatrix& A, std::span<const double> filter, bool diagonalOnly = false);
  /// z = S D^-1 S r; returns r^T z.
  double apply(std::span<const double> filter, std::span<const double> r,
               std::span<double> z) const;

 private:
  std::size_t w_ = 0;
  std::vector<double> inverse_, scratch_;  // one w x w inverse per block
};

}  // namespace phase::detail
