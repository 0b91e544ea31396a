// Central finite differences in JacobianEvaluator: their error order on a known Jacobian
// (O(sigma^2) against forward differences' O(sigma)), their cost (two evaluations of f per
// colour), their accuracy at the default increments, and the automatic choice by rtol.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "phase/ode/jacobian.hpp"

namespace phase {
namespace {

// f = (sin(y0) y1, exp(y0) + y1^3 - y2, y1 y2^2) at (0.7, 1.3, -0.4): every entry has
// non-zero second and third derivatives along some column.
auto nonlinear() {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = std::sin(y[0]) * y[1];
        f[1] = std::exp(y[0]) + y[1] * y[1] * y[1] - y[2];
        f[2] = y[1] * y[2] * y[2];
      },
      {0.7, 1.3, -0.4});
}

const std::vector<double> kY{0.7, 1.3, -0.4};

Eigen::MatrixXd analytic() {
  Eigen::MatrixXd J(3, 3);
  J << std::cos(kY[0]) * kY[1], std::sin(kY[0]), 0,  //
      std::exp(kY[0]), 3 * kY[1] * kY[1], -1,        //
      0, kY[2] * kY[2], 2 * kY[1] * kY[2];
  return J;
}

/// Largest entry error of a difference Jacobian of nonlinear() at kY.
double jacobianError(JacobianEvaluator& evaluator) {
  auto system = nonlinear();
  std::vector<double> f(3);
  system.evaluateDerivatives(kY, 0.0, f);
  const Eigen::MatrixXd J(evaluator.evaluate(system, kY, 0.0, f));
  return (J - analytic()).cwiseAbs().maxCoeff();
}

/// The error with every increment sigma = 0.01 w (setScale with h = 0 and rtol = 1 puts each
/// increment at its cap of 1 % of the weight), so that the increment is the test's to choose.
double errorWithIncrement(DifferenceScheme scheme, double sigma) {
  JacobianEvaluator evaluator(JacobianSource::denseDifferences);
  evaluator.setDifferenceScheme(scheme);
  const std::vector<double> weights(3, 100 * sigma);
  evaluator.setScale(weights, 0.0, 1.0);
  return jacobianError(evaluator);
}

TEST(CentralDifferences, ErrorFallsWithTheSquareOfTheIncrementForwardWithTheIncrement) {
  // Increments 1e-3 and 1e-4: truncation (forward ~5e-4, central ~1e-7 at 1e-3) far above
  // rounding (u |f| / sigma ~ 1e-11), so the observed order is the scheme's.
  const double forwardOrder = std::log10(errorWithIncrement(DifferenceScheme::forward, 1e-3) /
                                         errorWithIncrement(DifferenceScheme::forward, 1e-4));
  const double centralOrder = std::log10(errorWithIncrement(DifferenceScheme::central, 1e-3) /
                                         errorWithIncrement(DifferenceScheme::central, 1e-4));
  EXPECT_NEAR(forwardOrder, 1.0, 0.1);
  EXPECT_NEAR(centralOrder, 2.0, 0.1);
  // And at the same increment central differences are far more accurate.
  EXPECT_LT(errorWithIncrement(DifferenceScheme::central, 1e-4),
            1e-3 * errorWithIncrement(DifferenceScheme::forward, 1e-4));
}

TEST(CentralDifferences, DefaultIncrementsAreGoodToAboutTheTwoThirdsPowerOfRoundoff) {
  // Unweighted increments: sqrt(u) max(|y|, 1) forward, cbrt(u) max(|y|, 1) central. The
  // best a forward difference reaches is ~sqrt(u) ~ 1.5e-8 of an entry of order 1; central
  // ones ~u^(2/3) ~ 4e-11.
  JacobianEvaluator forward(JacobianSource::denseDifferences);
  forward.setDifferenceScheme(DifferenceScheme::forward);
  JacobianEvaluator central(JacobianSource::denseDifferences);
  central.setDifferenceScheme(DifferenceScheme::central);
  const double ef = jacobianError(forward), ec = jacobianError(central);
  EXPECT_GT(ef, 1e-9);
  EXPECT_LT(ef, 1e-7);
  EXPECT_LT(ec, 1e-9);
  EXPECT_LT(ec, ef / 30);
  // Cost: one evaluation per column forward, two central (dense: 3 colours).
  EXPECT_EQ(forward.evaluations(), 3u);
  EXPECT_EQ(central.evaluations(), 6u);
}

