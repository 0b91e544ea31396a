// A fixed step on which the method's Newton iteration fails is taken in halves
// (IntegrateOptions::maxStepSplits), and a run fails only where the pieces fail too.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"

namespace phase {
namespace {

auto squareGrowth() {
  // y' = y^2, y(0) = 1, which blows up at t = 1.
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = y[0] * y[0]; }, {1.0});
}

IntegrateOptions backwardEuler(double dt, int maxStepSplits = kDefaultMaxStepSplits) {
  IntegrateOptions options;
  options.method = "backward_euler";
  options.dt = dt;
  options.maxStepSplits = maxStepSplits;
  return options;
}

/// Backward Euler's y1 = y0 + h y1^2, the root that tends to y0 as h -> 0.
double backwardEulerStep(double y0, double h) {
  const double discriminant = 1 - 4 * h * y0;
  EXPECT_GE(discriminant, 0);
  return (1 - std::sqrt(discriminant)) / (2 * h);
}

TEST(FixedStepSplit, HalvesTakeAStepWhoseNewtonFails) {
  // At h = 0.3, y1 = 1 + 0.3 y1^2 has no real root (1 - 1.2 < 0); at 0.15 both halves have one.
  auto system = squareGrowth();
  IntegrateOptions options = backwardEuler(0.3);
  std::vector<double> times;
  options.observer = [&](double t, std::span<const double>) { times.push_back(t); };
  const auto r = integrate(system, 0.0, 0.3, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.steps, 1u);  // one step, in two pieces
  EXPECT_EQ(r.stats.splitSteps, 1u);
  EXPECT_EQ(r.stats.deepestSplit, 1);
  const double expected = backwardEulerStep(backwardEulerStep(1.0, 0.15), 0.15);
  EXPECT_NEAR(system.state()[0], expected, 1e-9 * expected);
  EXPECT_EQ(times, (std::vector<double>{0.0, 0.3}));  // output only at the whole step's ends
}

TEST(FixedStepSplit, AStepThatFailsInEveryPieceLeavesTheStateAtItsStart) {
  // A step of 2 across the blow-up at t = 1: pieces get close to it, then fail however small.
  auto system = squareGrowth();
  const auto r = integrate(system, 0.0, 2.0, backwardEuler(2.0, 6));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.failure, IntegrateFailure::newtonFailed);
  EXPECT_NE(
      r.message.find("in a piece of the step from t = 0 to 2, which was halved up to 6 times"),
      std::string::npos)
      << r.message;
  EXPECT_EQ(r.t, 0.0);
  EXPECT_EQ(system.state()[0], 1.0);
}

TEST(FixedStepSplit, NoSplitsLeavesTheFailureToTheStep) {
  auto system = squareGrowth();
  const auto r = integrate(system, 0.0, 0.3, backwardEuler(0.3, 0));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message.find("halved"), std::string::npos) << r.message;
  EXPECT_EQ(r.stats.splitSteps, 0u);
}

TEST(FixedStepSplit, StepsThatConvergeWholeAreNotSplit) {
  auto system = squareGrowth();
  const auto r = integrate(system, 0.0, 0.5, backwardEuler(0.05));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.splitSteps, 0u);
  EXPECT_EQ(r.stats.steps, 10u);
}

}  // namespace
}  // namespace phase
