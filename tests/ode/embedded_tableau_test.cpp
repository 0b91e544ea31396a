// The embedded pairs' coefficients against every Runge–Kutta order condition (HNW I, section
// II.2: one per rooted tree, 486 up to order 9): a mistyped digit breaks one of them far above
// rounding. The pairs come from the tableau registry (every tableau with an embedded solution),
// each checked against the orders it declares, so a new pair is tested without editing this
// file; each shows as its own test, Registry/EmbeddedPair.*/name.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "phase/ode/explicit_rk.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/tableau.hpp"
#include "support/methods.hpp"
#include "support/reference_odes.hpp"
#include "support/rooted_trees.hpp"

namespace phase {
namespace {

using test::absoluteDefect;
using test::denseWeights;
using test::expectOrder;
using test::fullMatrix;
using test::rootedTrees;
using test::Tree;
using test::treeDefect;

TEST(EmbeddedTableau, RootedTreesAreTheKnownOnes) {
  // As many trees of each order as there are rooted trees (OEIS A000081).
  const auto trees = rootedTrees(std::vector<double>(1, 0.0), 1, 9);
  const int expected[] = {1, 1, 2, 4, 9, 20, 48, 115, 286};
  for (int k = 1; k <= 9; ++k) {
    int count = 0;
    for (const Tree& t : trees)
      count += t.order == k ? 1 : 0;
    EXPECT_EQ(count, expected[k - 1]) << "order " << k;
  }
  EXPECT_EQ(trees.size(), 486u);
}

/// One embedded pair of the registry (test::embeddedPairNames()).
class EmbeddedPair : public testing::TestWithParam<std::string> {
 protected:
  const ButcherTableau& tableau() const {
    const ButcherTableau* t = findTableau(GetParam());
    EXPECT_NE(t, nullptr) << GetParam();
    return *t;
  }
};

INSTANTIATE_TEST_SUITE_P(Registry, EmbeddedPair, testing::ValuesIn(test::embeddedPairNames()),
                         test::MethodName());

TEST_P(EmbeddedPair, SolutionAndEmbeddedWeightsSatisfyEveryOrderCondition) {
  const ButcherTableau& t = tableau();
  ASSERT_FALSE(t.bEmbedded.empty());
  ASSERT_GT(t.embeddedOrder, 0);
  ASSERT_EQ(t.bEmbedded2.empty(), t.embeddedOrder2 == 0);
  const auto n = static_cast<std::size_t>(t.totalStages());
  const auto trees =
      rootedTrees(fullMatrix(t), n, std::max({t.order, t.embeddedOrder, t.embeddedOrder2}) + 1);
  {
    SCOPED_TRACE("b");
    expectOrder(trees, t.b, t.order);
  }
  {
    SCOPED_TRACE("embedded");
    expectOrder(trees, t.bEmbedded, t.embeddedOrder);
  }
  if (!t.bEmbedded2.empty()) {
    SCOPED_TRACE("embedded 2");
    expectOrder(trees, t.bEmbedded2, t.embeddedOrder2);
  }
  EXPECT_FALSE(t.dense.empty()) << "every pair has its own continuous extension";
}

TEST_P(EmbeddedPair, ContinuousExtensionSatisfiesTheOrderConditionsOfItsOrder) {
  // X(t + theta h) of order p = denseOrder: sum_i b_i(theta) Phi_i = theta^|tree| / gamma up to
  // order p, over all stages (the dense-only ones included, each with its c_i = sum_j a_ij,
  // which the consistency test holds to cDense), and mid-step order p + 1 fails: the declared
  // order is the extension's exact order (vern7's is 6, see the test after this one).
  const ButcherTableau& t = tableau();
  ASSERT_FALSE(t.dense.empty());
  const int order = t.denseOrder;
  ASSERT_GT(order, 0);
  const auto n = static_cast<std::size_t>(t.totalStages());
  const auto trees = rootedTrees(fullMatrix(t), n, order + 1);
  for (double theta : {0.2, 0.5, 0.9}) {
    SCOPED_TRACE(theta);
    const auto [w, wScale] = denseWeights(t, theta);
    for (int k = 1; k <= order; ++k)
      EXPECT_LT(treeDefect(trees, w, k, theta, &wScale), 1000) << "order " << k;
    // Mid-step the next order fails (near theta = 1 the extension nears b, of higher order).
    if (theta == 0.5) {
      EXPECT_GT(treeDefect(trees, w, order + 1, theta, &wScale), 1e4);
    }
  }
}

TEST(EmbeddedTableau, Vern7ExtensionMissesOrderSevenBySmallAmounts) {
  // vern7's interpolant, taken for seventh order, is of order 6: every condition up to order 6
  // holds to rounding (the test above), while 12 of the 48 of order 7 fail (at theta = 0.2,
  // 0.5, 0.9 by up to 2.6e-7, 9.0e-8, 1.5e-7, against theta^7 / gamma of 1.5e-8 ... 5.7e-4 for
  // the worst trees). The same, in 50-digit arithmetic from Verner's rational coefficients of
  // the pair and his 40-digit ones of the extra stages and weights: orders 1-6 hold to 1e-40,
  // order 7 fails by the same amounts, so it is not rounding nor a mistyped digit (which would
  // break the lower orders too); the next test shows no weights can do better on these stages.
  const ButcherTableau& t = *findTableau("vern7");
  EXPECT_EQ(t.denseOrder, 6);
  const auto n = static_cast<std::size_t>(t.totalStages());
  const auto trees = rootedTrees(fullMatrix(t), n, 7);
  for (double theta : {0.2, 0.5, 0.9}) {
    SCOPED_TRACE(theta);
    const auto [w, wScale] = denseWeights(t, theta);
    // Small, 2.6e-7, 9.0e-8, 1.5e-7, but above rounding, which the large coefficients make
    // about 3e-11 at theta = 0.9: 3.9e6, 4.1e4, 4.5e3 ulps of the terms.
    EXPECT_GT(treeDefect(trees, w, 7, theta, &wScale), 3000);
    const double defect = absoluteDefect(trees, w, 7, theta);
    EXPECT_GT(defect, 5e-8);
    EXPECT_LT(defect, 5e-7);
  }
}

/// The smallest residual max_p |M x_p - y_p|_2 over weights x_p for each power theta^(p+1) of
/// a continuous extension on all stages of t, where M_ti = Phi_i(t) over the trees up to
/// `order` and (y_p)_t = 1 / gamma(t) for |t| = p + 1, else 0: zero (to rounding) exactly when
/// some polynomial weights b(theta) of degree `order` give an extension of that order on these
/// stages. Least squares by Eigen's complete orthogonal decomposition (M may be rank-deficient).
double bestExtensionResidual(const ButcherTableau& t, int order) {
  const auto n = static_cast<std::size_t>(t.totalStages());
  const auto trees = rootedTrees(fullMatrix(t), n, order);
  const auto rows = static_cast<Eigen::Index>(trees.size());
  Eigen::MatrixXd M(rows, static_cast<Eigen::Index>(n));
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < n; ++i)
      M(r, static_cast<Eigen::Index>(i)) = trees[static_cast<std::size_t>(r)].phi[i];
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> decomposition(M);
  double worst = 0;
  for (int p = 0; p < order; ++p) {
    Eigen::VectorXd y(rows);
    for (Eigen::Index r = 0; r < rows; ++r) {
      const auto& tree = trees[static_cast<std::size_t>(r)];
      y[r] = tree.order == p + 1 ? 1 / tree.gamma : 0.0;
    }
    worst = std::max(worst, (M * decomposition.solve(y) - y).norm());
  }
  return worst;
}

TEST(EmbeddedTableau, Vern7StagesCarryNoSeventhOrderExtension) {
  // Not the weights: on vern7's 16 stages no b(theta) at all satisfies the conditions of order
  // 7 (residual 5.8e-5 in 50-digit arithmetic, 1e-39 up to order 6). The extra stages 11 and
  // 12 (from 0, as in embedded_tableaux.cpp; c = 0.29, 1/8) satisfy sum_j a_ij Phi_j(u) =
  // c_i^|u| / gamma(u) for every tree u up to order 5 but for only 7 and 9 of the 20 of
  // order 6 (stages 13-15 for all of them), and the weights cannot make up for that at order 7.
  // dop853's (order 7) and vern9's (order 8) stages do carry one: controls of the method.
  const ButcherTableau& vern7 = *findTableau("vern7");
  const double sixth = bestExtensionResidual(vern7, 6), seventh = bestExtensionResidual(vern7, 7);
  const double dop853 = bestExtensionResidual(*findTableau("dop853"), 7);
  const double vern9 = bestExtensionResidual(*findTableau("vern9"), 8);
  std::printf(
      "best extension residual: vern7 %.1e (order 6), %.1e (order 7); dop853 %.1e "
      "(order 7), vern9 %.1e (order 8)\n",
      sixth, seventh, dop853, vern9);
  // Rounding of the decimal coefficients, measured 1.1e-13, 1.6e-11, 7.8e-12; vern7 at order
  // 7: 5.8e-5.
  EXPECT_LT(sixth, 1e-9);
  EXPECT_LT(dop853, 1e-9);
  EXPECT_LT(vern9, 1e-9);
  EXPECT_GT(seventh, 2e-5);
  EXPECT_LT(seventh, 2e-4);
}

/// Error of one step h with the weights w of `t` (the solution's or the embedded ones) from
/// the exact state at the pericenter of a Kepler orbit of eccentricity 0.3.
double localError(const ButcherTableau& t, const std::vector<double>& w, double h) {
  ButcherTableau copy = t;
  copy.b = w;
  copy.fsal = false;  // an FSAL last stage is f at the solution of b, not of w
  copy.extraStages = 0;
  copy.aDense.clear();
  copy.cDense.clear();
  copy.dense.clear();
  ExplicitRungeKutta stepper(copy);
  constexpr double e = 0.3;
  auto system = reference::keplerSystem(reference::keplerState(e, 0.0));
  stepper.step(system, 0.0, h);
  std::vector<double> X(4);
  system.getState(X);
  const auto exact = reference::keplerState(e, h);
  double error = 0;
  for (std::size_t i = 0; i < 4; ++i)
    error = std::max(error, std::abs(X[i] - exact[i]));
  return error;
}

TEST_P(EmbeddedPair, MeasuredOrderOfSolutionAndEmbeddedWeights) {
  // The local error of an order-p solution falls as h^(p+1); the rate is fitted over h, h/2 and
  // h/4, with h as large as keeps all three errors in the asymptotic range and far above
  // rounding (test::keplerLocalErrorStep, by the method's order). vern9's leading error
  // coefficients are small, so the next order still shows at these steps (rates 9.0 and 9.7
  // for b, 8.4 and 8.2 for the embedded weights).
  const ButcherTableau& t = tableau();
  const double h = test::keplerLocalErrorStep(t.order);
  const auto order = [&t, h](const std::vector<double>& w) {
    return std::log2(localError(t, w, h) / localError(t, w, h / 4)) / 2 - 1;
  };
  const double solution = order(t.b), embedded = order(t.bEmbedded);
  std::printf("%s: measured order %.2f (b), %.2f (embedded) at h = %g\n", t.name.c_str(), solution,
              embedded, h);
  EXPECT_NEAR(solution, t.order, 0.4);
  EXPECT_NEAR(embedded, t.embeddedOrder, 0.4);
}

}  // namespace
}  // namespace phase
