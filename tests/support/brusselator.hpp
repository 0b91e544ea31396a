#pragma once
// The 2-D Brusselator with diffusion (Hairer, Norsett & Wanner, "Solving ODEs I", section II.10,
// and the BRUSS-2D of Hairer & Wanner II, section IV.10), by the method of lines on a periodic
// N x N grid: for the cells (i, j), x_i = i / N, y_j = j / N, i, j = 0 .. N-1,
//   u' = A + u^2 v - (B + 1) u + alpha N^2 (u_E + u_W + u_N + u_S - 4 u)
//   v' = B u - u^2 v          + alpha N^2 (v_E + v_W + v_N + v_S - 4 v)
// with A = 1, B = 3.4, alpha = 0.002 (the grid spacing of a periodic grid is 1 / N, hence
// N^2), from Hairer–Norsett–Wanner's initial condition u = 0.5 + y_j, v = 1 + 5 x_i (on a
// periodic grid it jumps where y and x wrap). State layout interleaved per cell:
// X[2k] = u, X[2k + 1] = v with k = j N + i. 2 N^2 equations, 12 N^2 non-zeros in J.
// A JacobianProvider (pattern and analytic J) and a PreconditionerProvider (block diagonal:
// each cell's own 2 x 2 block of I - gamma J, i.e. the reaction and the diffusion's diagonal;
// or a symmetric block Gauss–Seidel sweep, see BrusselatorPreconditioner).
// Header-only, for tests and benches. `withJacobian = false` offers the pattern only.
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "phase/ode/jacobian.hpp"
#include "phase/ode/ode_system.hpp"

