#include "phase/ode/block_sparse_matrix.hpp"

#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "double2.hpp"
#include "phase/ode/threads.hpp"

namespace phase {

void BlockSparseMatrix::build(const Eigen::SparseMatrix<double>& pattern, std::size_t w,
                              BlockStorage storage) {
  const auto n = static_cast<std::size_t>(pattern.rows());
  if (w == 0 || n % w != 0 || pattern.cols() != pattern.rows() || !pattern.isCompressed())
    throw std::logic_error("BlockSparseMatrix: pattern must be square, compressed, blocks of w");
  if (storage == BlockStorage::upper && w > 16)
    throw std::logic_error("BlockSparseMatrix: upper storage needs blocks of width <= 16");
  if (n / w > std::numeric_limits<std::uint32_t>::max())
    throw std::logic_error("BlockSparseMatrix: too many blocks");
  static std::atomic<std::uint64_t> lastStructure{0};
  structureId_ = ++lastStructure;
  w_ = w;
  storage_ = storage;
  const bool upper = storage == BlockStorage::upper;
  const std::size_t blockCount = n / w;
  std::vector<std::vector<std::uint32_t>> columns(blockCount);
  const auto* outer = pattern.outerIndexPtr();
  const auto* inner = pattern.innerIndexPtr();
  for (std::size_t b = 0; b < blockCount; ++b)
    columns[b].push_back(static_cast<std::uint32_t>(b));
  for (std::size_t c = 0; c < n; ++c) {
    for (auto e = outer[c]; e < outer[c + 1]; ++e) {
      const std::size_t br = static_cast<std::size_t>(inner[e]) / w, bc = c / w;
      if (upper && bc < br) {
        columns[bc].push_back(static_cast<std::uint32_t>(br));  // symmetric: (br, bc)^T
      } else {
        columns[br].push_back(static_cast<std::uint32_t>(bc));
      }
    }
  }
  rowStart_.assign(blockCount + 1, 0);
  column_.clear();
  diagonal_.resize(blockCount);
  for (std::size_t b = 0; b < blockCount; ++b) {
    auto& row = columns[b];
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    rowStart_[b] = column_.size();
    diagonal_[b] = column_.size() + static_cast<std::size_t>(
                                        std::lower_bound(row.begin(), row.end(), b) - row.begin());
    column_.insert(column_.end(), row.begin(), row.end());
  }
  rowStart_[blockCount] = column_.size();
  transposeStart_.assign(blockCount + 1, 0);
  transposeBlock_.clear();
  transposeRow_.clear();
  if (upper) {
    for (std::size_t k = 0; k < column_.size(); ++k)
      ++transposeStart_[column_[k] + 1];
    for (std::size_t b = 0; b < blockCount; ++b)
      transposeStart_[b + 1] += transposeStart_[b] - 1;  // less the diagonal block
    transposeBlock_.resize(transposeStart_[blockCount]);
    transposeRow_.resize(transposeStart_[blockCount]);
    std::vector<std::size_t> next(transposeStart_.begin(), transposeStart_.end() - 1);
    for (std::size_t b = 0; b < blockCount; ++b) {
      for (std::size_t k = rowStart_[b]; k < rowStart_[b + 1]; ++k) {
        if (column_[k] == b) continue;
        transposeRow_[next[column_[k]]] = static_cast<std::uint32_t>(b);
        transposeBlock_[next[column_[k]]++] = k;
      }
    }
  }
  values_.assign(column_.size() * w * w, 0.0);
  patternNonZeros_ = pattern.nonZeros();
  slotOfEntry_.resize(static_cast<std::size_t>(pattern.nonZeros()));
  for (std::size_t c = 0; c < n; ++c) {
    for (auto e = outer[c]; e < outer[c + 1]; ++e) {
      const auto r = static_cast<std::size_t>(inner[e]);
      const std::size_t k = find(r / w, c / w);
      slotOfEntry_[static_cast<std::size_t>(e)] =
          k == npos ? npos : k * w * w + (r % w) * w + c % w;
    }
  }
}

bool BlockSparseMatrix::sameStructure(const BlockSparseMatrix& other) const {
  return w_ == other.w_ && storage_ == other.storage_ && rowStart_ == other.rowStart_ &&
         column_ == other.column_;
}

std::size_t BlockSparseMatrix::find(std::size_t i, std::size_t j) const {
  if (i + 1 >= rowStart_.size()) return npos;
  const auto begin = column_.begin() + static_cast<std::ptrdiff_t>(rowStart_[i]);
  const auto end = column_.begin() + static_cast<std::ptrdiff_t>(rowStart_[i + 1]);
  const auto found = std::lower_bound(begin, end, j);
  return found != end && *found == j ? static_cast<std::size_t>(found - column_.begin()) : npos;
}

void BlockSparseMatrix::setZero() {
  std::fill(values_.begin(), values_.end(), 0.0);
}

void BlockSparseMatrix::assign(const Eigen::SparseMatrix<double>& m) {
  if (m.nonZeros() != patternNonZeros_ || !m.isCompressed() ||
      m.rows() != static_cast<Eigen::Index>(blockRows() * w_) || m.cols() != m.rows()) {
    throw std::logic_error(
        "BlockSparseMatrix::assign: the matrix does not have the pattern's structure");
  }
  setZero();  // entries of whole blocks that the pattern does not cover
  const double* value = m.valuePtr();
  for (std::size_t k = 0; k < slotOfEntry_.size(); ++k) {
    if (slotOfEntry_[k] != npos) values_[slotOfEntry_[k]] = value[k];
  }
}

template <std::size_t W>
void BlockSparseMatrix::multiplyFull(std::span<const double> x, std::span<double> y) const {
  const std::size_t w = W == 0 ? w_ : W;
  const double* value = values_.data();
  for (std::size_t b = 0; b + 1 < rowStart_.size(); ++b) {
    double sum[W == 0 ? 1 : W] = {};
    std::span<double> out = y.subspan(b * w, w);
    if constexpr (W == 0) std::fill(out.begin(), out.end(), 0.0);
    for (std::size_t k = rowStart_[b]; k < rowStart_[b + 1]; ++k) {
      const double* xb = x.data() + column_[k] * w;
      const double* block = value + k * w * w;
      for (std::size_t i = 0; i < w; ++i) {
        double s = 0;
        for (std::size_t j = 0; j < w; ++j)
          s += block[i * w + j] * xb[j];
        if constexpr (W == 0) {
          out[i] += s;
        } else {
          sum[i] += s;
        }
      }
    }
    if constexpr (W != 0) std::copy(sum, sum + W, out.begin());
  }
}

template <std::size_t W>
void BlockSparseMatrix::multiplyUpper(std::span<const double> x, std::span<double> y) const {
  // Row b gives y_b += B x_j for each of its blocks and, above the diagonal, y_j += B^T x_b.
  // Rows are visited in order and each row's first block is its diagonal one (columns
  // ascend, none below the diagonal), so y_b holds the earlier rows' transposed parts when
  // row b starts, and is summed in registers while row b only adds to later y_j.
  const std::size_t w = W == 0 ? w_ : W;
  constexpr std::size_t kMax = W == 0 ? 16 : W;
  const double* value = values_.data();
  const double* xs = x.data();
  double* ys = y.data();
  std::fill(y.begin(), y.end(), 0.0);
  for (std::size_t b = 0; b + 1 < rowStart_.size(); ++b) {
    double xb[kMax], yb[kMax];
    for (std::size_t r = 0; r < w; ++r) {
      xb[r] = xs[b * w + r];
      yb[r] = ys[b * w + r];
    }
    std::size_t k = rowStart_[b];
    {
      const double* block = value + k * w * w;  // the diagonal block
      for (std::size_t r = 0; r < w; ++r) {
        for (std::size_t c = 0; c < w; ++c)
          yb[r] += block[r * w + c] * xb[c];
      }
    }
    for (++k; k < rowStart_[b + 1]; ++k) {
      const std::size_t j = column_[k];
      const double* block = value + k * w * w;
      const double* xj = xs + j * w;
      double* yj = ys + j * w;
      double t[kMax] = {};
      for (std::size_t r = 0; r < w; ++r) {
        for (std::size_t c = 0; c < w; ++c) {
          yb[r] += block[r * w + c] * xj[c];
          t[c] += block[r * w + c] * xb[r];
        }
      }
      for (std::size_t c = 0; c < w; ++c)
        yj[c] += t[c];
    }
    for (std::size_t r = 0; r < w; ++r)
      ys[b * w + r] = yb[r];
  }
}

namespace {

// The 3x3 kernel of the symmetric product, on two-wide vectors (double2.hpp).
void multiplyUpper3(std::span<const std::size_t> rowStart, const std::uint32_t* column,
                    const double* value, const double* x, double* y, std::size_t rows) {
  std::fill(y, y + 3 * rows, 0.0);
  for (std::size_t b = 0; b < rows; ++b) {
    const double* xb = x + 3 * b;
    detail::BlockRowSum3 sum;
    std::size_t k = rowStart[b];
    sum.add(value + 9 * k, xb);  // the diagonal block comes first in its row
    for (++k; k < rowStart[b + 1]; ++k) {
      const double* B = value + 9 * k;
      const std::size_t j = column[k];
      sum.add(B, x + 3 * j);
      detail::addTransposed3(B, xb, 1.0, y + 3 * j);  // y_j += B^T x_b
    }
    double* yb = y + 3 * b;
    yb[0] += sum.sum0();
    yb[1] += sum.sum1();
    yb[2] += sum.sum2();
  }
}

// Block rows per chunk of a product shared among threads.
constexpr std::size_t kRowGrain = 512;

// multiplyUpper3 for rows [begin, end), each gathering its transposed parts from the column
// structure: y_b is 0, plus B^T x_r for the blocks (r, b) above the diagonal in the order of r,
// plus row b's sum, the very additions, in the same order, that multiplyUpper3 makes.
void gatherUpper3(std::span<const std::size_t> rowStart, const std::uint32_t* column,
                  const std::size_t* transposeStart, const std::size_t* transposeBlock,
                  const std::uint32_t* transposeRow, const double* value, const double* x,
                  double* y, std::size_t begin, std::size_t end) {
  for (std::size_t b = begin; b < end; ++b) {
    double* yb = y + 3 * b;
    yb[0] = yb[1] = yb[2] = 0.0;
    for (std::size_t e = transposeStart[b]; e < transposeStart[b + 1]; ++e)
      detail::addTransposed3(value + 9 * transposeBlock[e], x + 3 * transposeRow[e], 1.0, yb);
    detail::BlockRowSum3 sum;
    for (std::size_t k = rowStart[b]; k < rowStart[b + 1]; ++k)
      sum.add(value + 9 * k, x + 3 * column[k]);
    yb[0] += sum.sum0();
    yb[1] += sum.sum1();
    yb[2] += sum.sum2();
  }
}

}  // namespace

void BlockSparseMatrix::multiply(std::span<const double> x, std::span<double> y) const {
  const bool upper = storage_ == BlockStorage::upper;
  const std::size_t rows = blockRows();
  if (w_ == 3 && upper && threads() > 1 && chunkCount(rows, kRowGrain) > 1) {
    parallelFor(rows, kRowGrain, [&](std::size_t begin, std::size_t end) {
      gatherUpper3(rowStart_, column_.data(), transposeStart_.data(), transposeBlock_.data(),
                   transposeRow_.data(), values_.data(), x.data(), y.data(), begin, end);
    });
  } else if (w_ == 3 && upper) {
    multiplyUpper3(rowStart_, column_.data(), values_.data(), x.data(), y.data(), rows);
  } else if (w_ == 3) {
    multiplyFull<3>(x, y);
  } else {
    upper ? multiplyUpper<0>(x, y) : multiplyFull<0>(x, y);
  }
}

}  // namespace phase