// The same f with its sparsity pattern: coloured central differences keep their columns apart.
class Banded final : public OdeSystem, public JacobianProvider {
 public:
  std::size_t dimension() const override { return 6; }
  void getState(std::span<double> X) const override { std::copy(y_, y_ + 6, X.begin()); }
  void setState(std::span<const double> X) override { std::copy(X.begin(), X.end(), y_); }
  void evaluateDerivatives(std::span<const double> y, double, std::span<double> f) const override {
    for (int i = 0; i < 6; ++i) {  // f_i = sin(y_i) + y_{i-1}^2 y_{i+1}: tridiagonal
      const double left = i > 0 ? y[i - 1] : 0.0, right = i < 5 ? y[i + 1] : 1.0;
      f[i] = std::sin(y[i]) + left * left * right;
    }
  }
  Eigen::SparseMatrix<double> jacobianPattern() const override {
    Eigen::SparseMatrix<double> p(6, 6);
    for (int i = 0; i < 6; ++i)
      for (int j = std::max(0, i - 1); j <= std::min(5, i + 1); ++j)
        p.insert(i, j) = 1;
    return p;
  }
  bool hasJacobian() const override { return false; }

 private:
  double y_[6] = {0.3, -0.8, 1.1, 0.5, -1.4, 0.9};
};

TEST(CentralDifferences, ColouredCentralDifferencesMatchTheBandedJacobian) {
  Banded system;
  std::vector<double> y(6), f(6);
  system.getState(y);
  system.evaluateDerivatives(y, 0.0, f);
  Eigen::MatrixXd exact = Eigen::MatrixXd::Zero(6, 6);
  for (int i = 0; i < 6; ++i) {
    const double left = i > 0 ? y[i - 1] : 0.0, right = i < 5 ? y[i + 1] : 1.0;
    exact(i, i) = std::cos(y[i]);
    if (i > 0) exact(i, i - 1) = 2 * left * right;
    if (i < 5) exact(i, i + 1) = left * left;
  }
  JacobianEvaluator evaluator(JacobianSource::colouredDifferences);
  evaluator.setDifferenceScheme(DifferenceScheme::central);
  const Eigen::MatrixXd J(evaluator.evaluate(system, y, 0.0, f));
  EXPECT_LT((J - exact).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(evaluator.colours(), 3u);
  EXPECT_EQ(evaluator.evaluations(), 6u);  // 2 per colour
}

TEST(CentralDifferences, AutomaticIsCentralAtTightTolerancesOnly) {
  JacobianEvaluator evaluator(JacobianSource::denseDifferences);
  const std::vector<double> weights(3, 1e-6);
  evaluator.setScale(weights, 1e-3, 1e-9);
  EXPECT_EQ(evaluator.differenceScheme(), DifferenceScheme::forward);  // the default
  evaluator.setDifferenceScheme(DifferenceScheme::automatic);
  evaluator.clearScale();
  EXPECT_EQ(evaluator.differenceScheme(), DifferenceScheme::forward);  // no scale: no rtol
  evaluator.setScale(weights, 1e-3, 1e-6);
  EXPECT_EQ(evaluator.differenceScheme(), DifferenceScheme::forward);
  evaluator.setScale(weights, 1e-3, kCentralDifferencesRtol);
  EXPECT_EQ(evaluator.differenceScheme(), DifferenceScheme::central);
  evaluator.setScale(weights, 1e-3, 1e-9);
  EXPECT_EQ(evaluator.differenceScheme(), DifferenceScheme::central);
  evaluator.clearScale();
  EXPECT_EQ(evaluator.differenceScheme(), DifferenceScheme::forward);
  evaluator.setDifferenceScheme(DifferenceScheme::central);
  EXPECT_EQ(evaluator.differenceScheme(), DifferenceScheme::central);
  // Automatic at 1e-9 evaluates twice per column.
  evaluator.setDifferenceScheme(DifferenceScheme::automatic);
  evaluator.setScale(weights, 1e-3, 1e-9);
  jacobianError(evaluator);
  EXPECT_EQ(evaluator.evaluations(), 6u);
}

}  // namespace
}  // namespace phase
