#include "gmres.hpp"

#include <algorithm>
#include <cmath>

namespace phase::detail {

void Gmres::resize(std::size_t n, int m) {
  if (n == n_ && m == m_) return;
  n_ = n;
  m_ = std::max(m, 1);
  const auto m1 = static_cast<std::size_t>(m_) + 1;
  V_.assign(m1 * n, 0.0);
  H_.assign(m1 * static_cast<std::size_t>(m_), 0.0);
  cs_.assign(m1, 0.0);
  sn_.assign(m1, 0.0);
  g_.assign(m1, 0.0);
  y_.assign(m1, 0.0);
  w_.assign(n, 0.0);
  z_.assign(n, 0.0);
  r_.assign(n, 0.0);
  inverseSquaredWeights_.assign(n, 1.0);
}

double Gmres::dot(std::span<const double> a, std::span<const double> b) const {
  double s = 0;
  for (std::size_t i = 0; i < n_; ++i)
    s += a[i] * b[i] * inverseSquaredWeights_[i];
  return n_ == 0 ? 0.0 : s / static_cast<double>(n_);
}

bool Gmres::solve(Operator& A, std::span<const double> weights, std::span<const double> b,
                  std::span<double> x, double tolerance, int restarts) {
  for (std::size_t i = 0; i < n_; ++i)
    inverseSquaredWeights_[i] = 1 / (weights[i] * weights[i]);
  iterations_ = 0;
  std::fill(x.begin(), x.end(), 0.0);
  std::copy(b.begin(), b.end(), r_.begin());
  double beta = std::sqrt(dot(r_, r_));
  residual_ = beta;
  if (!std::isfinite(beta)) return false;
  const auto m1 = static_cast<std::size_t>(m_) + 1;
  for (int cycle = 0; beta > tolerance; ++cycle) {
    if (cycle > restarts) return false;
    auto v0 = basis(0);
    for (std::size_t i = 0; i < n_; ++i)
      v0[i] = r_[i] / beta;
    std::fill(g_.begin(), g_.end(), 0.0);
    g_[0] = beta;
    int k = 0;  // basis vectors used for the update
    while (k < m_) {
      const int j = k;
      A.precondition(basis(j), z_);
      A.apply(z_, w_);
      ++iterations_;
      double* h = &H_[static_cast<std::size_t>(j) * m1];
      for (int i = 0; i <= j; ++i) {  // modified Gram–Schmidt
        const auto vi = basis(i);
        h[i] = dot(w_, vi);
        for (std::size_t l = 0; l < n_; ++l)
          w_[l] -= h[i] * vi[l];
      }
      const double norm = std::sqrt(dot(w_, w_));
      h[j + 1] = norm;
      if (!std::isfinite(norm)) return false;
      if (norm > 0) {
        auto next = basis(j + 1);
        for (std::size_t l = 0; l < n_; ++l)
          next[l] = w_[l] / norm;
      }
      for (int i = 0; i < j; ++i) {  // the earlier rotations on the new column
        const double a = h[i], c = h[i + 1];
        h[i] = cs_[static_cast<std::size_t>(i)] * a + sn_[static_cast<std::size_t>(i)] * c;
        h[i + 1] = -sn_[static_cast<std::size_t>(i)] * a + cs_[static_cast<std::size_t>(i)] * c;
      }
      const double d = std::hypot(h[j], h[j + 1]);
      const auto uj = static_cast<std::size_t>(j);
      cs_[uj] = d == 0 ? 1.0 : h[j] / d;
      sn_[uj] = d == 0 ? 0.0 : h[j + 1] / d;
      h[j] = d;
      h[j + 1] = 0;
      g_[uj + 1] = -sn_[uj] * g_[uj];
      g_[uj] *= cs_[uj];
      k = j + 1;
      residual_ = std::abs(g_[uj + 1]);
      if (residual_ <= tolerance || norm == 0) break;
    }
    // y = H^-1 g (upper triangular k x k), x += P^-1 (V y).
    for (int i = k - 1; i >= 0; --i) {
      double s = g_[static_cast<std::size_t>(i)];
      for (int l = i + 1; l < k; ++l)
        s -= H_[static_cast<std::size_t>(l) * m1 + static_cast<std::size_t>(i)] *
             y_[static_cast<std::size_t>(l)];
      const double diag = H_[static_cast<std::size_t>(i) * m1 + static_cast<std::size_t>(i)];
      if (diag == 0) return false;
      y_[static_cast<std::size_t>(i)] = s / diag;
    }
    std::fill(w_.begin(), w_.end(), 0.0);
    for (int i = 0; i < k; ++i) {
      const auto vi = basis(i);
      const double yi = y_[static_cast<std::size_t>(i)];
      for (std::size_t l = 0; l < n_; ++l)
        w_[l] += yi * vi[l];
    }
    A.precondition(w_, z_);
    for (std::size_t l = 0; l < n_; ++l)
      x[l] += z_[l];
    if (residual_ <= tolerance) return true;
    if (cycle == restarts) return false;
    // The true residual before a restart.
    A.apply(x, w_);
    for (std::size_t l = 0; l < n_; ++l)
      r_[l] = b[l] - w_[l];
    beta = std::sqrt(dot(r_, r_));
    residual_ = beta;
    if (!std::isfinite(beta)) return false;
  }
  return true;
}

}  // namespace phase::detail
