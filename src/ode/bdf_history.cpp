#include "bdf_history.hpp"

#include <algorithm>
#include <array>

namespace phase::detail {
namespace {

using Square = std::array<std::array<double, BackwardDifferences::kMaxOrder + 1>,
                          BackwardDifferences::kMaxOrder + 1>;

/// R_ij = prod_{m=1..i} (m - 1 - factor j) / m for i, j = 0..order (R_0j = 1): the map from
/// backward differences at spacing h to those at spacing factor * h (with U = R(1), U^2 = I).
Square resampling(int order, double factor) {
  Square r{};
  for (int j = 0; j <= order; ++j) {
    r[0][static_cast<std::size_t>(j)] = 1;
    for (int i = 1; i <= order; ++i) {
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      r[ui][uj] = r[ui - 1][uj] * (i - 1 - factor * j) / i;
    }
  }
  return r;
}

}  // namespace

void BackwardDifferences::resize(std::size_t n) {
  n_ = n;
  d_.assign(static_cast<std::size_t>(kRows) * n, 0.0);
  work_.assign(static_cast<std::size_t>(kMaxOrder + 1) * n, 0.0);
}

void BackwardDifferences::start(std::span<const double> y, std::span<const double> f, double h) {
  std::fill(d_.begin(), d_.end(), 0.0);
  auto y0 = row(0), y1 = row(1);
  for (std::size_t i = 0; i < n_; ++i) {
    y0[i] = y[i];
    y1[i] = h * f[i];
  }
}

void BackwardDifferences::rescale(int order, double factor) {
  const Square r = resampling(order, factor), u = resampling(order, 1.0);
  const auto k = static_cast<std::size_t>(order);
  Square ru{};
  for (std::size_t i = 0; i <= k; ++i)
    for (std::size_t j = 0; j <= k; ++j)
      for (std::size_t m = 0; m <= k; ++m)
        ru[i][j] += r[i][m] * u[m][j];
  // Row 0 maps to itself (ru[i][0] = delta_i0): only rows 1..order change.
  for (std::size_t j = 1; j <= k; ++j) {
    double* out = work_.data() + j * n_;
    std::fill(out, out + n_, 0.0);
    for (std::size_t i = 1; i <= k; ++i) {
      const double c = ru[i][j];
      const double* in = d_.data() + i * n_;
      for (std::size_t c0 = 0; c0 < n_; ++c0)
        out[c0] += c * in[c0];
    }
  }
  std::copy(work_.begin() + static_cast<std::ptrdiff_t>(n_),
            work_.begin() + static_cast<std::ptrdiff_t>((k + 1) * n_),
            d_.begin() + static_cast<std::ptrdiff_t>(n_));
}

void BackwardDifferences::update(int order, std::span<const double> d,
                                 std::span<const double> yNew) {
  auto next = row(order + 1), after = row(order + 2);
  for (std::size_t i = 0; i < n_; ++i) {
    after[i] = d[i] - next[i];
    next[i] = d[i];
  }
  for (int j = order; j >= 0; --j) {
    auto lower = row(j);
    const auto upper = row(j + 1);
    for (std::size_t i = 0; i < n_; ++i)
      lower[i] += upper[i];
  }
  // Row 0 is y_new as the driver has it (the sum above may differ in its last bit).
  std::copy(yNew.begin(), yNew.end(), row(0).begin());
}

void BackwardDifferences::interpolate(int order, double tn, double h, double tau,
                                      std::span<double> out) const {
  // p(tau) = y_n + sum_j row_j prod_{m<j} (tau - (tn - m h)) / ((m + 1) h): Newton's form on
  // the grid tn, tn - h, ..., tn - order h.
  const auto y0 = row(0);
  std::copy(y0.begin(), y0.end(), out.begin());
  double product = 1;
  for (int j = 1; j <= order; ++j) {
    product *= (tau - (tn - (j - 1) * h)) / (j * h);
    const auto dj = row(j);
    for (std::size_t i = 0; i < n_; ++i)
      out[i] += product * dj[i];
  }
}

}  // namespace phase::detail
