// The continuous extensions, measured: over one step of size h from the exact state, the
// interpolant's error inside the step falls as h^(p+1) for a dense output of order p, on a
// linear problem and on a nonlinear one (Kepler). Every embedded pair of the tableau registry,
// each as its own test (Registry/DenseOutput.*/name), its order taken from its tableau.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "phase/ode/error_controlled.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/tableau.hpp"
#include "support/methods.hpp"
#include "support/reference_odes.hpp"
#include "support/rooted_trees.hpp"

namespace phase {
namespace {

auto rotation() {  // x' = -y, y' = x: (cos t, sin t); non-autonomous term to test the nodes
  return makeOdeSystem(
      [](std::span<const double> X, double t, std::span<double> dX) {
        dX[0] = -X[1];
        dX[1] = X[0];
        dX[2] = std::cos(t);  // z = sin t
      },
      {1.0, 0.0, 0.0});
}

double midStepError(const std::string& method, double h, double theta) {
  auto system = rotation();
  auto stepper = makeStepper(method);
  auto& controlled = dynamic_cast<ErrorControlledStepper&>(*stepper);
  const double t0 = 0.3;
  std::vector<double> x = {std::cos(t0), std::sin(t0), std::sin(t0)}, xNew(3), error(3), out(3);
  controlled.attempt(system, t0, x, h, xNew, error);
  controlled.accept(system);
  controlled.prepareInterpolation(system);
  const double t = t0 + theta * h;
  controlled.interpolate(t, out);
  return std::max({std::abs(out[0] - std::cos(t)), std::abs(out[1] - std::sin(t)),
                   std::abs(out[2] - std::sin(t))});
}

/// The order a continuous extension's local error shows in double precision at the steps of
/// these tests: its declared order p = denseOrder, which the order conditions of all its trees
/// up to p give it exactly (embedded_tableau_test.cpp), plus one for each further order whose
/// conditions it misses only by amounts below 1e-6 at every theta: the h^(p+1) term of its error
/// then has coefficients that small and stays under the h^(p+2) term at every step taken here.
/// So for vern7: Verner's interpolant satisfies every condition up to order 6 exactly, but 12
/// of the 48 of order 7 only to 2.7e-7 at worst, so its h^7 error term overtakes the h^8 term
/// only for h < 0.02 or so (Kepler below, in 50-digit arithmetic: rates 8.0, 7.4, 7.0, 7.0
/// between h = 0.05, 0.025, ..., 0.003125), where the error is already below 1e-16: in double
/// it measures as order 7. The other pairs miss their next order by 6.3e-6 (vern9), 1.1e-4
/// (dop853), 2e-3 (dopri5, tsit5), 4e-2 (bs3) and measure as their declared order.
int measuredDenseOrder(const ButcherTableau& t) {
  const int highest = 9;  // rooted trees are enumerated up to order 9
  const auto n = static_cast<std::size_t>(t.totalStages());
  const auto trees = test::rootedTrees(test::fullMatrix(t), n, highest);
  int p = t.denseOrder;
  while (p < highest) {
    double worst = 0;
    for (int i = 1; i <= 9; ++i) {
      const double theta = 0.1 * i;
      worst = std::max(worst,
                       test::absoluteDefect(trees, test::denseWeights(t, theta).w, p + 1, theta));
    }
    if (worst >= 1e-6) break;
    ++p;
  }
  return p;
}

/// One embedded pair of the registry (test::embeddedPairNames()) and its continuous extension.
class DenseOutput : public testing::TestWithParam<std::string> {
 protected:
  const ButcherTableau& tableau() const {
    const ButcherTableau* t = findTableau(GetParam());
    EXPECT_NE(t, nullptr) << GetParam();
    return *t;
  }
};

INSTANTIATE_TEST_SUITE_P(Registry, DenseOutput, testing::ValuesIn(test::embeddedPairNames()),
                         test::MethodName());

TEST_P(DenseOutput, LocalOrderOfEachContinuousExtension) {
  // bs3's cubic Hermite, Shampine's and Tsitouras' fourth-order ones, Hairer's seventh-order
  // CONTD8, Verner's interpolant for vern7 (taken for seventh order, sixth order by its
  // coefficients) and his eighth-order one on 21 stages for vern9 (he publishes a ninth-order
  // one on 26 stages too). A linear problem sees only the tall tree of each order, so this
  // checks the nodes and the linear part; the Kepler test below sees all of them.
  const std::string& method = GetParam();
  const ButcherTableau& t = tableau();
  ASSERT_FALSE(t.dense.empty());
  const int p = measuredDenseOrder(t);
  // Steps large enough that the error stays far above rounding (the seventh-order ones
  // reach about 1e-12 at h = 0.2), small enough to be in the asymptotic range (vern7's rate
  // is still 8.9 between h = 0.8 and 0.4).
  const double h = p >= 7 ? 0.4 : 0.2;
  // vern9's interpolant reaches the rounding of its large coefficients (up to 1.3e4, so about
  // 1e-14 here) before its rate has settled: it falls from above, 11.0, 9.7 (theta = 0.7) and
  // 9.8, 9.5 (theta = 0.3) between h = 1.6 ... 0.2, towards the 9 of order 8; measured at
  // theta = 0.3, where it is closest, with a wider margin.
  const double theta = p == 8 ? 0.3 : 0.7;
  const double rate =
      std::log2(midStepError(method, h, theta) / midStepError(method, h / 2, theta));
  EXPECT_NEAR(rate, p + 1, p == 8 ? 0.6 : 0.3) << "measured local order of the interpolant";
}

/// Error of the interpolant at t0 + theta h after one step h from the exact state at t0 on the
/// Kepler orbit of eccentricity 0.3.
double keplerInterpolationError(const std::string& method, double t0, double h, double theta) {
  constexpr double e = 0.3;
  auto system = reference::keplerSystem(reference::keplerState(e, t0));
  auto stepper = makeStepper(method);
  auto& controlled = dynamic_cast<ErrorControlledStepper&>(*stepper);
  std::vector<double> x = reference::keplerState(e, t0), xNew(4), error(4), out(4);
  controlled.attempt(system, t0, x, h, xNew, error);
  controlled.accept(system);
  controlled.prepareInterpolation(system);
  controlled.interpolate(t0 + theta * h, out);
  const auto exact = reference::keplerState(e, t0 + theta * h);
  double worst = 0;
  for (std::size_t i = 0; i < 4; ++i)
    worst = std::max(worst, std::abs(out[i] - exact[i]));
  return worst;
}

TEST_P(DenseOutput, LocalOrderOnANonlinearProblem) {
  // The Kepler orbit of eccentricity 0.3 from its pericenter, nonlinear, so that every tree's
  // elementary differential counts: the error of the interpolant at theta = 0.3 and
  // 0.7 of one step from the exact state, against the exact solution, with the rate fitted
  // over h, h/2 and h/4. Each h is as large as keeps the three in the asymptotic range and the
  // smallest error far above rounding (about 1e-14 for the seventh-order ones at h/4), by the
  // method's order (test::keplerLocalErrorStep). Measured
  // rates (theta 0.3, 0.7): bs3 4.00, 4.00; dopri5 5.00, 5.02; tsit5 5.01, 4.96; dop853 8.16,
  // 7.88; vern7 7.76, 8.23; vern9 9.23, 9.24 (at theta = 0.7 its error levels off below h = 0.1
  // at about 1.4e-12 h, the rounding of its large coefficients). vern7's interpolant is of order 6
  // by its conditions (see measuredDenseOrder): in 50-digit arithmetic the same errors
  // are 3.1e-7, 1.4e-9, 7.3e-12, 3.1e-14 for h = 0.4 ... 0.05 (theta = 0.3) as here,
  // then 1.2e-16, 7.1e-19, 5.5e-21, 4.3e-23: rate 7.0, order 6, only below double rounding.
  const std::string& method = GetParam();
  const ButcherTableau& t = tableau();
  ASSERT_FALSE(t.dense.empty());
  const double h = test::keplerLocalErrorStep(t.order);
  const int p = measuredDenseOrder(t);
  for (double theta : {0.3, 0.7}) {
    SCOPED_TRACE(theta);
    const double e1 = keplerInterpolationError(method, 0.0, h, theta);
    const double e4 = keplerInterpolationError(method, 0.0, h / 4, theta);
    const double rate = std::log2(e1 / e4) / 2;
    std::printf("%s, theta %.1f: interpolation error %.2e at h = %g, rate %.2f\n", method.c_str(),
                theta, e1, h, rate);
    EXPECT_GT(e4, 1e-15) << "above rounding";
    EXPECT_NEAR(rate, p + 1, 0.3) << "measured local order of the interpolant";
  }
}

TEST_P(DenseOutput, EndsOfTheStepAreExact) {
  const std::string& method = GetParam();
  auto system = rotation();
  auto stepper = makeStepper(method);
  auto& controlled = dynamic_cast<ErrorControlledStepper&>(*stepper);
  std::vector<double> x = {1, 0, 0}, xNew(3), error(3), out(3);
  controlled.attempt(system, 0.0, x, 0.1, xNew, error);
  controlled.accept(system);
  controlled.prepareInterpolation(system);
  controlled.interpolate(0.0, out);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(out[static_cast<std::size_t>(i)], x[static_cast<std::size_t>(i)], 1e-16);
  // At the end, the weights b_i(1) = b_i hold to the rounding of the expanded polynomial:
  // about eps h sum_p |dense[p][i]| per stage (|k_i| <= 1 here), 1e-13 for dop853's
  // coefficients (up to ~500), 3e-13 measured for vern9's (up to 1.3e4, 4.4e4 summed).
  double largest = 0;
  const ButcherTableau& t = tableau();
  for (int i = 0; i < t.totalStages(); ++i) {
    double sum = 0;
    for (const auto& row : t.dense)
      sum += std::abs(row[static_cast<std::size_t>(i)]);
    largest = std::max(largest, sum);
  }
  const double tolerance =
      std::max(1e-13, 4 * std::numeric_limits<double>::epsilon() * 0.1 * largest);
  controlled.interpolate(0.1, out);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(out[static_cast<std::size_t>(i)], xNew[static_cast<std::size_t>(i)], tolerance);
}

}  // namespace
}  // namespace phase
