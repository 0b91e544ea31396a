#include "block_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace phase::detail {

void BlockMatrix::build(const Eigen::SparseMatrix<double>& pattern, std::size_t w) {
  const auto n = static_cast<std::size_t>(pattern.rows());
  if (w == 0 || n % w != 0 || pattern.cols() != pattern.rows() || !pattern.isCompressed())
    throw std::logic_error("BlockMatrix: pattern must be square, compressed, blocks of w");
  w_ = w;
  const std::size_t blockCount = n / w;
  std::vector<std::vector<std::size_t>> columns(blockCount);
  const auto* outer = pattern.outerIndexPtr();
  const auto* inner = pattern.innerIndexPtr();
  for (std::size_t b = 0; b < blockCount; ++b)
    columns[b].push_back(b);
  for (std::size_t c = 0; c < n; ++c) {
    for (auto e = outer[c]; e < outer[c + 1]; ++e)
      columns[static_cast<std::size_t>(inner[e]) / w].push_back(c / w);
  }
  rowStart_.assign(blockCount + 1, 0);
  column_.clear();
  diagonalSlot_.resize(blockCount);
  for (std::size_t b = 0; b < blockCount; ++b) {
    auto& row = columns[b];
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    rowStart_[b] = column_.size();
    diagonalSlot_[b] =
        (column_.size() +
         static_cast<std::size_t>(std::lower_bound(row.begin(), row.end(), b) - row.begin())) *
        w * w;
    column_.insert(column_.end(), row.begin(), row.end());
  }
  rowStart_[blockCount] = column_.size();
  values_.assign(column_.size() * w * w, 0.0);
  slotOfEntry_.resize(static_cast<std::size_t>(pattern.nonZeros()));
  for (std::size_t c = 0; c < n; ++c) {
    for (auto e = outer[c]; e < outer[c + 1]; ++e) {
      const auto r = static_cast<std::size_t>(inner[e]);
      const std::size_t br = r / w;
      const auto begin = column_.begin() + static_cast<std::ptrdiff_t>(rowStart_[br]);
      const auto end = column_.begin() + static_cast<std::ptrdiff_t>(rowStart_[br + 1]);
      const auto block =
          static_cast<std::size_t>(std::lower_bound(begin, end, c / w) - column_.begin());
      slotOfEntry_[static_cast<std::size_t>(e)] = block * w * w + (r % w) * w + c % w;
    }
  }
}

template <std::size_t W>
void BlockMatrix::multiplyBlocks(std::span<const double> x, std::span<double> y) const {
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

void BlockMatrix::multiply(std::span<const double> x, std::span<double> y) const {
  if (w_ == 3) {
    multiplyBlocks<3>(x, y);
  } else {
    multiplyBlocks<0>(x, y);
  }
}

void BlockJacobi::factor(const BlockMatrix& A, std::span<const double> filter, bool diagonalOnly) {
  const std::size_t w = A.blockWidth(), blocks = A.blocks();
  w_ = w;
  inverse_.resize(blocks * w * w);
  scratch_.resize(w * w);
  const auto values = A.values();
  for (std::size_t b = 0; b < blocks; ++b) {
    const double* block = values.data() + A.diagonalSlot(b);
    const double* s = filter.data() + b * w;
    double* L = scratch_.data();
    // The filtered block: fixed DOFs get an identity row and column.
    for (std::size_t i = 0; i < w; ++i) {
      for (std::size_t j = 0; j < w; ++j)
        L[i * w + j] = s[i] * s[j] * block[i * w + j] + (i == j && s[i] == 0.0 ? 1.0 : 0.0);
    }
    // Cholesky in place, lower triangle: L L^T = block.
    bool definite = !diagonalOnly;
    for (std::size_t j = 0; j < w && definite; ++j) {
      double d = L[j * w + j];
      for (std::size_t k = 0; k < j; ++k)
        d -= L[j * w + k] * L[j * w + k];
      if (!(d > 0)) {
        definite = false;
        break;
      }
      L[j * w + j] = std::sqrt(d);
      for (std::size_t i = j + 1; i < w; ++i) {
        double e = L[i * w + j];
        for (std::size_t k = 0; k < j; ++k)
          e -= L[i * w + k] * L[j * w + k];
        L[i * w + j] = e / L[j * w + j];
      }
    }
    double* inverse = inverse_.data() + b * w * w;
    if (!definite) {
      for (std::size_t i = 0; i < w; ++i) {
        for (std::size_t j = 0; j < w; ++j) {
          const double a = std::abs(block[i * w + i]);
          inverse[i * w + j] = i != j ? 0.0 : (s[i] == 0.0 || a == 0.0 ? 1.0 : 1.0 / a);
        }
      }
      continue;
    }
    // Column j of the inverse: solve L y = e_j, then L^T x = y.
    for (std::size_t j = 0; j < w; ++j) {
      for (std::size_t i = 0; i < w; ++i) {
        double y = i == j ? 1.0 : 0.0;
        for (std::size_t k = 0; k < i; ++k)
          y -= L[i * w + k] * inverse[k * w + j];
        inverse[i * w + j] = y / L[i * w + i];
      }
      for (std::size_t i = w; i-- > 0;) {
        double x = inverse[i * w + j];
        for (std::size_t k = i + 1; k < w; ++k)
          x -= L[k * w + i] * inverse[k * w + j];
        inverse[i * w + j] = x / L[i * w + i];
      }
    }
  }
}

double BlockJacobi::apply(std::span<const double> filter, std::span<const double> r,
                          std::span<double> z) const {
  const std::size_t w = w_;
  double dot = 0;
  for (std::size_t b = 0; b * w < r.size(); ++b) {
    const double* inverse = inverse_.data() + b * w * w;
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t d = b * w + i;
      double s = 0;
      for (std::size_t j = 0; j < w; ++j)
        s += inverse[i * w + j] * filter[b * w + j] * r[b * w + j];
      z[d] = filter[d] * s;
      dot += r[d] * z[d];
    }
  }
  return dot;
}

}  // namespace phase::detail
