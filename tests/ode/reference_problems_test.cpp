// Adaptive methods on published problems (tests/data): Arenstorf, Kepler, Brusselator,
// Pleiades, and tolerance proportionality.
#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/tableau.hpp"
#include "support/methods.hpp"
#include "support/reference.hpp"
#include "support/reference_odes.hpp"

namespace phase {
namespace {

auto arenstorf() {
  const double mu = reference::numbers({"arenstorf", "mu"}).at(0);
  return makeOdeSystem(
      [mu](std::span<const double> y, double, std::span<double> dy) {
        reference::arenstorf(mu, y.data(), dy.data());
      },
      reference::numbers({"arenstorf", "y0"}));
}

double maxDifference(std::span<const double> a, std::span<const double> b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

double arenstorfError(const std::string& method, double tol) {
  auto system = arenstorf();
  IntegrateOptions o;
  o.method = method;
  o.rtol = o.atol = tol;
  const double T = reference::numbers({"arenstorf", "t_end"}).at(0);
  EXPECT_TRUE(integrate(system, 0.0, T, o).ok());
  return maxDifference(system.state(), reference::numbers({"arenstorf", "y0"}));
}

/// Each embedded pair of the tableau registry (test::embeddedPairNames()).
class ReferenceProblemsPerPair : public testing::TestWithParam<std::string> {
 protected:
  int order() const { return findTableau(GetParam())->order; }
};

INSTANTIATE_TEST_SUITE_P(Registry, ReferenceProblemsPerPair,
                         testing::ValuesIn(test::embeddedPairNames()), test::MethodName());

TEST_P(ReferenceProblemsPerPair, ArenstorfOrbitClosesAtItsPeriod) {
  // The README: do not ask for better than ~1e-10 (the data's rounding moves y(T)).
  // Fifth-order pairs reach ~3e-8 at tol 1e-12, the higher-order ones ~1e-9; a third-order
  // one (bs3) is run at 1e-10.
  const std::string& method = GetParam();
  if (order() < 5) {
    EXPECT_LT(arenstorfError(method, 1e-10), 1e-5);
  } else {
    EXPECT_LT(arenstorfError(method, 1e-12), order() < 7 ? 1e-7 : 1e-8);
  }
}

TEST_P(ReferenceProblemsPerPair, KeplerAgainstItsClosedFormAtT20) {
  const std::string& method = GetParam();
  for (const char* e : {"0.1", "0.5", "0.9"}) {
    const double ecc = std::atof(e);
    const auto expected = reference::numbers({"kepler_t20", "values", e});
    ASSERT_EQ(expected.size(), 4u);
    auto system = reference::keplerSystem({1 - ecc, 0, 0, std::sqrt((1 + ecc) / (1 - ecc))});
    IntegrateOptions o;
    o.method = method;
    o.rtol = o.atol = 1e-11;
    ASSERT_TRUE(integrate(system, 0.0, 20.0, o).ok());
    // Global error grows with the eccentricity (the close passes); 1e-6 at e = 0.9.
    EXPECT_LT(maxDifference(system.state(), expected), ecc > 0.8 ? 1e-6 : 1e-8)
        << method << " e = " << e;
  }
}

TEST_P(ReferenceProblemsPerPair, BrusselatorAtT20) {
  const std::string& method = GetParam();
  const auto expected = reference::numbers({"brusselator", "y_end"});
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) {
        dy[0] = 1 + y[0] * y[0] * y[1] - 4 * y[0];
        dy[1] = 3 * y[0] - y[0] * y[0] * y[1];
      },
      reference::numbers({"brusselator", "y0"}));
  IntegrateOptions o;
  o.method = method;
  o.rtol = o.atol = 1e-10;
  const auto r = integrate(system, 0.0, 20.0, o);
  ASSERT_TRUE(r.ok()) << method;
  EXPECT_LT(maxDifference(system.state(), expected), 1e-7) << method;
  EXPECT_GT(r.stats.steps, 10u);
}

TEST_P(ReferenceProblemsPerPair, AchievedErrorFallsWithTheTolerance) {
  // Tolerance proportionality: over 1e-3 ... 1e-12 the error falls about as fast as the
  // tolerance (at least 10^6 over the nine decades) and never rises by more than a little.
  const std::string& method = GetParam();
  double previous = INFINITY;
  double first = 0, last = 0;
  for (int k = 3; k <= 12; ++k) {
    const double error = arenstorfError(method, std::pow(10.0, -k));
    if (k == 3) first = error;
    last = error;
    EXPECT_LT(error, 3 * previous) << method << " tol 1e-" << k;
    previous = std::min(previous, error);
  }
  EXPECT_GT(first / last, 1e6) << method;
}

TEST(ReferenceProblems, FixedStepWithAnAdaptiveMethod) {
  auto system = arenstorf();
  IntegrateOptions o;
  o.method = "dopri5";
  o.adaptive = false;
  o.dt = 1e-3;
  const double T = reference::numbers({"arenstorf", "t_end"}).at(0);
  const auto r = integrate(system, 0.0, T, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.stats.rejected, 0u);
  EXPECT_EQ(r.stats.steps, static_cast<std::uint64_t>(std::ceil(T / 1e-3)));
  // Fifth order at h = 1e-3 on this orbit: about 5e-3 (and 100 times worse at h = 2.5e-3).
  EXPECT_LT(maxDifference(system.state(), reference::numbers({"arenstorf", "y0"})), 1e-2);
}

}  // namespace
}  // namespace phase
