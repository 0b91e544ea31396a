#pragma once
// The stiff reference problems of tests/data, written against the solver side alone.
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "phase/ode/jacobian.hpp"
#include "phase/ode/ode_system.hpp"

namespace phase::test {

/// Robertson (IVP test set ROBER), with its analytic Jacobian.
class Robertson final : public OdeSystem, public JacobianProvider {
 public:
  std::size_t dimension() const override { return 3; }
  void getState(std::span<double> X) const override { std::copy(y_, y_ + 3, X.begin()); }
  void setState(std::span<const double> X) override { std::copy(X.begin(), X.end(), y_); }
  void evaluateDerivatives(std::span<const double> y, double, std::span<double> f) const override {
    f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    f[2] = 3e7 * y[1] * y[1];
    f[1] = -f[0] - f[2];
  }
  Eigen::SparseMatrix<double> jacobianPattern() const override {
    Eigen::SparseMatrix<double> p(3, 3);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        p.insert(r, c) = 1;
    p.makeCompressed();
    return p;
  }
  void jacobian(std::span<const double> y, double, Eigen::SparseMatrix<double>& J) const override {
    J.coeffRef(0, 0) = -0.04;
    J.coeffRef(0, 1) = 1e4 * y[2];
    J.coeffRef(0, 2) = 1e4 * y[1];
    J.coeffRef(2, 0) = 0;
    J.coeffRef(2, 1) = 6e7 * y[1];
    J.coeffRef(2, 2) = 0;
    for (int c = 0; c < 3; ++c)
      J.coeffRef(1, c) = -J.coeffRef(0, c) - J.coeffRef(2, c);
  }
  bool autonomous() const override { return true; }

 private:
  double y_[3] = {1, 0, 0};
};

/// Robertson as a plain OdeSystem (no Jacobian: the solver differences f).
inline auto robertsonWithoutJacobian() {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
        f[2] = 3e7 * y[1] * y[1];
        f[1] = -f[0] - f[2];
      },
      {1, 0, 0});
}

/// `system` (autonomous, at most 8 equations) with a dense analytic Jacobian: jac(y, J) writes
/// df/dy row by row into J[r * n + c].
template <class System, class Jac>
class WithJacobian final : public OdeSystem, public JacobianProvider {
 public:
  WithJacobian(System system, Jac jac) : system_(std::move(system)), jac_(jac) {}
  std::size_t dimension() const override { return system_.dimension(); }
  void getState(std::span<double> X) const override { system_.getState(X); }
  void setState(std::span<const double> X) override { system_.setState(X); }
  void evaluateDerivatives(std::span<const double> y, double t,
                           std::span<double> f) const override {
    system_.evaluateDerivatives(y, t, f);
  }
  Eigen::SparseMatrix<double> jacobianPattern() const override {
    const auto n = static_cast<int>(dimension());
    Eigen::SparseMatrix<double> p(n, n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        p.insert(r, c) = 1;
    p.makeCompressed();
    return p;
  }
  void jacobian(std::span<const double> y, double, Eigen::SparseMatrix<double>& J) const override {
    const auto n = static_cast<int>(dimension());
    std::array<double, 64> dense{};
    jac_(y, dense.data());
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        J.coeffRef(r, c) = dense[static_cast<std::size_t>(r * n + c)];
  }
  bool autonomous() const override { return true; }

 private:
  System system_;
  Jac jac_;
};

template <class System, class Jac>
WithJacobian<System, Jac> withJacobian(System system, Jac jac) {
  return {std::move(system), jac};
}

/// HIRES (IVP test set), 8 equations; no Jacobian offered (finite differences are used).
inline auto hires() {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = -1.71 * y[0] + 0.43 * y[1] + 8.32 * y[2] + 0.0007;
        f[1] = 1.71 * y[0] - 8.75 * y[1];
        f[2] = -10.03 * y[2] + 0.43 * y[3] + 0.035 * y[4];
        f[3] = 8.32 * y[1] + 1.71 * y[2] - 1.12 * y[3];
        f[4] = -1.745 * y[4] + 0.43 * (y[5] + y[6]);
        f[5] = -280 * y[5] * y[7] + 0.69 * y[3] + 1.71 * y[4] - 0.43 * y[5] + 0.69 * y[6];
        f[6] = 280 * y[5] * y[7] - 1.81 * y[6];
        f[7] = -f[6];
      },
      {1, 0, 0, 0, 0, 0, 0, 0.0057});
}

