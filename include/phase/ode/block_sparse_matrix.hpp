#pragma once
/// \file
/// A square sparse matrix stored as dense w x w blocks in block-row order (block compressed
/// rows, BSR). Its structure is built once, from a compressed Eigen pattern; afterwards only
/// values change, written block by block (find, block) or scattered from a matrix with the
/// pattern's structure, and the product runs over whole blocks without searching or
/// allocating. Methods that work on blocks (the Baraff–Witkin step) keep their matrices in this
/// form, and a MechanicalSystem may write its force Jacobians into it directly.

#include <Eigen/SparseCore>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace phase {

/// Which blocks a BlockSparseMatrix keeps.
enum class BlockStorage {
  full,   ///< every block of the pattern
  upper,  ///< a symmetric matrix by its blocks (i, j) with j >= i; block (j, i) is the
          ///< transpose of block (i, j), and writes to blocks below the diagonal are dropped
};

class BlockSparseMatrix {
 public:
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  /// Builds the block structure covering every entry of `pattern` (square, compressed,
  /// dimension a multiple of w) and every diagonal block; all values start at zero. Throws
  /// std::logic_error for a pattern that is not one. With BlockStorage::upper the pattern
  /// must be structurally symmetric, and only blocks on and above the diagonal are kept.
  void build(const Eigen::SparseMatrix<double>& pattern, std::size_t w,
             BlockStorage storage = BlockStorage::full);

  std::size_t blockWidth() const { return w_; }
  BlockStorage storage() const { return storage_; }
  /// The number of block rows (= block columns).
  std::size_t blockRows() const { return rowStart_.empty() ? 0 : rowStart_.size() - 1; }
  /// The number of stored blocks.
  std::size_t storedBlocks() const { return column_.size(); }
  /// Same block structure (and width) as `other`.
  bool sameStructure(const BlockSparseMatrix& other) const;
  /// Names this structure: a fresh number at each build() (0 before the first), kept by
  /// copies. Code that caches where things go in the matrix checks it instead of comparing
  /// every index.
  std::uint64_t structureId() const { return structureId_; }

  /// The index of stored block (i, j) (block row i, block column j), or npos (always npos
  /// below the diagonal of an upper matrix).
  std::size_t find(std::size_t i, std::size_t j) const;
  /// The w x w values of stored block k, row-major.
  double* block(std::size_t k) { return values_.data() + k * w_ * w_; }
  const double* block(std::size_t k) const { return values_.data() + k * w_ * w_; }
  /// The stored blocks of block row i are those from rowBegin(i) to rowEnd(i) (exclusive),
  /// with block columns blockColumns()[k], ascending.
  std::size_t rowBegin(std::size_t i) const { return rowStart_[i]; }
  std::size_t rowEnd(std::size_t i) const { return rowStart_[i + 1]; }
  std::span<const std::uint32_t> blockColumns() const { return column_; }
  /// The stored index of diagonal block b.
  std::size_t diagonalBlock(std::size_t b) const { return diagonal_[b]; }

  /// All values, block after block (block k, element (i, j) at k w^2 + i w + j).
  std::span<double> values() { return values_; }
  std::span<const double> values() const { return values_; }
  void setZero();

  /// Writes the values of `m`, which must have exactly the structure of the pattern this
  /// matrix was built from, into their blocks (entries outside the pattern are zero; an
  /// upper matrix takes the entries on and above the block diagonal).
  void assign(const Eigen::SparseMatrix<double>& m);

  /// y = A x (x and y must not overlap; an upper matrix multiplies as the symmetric matrix it
  /// stands for); allocates nothing. Shared among threads by block rows for large matrices,
  /// with the same result for every thread count (threads.hpp).
  void multiply(std::span<const double> x, std::span<double> y) const;

 private:
  template <std::size_t W>
  void multiplyFull(std::span<const double> x, std::span<double> y) const;
  template <std::size_t W>
  void multiplyUpper(std::span<const double> x, std::span<double> y) const;

  std::size_t w_ = 0;
  BlockStorage storage_ = BlockStorage::full;
  std::vector<std::size_t> rowStart_;     // block row b holds blocks rowStart_[b] .. [b + 1]
  std::vector<std::uint32_t> column_;     // block column of each stored block (ascending per row)
  std::vector<std::size_t> diagonal_;     // stored index of each diagonal block
  std::vector<std::size_t> slotOfEntry_;  // slot in values_ of each pattern entry, or npos
  // Upper storage, by columns: the blocks above the diagonal in block column j are
  // transposeBlock_[transposeStart_[j] .. [j + 1]], rows ascending, in rows transposeRow_[..].
  // A row of the symmetric product then gathers its transposed parts instead of scattering
  // them, so that rows can be shared among threads.
  std::vector<std::size_t> transposeStart_;
  std::vector<std::size_t> transposeBlock_;
  std::vector<std::uint32_t> transposeRow_;
  Eigen::Index patternNonZeros_ = 0;
  std::uint64_t structureId_ = 0;
  std::vector<double> values_;
};

}  // namespace phase