namespace phase::test {

/// What Brusselator2D's PreconditionerProvider applies: the inverse of each cell's 2 x 2 block
/// of I - gamma J, or one symmetric block Gauss–Seidel sweep (forward, then backward, from 0)
/// over the whole of I - gamma J, which also approximates the diffusion between cells.
enum class BrusselatorPreconditioner { blockDiagonal, symmetricGaussSeidel };

class Brusselator2D final : public OdeSystem,
                            public JacobianProvider,
                            public PreconditionerProvider {
 public:
  static constexpr double kA = 1.0, kB = 3.4;

  explicit Brusselator2D(
      int N, bool withJacobian = true, double alpha = 0.002,
      BrusselatorPreconditioner preconditioner = BrusselatorPreconditioner::blockDiagonal)
      : N_(N),
        withJacobian_(withJacobian),
        alpha_(alpha),
        D_(alpha * N * N),
        preconditioner_(preconditioner),
        X_(2 * static_cast<std::size_t>(N) * static_cast<std::size_t>(N)),
        blocks_(2 * X_.size()) {
    for (int j = 0; j < N; ++j) {
      for (int i = 0; i < N; ++i) {
        const std::size_t k = cell(i, j);
        X_[2 * k] = 0.5 + static_cast<double>(j) / N;
        X_[2 * k + 1] = 1 + 5 * static_cast<double>(i) / N;
      }
    }
  }

  int gridSize() const { return N_; }
  double alpha() const { return alpha_; }

  std::size_t dimension() const override { return X_.size(); }
  void getState(std::span<double> X) const override { std::copy(X_.begin(), X_.end(), X.begin()); }
  void setState(std::span<const double> X) override { std::copy(X.begin(), X.end(), X_.begin()); }

  void evaluateDerivatives(std::span<const double> X, double, std::span<double> f) const override {
    for (int j = 0; j < N_; ++j) {
      const int jn = j + 1 == N_ ? 0 : j + 1, js = j == 0 ? N_ - 1 : j - 1;
      for (int i = 0; i < N_; ++i) {
        const int ie = i + 1 == N_ ? 0 : i + 1, iw = i == 0 ? N_ - 1 : i - 1;
        const std::size_t k = cell(i, j), e = cell(ie, j), w = cell(iw, j), n = cell(i, jn),
                          s = cell(i, js);
        const double u = X[2 * k], v = X[2 * k + 1];
        const double uuv = u * u * v;
        const double lu = X[2 * e] + X[2 * w] + X[2 * n] + X[2 * s] - 4 * u;
        const double lv = X[2 * e + 1] + X[2 * w + 1] + X[2 * n + 1] + X[2 * s + 1] - 4 * v;
        f[2 * k] = kA + uuv - (kB + 1) * u + D_ * lu;
        f[2 * k + 1] = kB * u - uuv + D_ * lv;
      }
    }
  }

  Eigen::SparseMatrix<double> jacobianPattern() const override {
    const auto n = static_cast<Eigen::Index>(dimension());
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<std::size_t>(6 * n));
    for (int j = 0; j < N_; ++j) {
      for (int i = 0; i < N_; ++i) {
        const auto k = static_cast<int>(cell(i, j));
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b)
            entries.emplace_back(2 * k + a, 2 * k + b, 1.0);
        for (const std::size_t m : neighbours(i, j)) {
          for (int a = 0; a < 2; ++a)
            entries.emplace_back(2 * k + a, 2 * static_cast<int>(m) + a, 1.0);
        }
      }
    }
    Eigen::SparseMatrix<double> p(n, n);
    p.setFromTriplets(entries.begin(), entries.end());  // N = 1, 2: repeated neighbours summed
    p.makeCompressed();
    return p;
  }
  bool hasJacobian() const override { return withJacobian_; }
  /// Writes each structural entry from its (row, column): no allocation, any ordering of J.
  void jacobian(std::span<const double> X, double, Eigen::SparseMatrix<double>& J) const override {
    for (Eigen::Index c = 0; c < J.outerSize(); ++c) {
      const std::size_t kc = static_cast<std::size_t>(c) / 2;
      for (Eigen::SparseMatrix<double>::InnerIterator it(J, c); it; ++it) {
        const auto r = static_cast<std::size_t>(it.row());
        const std::size_t kr = r / 2;
        const bool sameSpecies = r % 2 == static_cast<std::size_t>(c) % 2;
        double value = 0;
        if (kr == kc) {
          value = reaction(X, kr, r % 2, static_cast<std::size_t>(c) % 2);
          if (sameSpecies) value -= 4 * D_;
        }
        if (sameSpecies) value += D_ * static_cast<double>(links(kr, kc));
        it.valueRef() = value;
      }
    }
  }
  bool autonomous() const override { return true; }

  /// Each cell's 2 x 2 block of I - gamma J, inverted in place.
  bool setupPreconditioner(std::span<const double> X, double, double gamma) const override {
    gamma_ = gamma;
    const std::size_t cells = X.size() / 2;
    for (std::size_t k = 0; k < cells; ++k) {
      const double a = 1 - gamma * (reaction(X, k, 0, 0) - 4 * D_);
      const double b = -gamma * reaction(X, k, 0, 1);
      const double c = -gamma * reaction(X, k, 1, 0);
      const double d = 1 - gamma * (reaction(X, k, 1, 1) - 4 * D_);
      const double det = a * d - b * c;
      if (det == 0 || !std::isfinite(det)) return false;
      double* block = &blocks_[4 * k];
      block[0] = d / det;
      block[1] = -b / det;
      block[2] = -c / det;
      block[3] = a / det;
    }
    return true;
  }
  void applyPreconditioner(std::span<const double> r, std::span<double> z) const override {
    if (preconditioner_ == BrusselatorPreconditioner::blockDiagonal) {
      const std::size_t cells = r.size() / 2;
      for (std::size_t k = 0; k < cells; ++k)
        solveBlock(k, r[2 * k], r[2 * k + 1], z);
      return;
    }
    // z_k = B_k^-1 (r_k + gamma D sum_neighbours z_m): forward over the cells, then backward.
    std::fill(z.begin(), z.end(), 0.0);
    const double c = gamma_ * D_;
    const auto sweep = [&](int i, int j) {
      const std::size_t k = cell(i, j);
      double su = 0, sv = 0;
      for (const std::size_t m : neighbours(i, j)) {
        su += z[2 * m];
        sv += z[2 * m + 1];
      }
      solveBlock(k, r[2 * k] + c * su, r[2 * k + 1] + c * sv, z);
    };
    for (int j = 0; j < N_; ++j)
      for (int i = 0; i < N_; ++i)
        sweep(i, j);
    for (int j = N_ - 1; j >= 0; --j)
      for (int i = N_ - 1; i >= 0; --i)
        sweep(i, j);
  }

 private:
  void solveBlock(std::size_t k, double r0, double r1, std::span<double> z) const {
    const double* block = &blocks_[4 * k];
    z[2 * k] = block[0] * r0 + block[1] * r1;
    z[2 * k + 1] = block[2] * r0 + block[3] * r1;
  }
  std::size_t cell(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(N_) + static_cast<std::size_t>(i);
  }
  std::array<std::size_t, 4> neighbours(int i, int j) const {
    const int ie = i + 1 == N_ ? 0 : i + 1, iw = i == 0 ? N_ - 1 : i - 1;
    const int jn = j + 1 == N_ ? 0 : j + 1, js = j == 0 ? N_ - 1 : j - 1;
    return {cell(ie, j), cell(iw, j), cell(i, jn), cell(i, js)};
  }
  /// How many of cell kr's four neighbours are cell kc (0 or 1 for N >= 3).
  int links(std::size_t kr, std::size_t kc) const {
    const int i = static_cast<int>(kr % static_cast<std::size_t>(N_));
    const int j = static_cast<int>(kr / static_cast<std::size_t>(N_));
    int count = 0;
    for (const std::size_t m : neighbours(i, j))
      count += m == kc ? 1 : 0;
    return count;
  }
  /// d(reaction of species a in cell k) / d(species b of cell k).
  static double reaction(std::span<const double> X, std::size_t k, std::size_t a, std::size_t b) {
    const double u = X[2 * k], v = X[2 * k + 1];
    if (a == 0) return b == 0 ? 2 * u * v - (kB + 1) : u * u;
    return b == 0 ? kB - 2 * u * v : -u * u;
  }

  int N_;
  bool withJacobian_;
  double alpha_, D_;
  BrusselatorPreconditioner preconditioner_;
  std::vector<double> X_;
  mutable std::vector<double> blocks_;  // the preconditioner's inverted 2 x 2 blocks
  mutable double gamma_ = 0;            // of the last setupPreconditioner
};

}  // namespace phase::test
