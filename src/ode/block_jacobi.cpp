#include "block_jacobi.hpp"

#include <algorithm>
#include <cmath>

namespace phase::detail {
namespace {

// The inverse of a symmetric 3x3 block given by its lower triangle (as the Cholesky path reads
// it), by the adjugate; false, leaving `inverse` unspecified, unless the block is positive
// definite (Sylvester: the leading minors are positive).
bool invertDefinite3(const double* m, double* inverse) {
  const double a = m[0], b = m[3], c = m[6], d = m[4], e = m[7], f = m[8];  // [a b c; b d e; c e f]
  const double minor2 = a * d - b * b;
  const double c00 = d * f - e * e, c01 = c * e - b * f, c02 = b * e - c * d;
  const double det = a * c00 + b * c01 + c * c02;
  if (!(a > 0 && minor2 > 0 && det > 0)) return false;
  const double r = 1.0 / det;
  inverse[0] = c00 * r;
  inverse[1] = inverse[3] = c01 * r;
  inverse[2] = inverse[6] = c02 * r;
  inverse[4] = (a * f - c * c) * r;
  inverse[5] = inverse[7] = (b * c - a * e) * r;
  inverse[8] = minor2 * r;
  return true;
}

}  // namespace

void BlockFilter::resize(std::size_t blocks, std::size_t w) {
  w_ = w;
  S_.resize(blocks * w * w);
  kind_.resize(blocks);
}

void BlockFilter::fromDofFilter(std::span<const double> s) {
  const std::size_t w = w_;
  std::fill(S_.begin(), S_.end(), 0.0);
  nonIdentity_ = 0;
  for (std::size_t b = 0; b < kind_.size(); ++b) {
    bool allOne = true, allZero = true;
    for (std::size_t i = 0; i < w; ++i) {
      const double v = s[b * w + i];
      S_[b * w * w + i * (w + 1)] = v;
      allOne = allOne && v == 1.0;
      allZero = allZero && v == 0.0;
    }
    kind_[b] = allOne ? identity : allZero ? zero : general;
    if (!allOne) ++nonIdentity_;
  }
}

void BlockFilter::classify() {
  const std::size_t w = w_;
  nonIdentity_ = 0;
  for (std::size_t b = 0; b < kind_.size(); ++b) {
    const double* S = S_.data() + b * w * w;
    bool isIdentity = true, isZero = true;
    for (std::size_t i = 0; i < w; ++i) {
      for (std::size_t j = 0; j < w; ++j) {
        const double v = S[i * w + j];
        isIdentity = isIdentity && v == (i == j ? 1.0 : 0.0);
        isZero = isZero && v == 0.0;
      }
    }
    kind_[b] = isIdentity ? identity : isZero ? zero : general;
    if (!isIdentity) ++nonIdentity_;
  }
}

void BlockFilter::apply(std::span<const double> x, std::span<double> y) const {
  const std::size_t w = w_;
  constexpr std::size_t kMax = 16;
  for (std::size_t b = 0; b < kind_.size(); ++b) {
    const std::size_t o = b * w;
    switch (kind_[b]) {
      case identity:
        if (y.data() != x.data()) {
          for (std::size_t i = 0; i < w; ++i)
            y[o + i] = x[o + i];
        }
        break;
      case zero:
        for (std::size_t i = 0; i < w; ++i)
          y[o + i] = 0;
        break;
      default: {
        double t[kMax];
        const double* S = S_.data() + b * w * w;
        for (std::size_t i = 0; i < w; ++i) {
          double sum = 0;
          for (std::size_t j = 0; j < w; ++j)
            sum += S[i * w + j] * x[o + j];
          t[i] = sum;
        }
        for (std::size_t i = 0; i < w; ++i)
          y[o + i] = t[i];
      }
    }
  }
}

void BlockJacobi::factor(const BlockSparseMatrix& A, const BlockFilter& filter, bool diagonalOnly) {
  const std::size_t w = A.blockWidth(), blocks = A.blockRows();
  w_ = w;
  inverse_.resize(blocks * w * w);
  scratch_.resize(2 * w * w);
  allDefinite_ = !diagonalOnly;
  for (std::size_t b = 0; b < blocks; ++b) {
    const double* block = A.block(A.diagonalBlock(b));
    const BlockFilter::Kind kind = filter.kind(b);
    if (w == 3 && !diagonalOnly && kind == BlockFilter::identity &&
        invertDefinite3(block, inverse_.data() + b * 9)) {
      continue;  // the common case, in closed form
    }
    double* L = scratch_.data();
    double* T = scratch_.data() + w * w;
    // The filtered block S D S + (I - S): the identity on the constrained directions.
    if (kind == BlockFilter::identity) {
      std::copy(block, block + w * w, L);
    } else if (kind == BlockFilter::zero) {
      for (std::size_t i = 0; i < w; ++i) {
        for (std::size_t j = 0; j < w; ++j)
          L[i * w + j] = i == j ? 1.0 : 0.0;
      }
    } else {
      const double* S = filter.block(b);
      for (std::size_t i = 0; i < w; ++i) {  // T = D S
        for (std::size_t j = 0; j < w; ++j) {
          double sum = 0;
          for (std::size_t k = 0; k < w; ++k)
            sum += block[i * w + k] * S[k * w + j];
          T[i * w + j] = sum;
        }
      }
      for (std::size_t i = 0; i < w; ++i) {  // L = S T + I - S
        for (std::size_t j = 0; j < w; ++j) {
          double sum = 0;
          for (std::size_t k = 0; k < w; ++k)
            sum += S[i * w + k] * T[k * w + j];
          L[i * w + j] = sum + (i == j ? 1.0 : 0.0) - S[i * w + j];
        }
      }
      for (std::size_t i = 0; i < w; ++i) {  // exactly symmetric
        for (std::size_t j = 0; j < i; ++j)
          L[j * w + i] = L[i * w + j] = 0.5 * (L[i * w + j] + L[j * w + i]);
      }
      if (w == 3 && !diagonalOnly && invertDefinite3(L, inverse_.data() + b * 9)) continue;
    }
    std::copy(L, L + w * w, T);  // T keeps the filtered block for the fallback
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
      allDefinite_ = false;
      for (std::size_t i = 0; i < w; ++i) {
        for (std::size_t j = 0; j < w; ++j) {
          const double a = std::abs(T[i * w + i]);
          inverse[i * w + j] = i != j ? 0.0 : (a == 0.0 ? 1.0 : 1.0 / a);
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

double BlockJacobi::apply(const BlockFilter& filter, std::span<const double> r,
                          std::span<double> z) const {
  const std::size_t w = w_;
  constexpr std::size_t kMax = 16;
  double dot = 0;
  for (std::size_t b = 0; b * w < r.size(); ++b) {
    const double* inverse = inverse_.data() + b * w * w;
    const std::size_t o = b * w;
    const BlockFilter::Kind kind = filter.kind(b);
    if (kind == BlockFilter::zero) {
      for (std::size_t i = 0; i < w; ++i)
        z[o + i] = 0;
      continue;
    }
    if (kind == BlockFilter::identity) {
      for (std::size_t i = 0; i < w; ++i) {
        double s = 0;
        for (std::size_t j = 0; j < w; ++j)
          s += inverse[i * w + j] * r[o + j];
        z[o + i] = s;
        dot += r[o + i] * s;
      }
      continue;
    }
    const double* S = filter.block(b);
    double t[kMax], u[kMax];
    for (std::size_t i = 0; i < w; ++i) {  // t = S r
      double s = 0;
      for (std::size_t j = 0; j < w; ++j)
        s += S[i * w + j] * r[o + j];
      t[i] = s;
    }
    for (std::size_t i = 0; i < w; ++i) {  // u = D^-1 t
      double s = 0;
      for (std::size_t j = 0; j < w; ++j)
        s += inverse[i * w + j] * t[j];
      u[i] = s;
    }
    for (std::size_t i = 0; i < w; ++i) {  // z = S u
      double s = 0;
      for (std::size_t j = 0; j < w; ++j)
        s += S[i * w + j] * u[j];
      z[o + i] = s;
      dot += r[o + i] * s;
    }
  }
  return dot;
}

}  // namespace phase::detail