/// OREGO (the Oregonator of Field & Noyes, IVP test set), 3 equations; finite differences.
inline auto orego() {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        const double s = 77.27, w = 0.161, q = 8.375e-6;
        f[0] = s * (y[1] + y[0] * (1 - q * y[0] - y[1]));
        f[1] = (y[2] - (1 + y[0]) * y[1]) / s;
        f[2] = w * (y[0] - y[2]);
      },
      {1, 2, 3});
}

/// Van der Pol at epsilon = 1e-6 (Hairer & Wanner, "Solving ODEs II", problem VDPOL):
/// y1' = y2, y2' = ((1 - y1^2) y2 - y1) / epsilon, y(0) = (2, 0), on [0, 2].
inline auto vanDerPol() {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = y[1];
        f[1] = ((1 - y[0] * y[0]) * y[1] - y[0]) / 1e-6;
      },
      {2, 0});
}

/// HIRES, the Oregonator and Van der Pol with their analytic Jacobians.
inline auto hiresWithJacobian() {
  return withJacobian(hires(), [](std::span<const double> y, double* J) {
    auto at = [J](int r, int c) -> double& { return J[r * 8 + c]; };
    at(0, 0) = -1.71;
    at(0, 1) = 0.43;
    at(0, 2) = 8.32;
    at(1, 0) = 1.71;
    at(1, 1) = -8.75;
    at(2, 2) = -10.03;
    at(2, 3) = 0.43;
    at(2, 4) = 0.035;
    at(3, 1) = 8.32;
    at(3, 2) = 1.71;
    at(3, 3) = -1.12;
    at(4, 4) = -1.745;
    at(4, 5) = 0.43;
    at(4, 6) = 0.43;
    at(5, 3) = 0.69;
    at(5, 4) = 1.71;
    at(5, 5) = -280 * y[7] - 0.43;
    at(5, 6) = 0.69;
    at(5, 7) = -280 * y[5];
    at(6, 5) = 280 * y[7];
    at(6, 6) = -1.81;
    at(6, 7) = 280 * y[5];
    for (int c = 0; c < 8; ++c)
      at(7, c) = -at(6, c);
  });
}

inline auto oregoWithJacobian() {
  return withJacobian(orego(), [](std::span<const double> y, double* J) {
    const double s = 77.27, w = 0.161, q = 8.375e-6;
    J[0] = s * (1 - 2 * q * y[0] - y[1]);
    J[1] = s * (1 - y[0]);
    J[2] = 0;
    J[3] = -y[1] / s;
    J[4] = -(1 + y[0]) / s;
    J[5] = 1 / s;
    J[6] = w;
    J[7] = 0;
    J[8] = -w;
  });
}

inline auto vanDerPolWithJacobian() {
  return withJacobian(vanDerPol(), [](std::span<const double> y, double* J) {
    J[0] = 0;
    J[1] = 1;
    J[2] = (-2 * y[0] * y[1] - 1) / 1e-6;
    J[3] = (1 - y[0] * y[0]) / 1e-6;
  });
}

/// y(2) of vanDerPol(), as published with the problem (Hairer's test set; the same digits
/// are used by the Radau5 and ODE.jl test suites). Not in tests/data.
inline constexpr double kVanDerPolAt2[2] = {1.706167732170483, -0.8928097010247975};

}  // namespace phase::test
