#pragma once
// Private to src/ode: the block-Jacobi preconditioner of the Baraff–Witkin PCG, and the block
// constraint filter it and the PCG apply.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "phase/ode/block_sparse_matrix.hpp"

namespace phase::detail {

/// The constraint filter S of Baraff & Witkin (1998), section 5.3, one symmetric w x w block
/// S_b per block: I for a free block (kept as such, so that free blocks cost nothing), 0 for a
/// fully fixed one, anything else (I - n n^T for a particle on a surface) as a general block.
class BlockFilter {
 public:
  enum Kind : std::uint8_t { identity, zero, general };

  /// Sizes for `blocks` blocks of width w (allocates only when they change).
  void resize(std::size_t blocks, std::size_t w);
  /// S = diag(s), s one 0/1 value per DOF (constraintFilter()); classifies the blocks.
  void fromDofFilter(std::span<const double> s);
  /// The blocks' values, w^2 per block, row-major (for a system to overwrite; then classify).
  std::span<double> values() { return S_; }
  /// Finds which blocks are identity, zero or general after values() was written.
  void classify();

  std::size_t width() const { return w_; }
  Kind kind(std::size_t b) const { return static_cast<Kind>(kind_[b]); }
  const double* block(std::size_t b) const { return S_.data() + b * w_ * w_; }
  /// True when every block is the identity (nothing is filtered).
  bool allIdentity() const { return nonIdentity_ == 0; }

  /// y = S x; x and y may be the same span.
  void apply(std::span<const double> x, std::span<double> y) const;

 private:
  std::size_t w_ = 0;
  std::size_t nonIdentity_ = 0;
  std::vector<double> S_;
  std::vector<std::uint8_t> kind_;
  std::vector<double> scratch_;
};

/// Block-Jacobi preconditioner under a BlockFilter: apply() returns z = S D^-1 S r, D the
/// diagonal blocks of A each filtered as S_b D_b S_b + (I - S_b) (the identity on the
/// constrained directions, so that the filtered matrix keeps them apart). A block that is not
/// positive definite, or every block when `diagonalOnly`, uses the reciprocals of its diagonal
/// instead (plain Jacobi).
class BlockJacobi {
 public:
  /// Allocates only when the number or width of the blocks changes.
  void factor(const BlockSparseMatrix& A, const BlockFilter& filter, bool diagonalOnly = false);
  /// The inverse of filtered diagonal block b (w x w, row-major).
  const double* inverse(std::size_t b) const { return inverse_.data() + b * w_ * w_; }
  /// False when some block was not positive definite (it then uses plain Jacobi).
  bool allDefinite() const { return allDefinite_; }
  /// z = S D^-1 S r; returns r^T z.
  double apply(const BlockFilter& filter, std::span<const double> r, std::span<double> z) const;

 private:
  std::size_t w_ = 0;
  bool allDefinite_ = true;
  std::vector<double> inverse_, scratch_;  // one w x w inverse per block
};

}  // namespace phase::detail
