// When the implicit methods' Newton iteration counts as converged (implicit.cpp). One backward
// Euler step h = 1 of y' = -y^3 from y = 1, with the Jacobian frozen at y = 1
// (refresh_jacobian = false): simplified Newton on z + z^3 = 1 contracts linearly (rate about
// 0.4), so the iteration that first meets the tolerance is known in advance. The test replays
// the iteration itself (d_k = (1 - z_k - z_k^3) / 4, z_{k+1} = z_k + d_k) as the reference.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "phase/ode/implicit.hpp"
#include "stiff_problems.hpp"

namespace phase {
namespace {

double stateOf(const OdeSystem& system) {
  double y[1];
  system.getState(y);
  return y[0];
}

auto cubicDecay() {
  return test::withJacobian(makeOdeSystem([](std::span<const double> y, double,
                                             std::span<double> f) { f[0] = -y[0] * y[0] * y[0]; },
                                          {1.0}),
                            [](std::span<const double> y, double* J) { J[0] = -3 * y[0] * y[0]; });
}

TEST(NewtonConvergence, TheLastIterationsSolvedCorrectionCountsWhenWithinTheTolerance) {
  constexpr double kTolerance = 1e-9;  // the default newton_tolerance; max(1, |z|) = 1 here
  // The reference iteration: iterate k is z[k]; the correction solved there is d[k].
  std::vector<double> z{1.0}, d;
  for (int k = 0; k < 60; ++k) {
    d.push_back((1 - z[k] - z[k] * z[k] * z[k]) / 4);  // J frozen at y = 1: 1 - h J = 4
    z.push_back(z[k] + d[k]);
  }
  // Counting only corrections taken, iteration K converges when |d[K - 1]| <= tolerance.
  int taken = 1;
  while (!(std::abs(d[static_cast<std::size_t>(taken - 1)]) <= kTolerance))
    ++taken;
  ASSERT_GT(taken, 5);
  // With K - 1 iterations the last one has already solved for d[K - 1]: within the
  // tolerance, so the step succeeds and ends at z[K], as K iterations would.
  for (const int iterations : {taken, taken - 1}) {
    SCOPED_TRACE(iterations);
    ImplicitOptions options;
    options.refreshJacobian = false;
    options.maxNewtonIterations = iterations;
    auto stepper = makeImplicitStepper("backward_euler", options);
    auto system = cubicDecay();
    ASSERT_NO_THROW(stepper->step(system, 0.0, 1.0));
    EXPECT_NEAR(stateOf(system), z[static_cast<std::size_t>(taken)], 1e-15);
    EXPECT_NEAR(stateOf(system) + std::pow(stateOf(system), 3), 1.0, 4 * kTolerance);
  }
  // One fewer: the last solved correction, d[K - 2], is not within it.
  ImplicitOptions options;
  options.refreshJacobian = false;
  options.maxNewtonIterations = taken - 2;
  auto stepper = makeImplicitStepper("backward_euler", options);
  auto system = cubicDecay();
  EXPECT_THROW(stepper->step(system, 0.0, 1.0), NewtonFailure);
  EXPECT_EQ(stateOf(system), 1.0);
}

TEST(NewtonConvergence, ARateTooSlowForTheIterationsLeftRefreshesTheJacobian) {
  // A step h = 0.3: the frozen Jacobian contracts at about 0.15, fast enough that the rule
  // "refresh when a correction shrinks by less than 4" never fires, and slow enough to need
  // about 11 iterations from the first correction (0.16) to 1e-9. With 6 allowed, the rate
  // says they will not suffice: J is re-evaluated at the iterate and Newton converges
  // quadratically in time.
  constexpr double h = 0.3;
  ImplicitOptions frozen;
  frozen.refreshJacobian = false;
  frozen.maxNewtonIterations = 6;
  auto frozenStepper = makeImplicitStepper("backward_euler", frozen);
  auto a = cubicDecay();
  EXPECT_THROW(frozenStepper->step(a, 0.0, h), NewtonFailure);

  ImplicitOptions refreshed = frozen;
  refreshed.refreshJacobian = true;
  auto stepper = makeImplicitStepper("backward_euler", refreshed);
  auto b = cubicDecay();
  ASSERT_NO_THROW(stepper->step(b, 0.0, h));
  // The root of z + h z^3 = 1, by Newton in long double from z = 1.
  long double root = 1;
  for (int k = 0; k < 30; ++k)
    root -= (root + h * root * root * root - 1) / (1 + 3 * h * root * root);
  EXPECT_NEAR(stateOf(b), static_cast<double>(root), 2e-9);
}

}  // namespace
}  // namespace phase
