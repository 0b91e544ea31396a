// The one stepping loop: integrate() with a Stepper the caller keeps, the between-steps hook
// (what colliders, emitters and the viewer's interaction use), steps that end on output times,
// and typed failures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"
#include "support/reference_odes.hpp"

namespace phase {
namespace {

using reference::oscillator;

TEST(BetweenSteps, TheHookRunsAfterEveryStepWithItsTimes) {
  auto system = oscillator();
  IntegrateOptions options;
  options.method = "rk4";
  options.dt = 0.25;
  std::vector<std::pair<double, double>> calls;
  options.betweenSteps = [&](double t0, double t1) {
    calls.emplace_back(t0, t1);
    return false;
  };
  ASSERT_TRUE(integrate(system, 0.0, 1.0, options).ok());
  const std::vector<std::pair<double, double>> expected = {
      {0, 0.25}, {0.25, 0.5}, {0.5, 0.75}, {0.75, 1.0}};
  EXPECT_EQ(calls, expected);
}

TEST(BetweenSteps, StepsEndOnOutputTimesAndOutputShowsWhatTheHookDid) {
  // Frames every 1/3 s with dt = 0.1: each frame is filled with 4 steps of 1/12 s. The hook
  // stops the oscillator after every step (v = 0), so every frame must show v == 0 exactly.
  auto system = oscillator();
  IntegrateOptions options;
  options.method = "rk4";
  options.dt = 0.1;
  options.stepsEndOnOutputTimes = true;
  options.outputTimes = {0, 1.0 / 3, 2.0 / 3, 1.0};
  std::vector<double> stepEnds;
  options.betweenSteps = [&](double, double t1) {
    stepEnds.push_back(t1);
    std::vector<double> X(2);
    system.getState(X);
    X[1] = 0;
    system.setState(X);
    return true;
  };
  std::vector<double> seen, velocities;
  options.observer = [&](double t, std::span<const double> X) {
    seen.push_back(t);
    velocities.push_back(X[1]);
  };
  const auto r = integrate(system, 0.0, 1.0, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.steps, 12u);
  EXPECT_EQ(seen, options.outputTimes);
  for (double v : velocities)
    EXPECT_EQ(v, 0.0);
  for (double t : options.outputTimes) {  // every frame is a step's end, exactly
    if (t > 0) {
      EXPECT_NE(std::find(stepEnds.begin(), stepEnds.end(), t), stepEnds.end()) << t;
    }
  }
  EXPECT_EQ(r.stats.outputEvaluations, 0u);  // nothing was interpolated
}

TEST(BetweenSteps, AnAdaptiveRunRestartsFromWhatTheHookSet) {
  // The first step ending after t = 1 puts the oscillator back to (1, 0); from there it runs
  // as from t = 0, so X(3) = (cos(3 - tR), -sin(3 - tR)) for the restart time tR.
  auto system = oscillator();
  IntegrateOptions options;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  double restart = -1;
  options.betweenSteps = [&](double, double t1) {
    if (restart >= 0 || t1 < 1) return false;
    restart = t1;
    system.setState(std::vector<double>{1.0, 0.0});
    return true;
  };
  const auto r = integrate(system, 0.0, 3.0, options);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GE(restart, 1.0);
  EXPECT_NEAR(system.state()[0], std::cos(3 - restart), 1e-8);
  EXPECT_NEAR(system.state()[1], -std::sin(3 - restart), 1e-8);
}

TEST(BetweenSteps, AStepperKeptByTheCallerCarriesItsHistoryAcrossCalls) {
  // bdf2 is a two-step method: two calls with the same stepper take the steps of one call (to
  // rounding: the second call's times are 0.5 + k h, not (50 + k) h), while a fresh stepper
  // restarts with a backward Euler step and lands measurably elsewhere.
  auto once = oscillator(), kept = oscillator(), fresh = oscillator();
  IntegrateOptions options;
  options.dt = 0.01;
  auto a = makeStepper("bdf2"), b = makeStepper("bdf2"), c = makeStepper("bdf2");
  ASSERT_TRUE(integrate(once, *a, 0.0, 1.0, options).ok());
  ASSERT_TRUE(integrate(kept, *b, 0.0, 0.5, options).ok());
  ASSERT_TRUE(integrate(kept, *b, 0.5, 1.0, options).ok());
  ASSERT_TRUE(integrate(fresh, *c, 0.0, 0.5, options).ok());
  c = makeStepper("bdf2");
  ASSERT_TRUE(integrate(fresh, *c, 0.5, 1.0, options).ok());
  EXPECT_NEAR(once.state()[0], kept.state()[0], 1e-13);
  EXPECT_NEAR(once.state()[1], kept.state()[1], 1e-13);
  EXPECT_GT(std::abs(once.state()[0] - fresh.state()[0]), 1e-8);
}

TEST(IntegrateFailures, EachFailureSaysWhichItIs) {
  IntegrateOptions options;
  auto fine = oscillator();
  options.method = "rk4";
  options.dt = 0.1;
  EXPECT_EQ(integrate(fine, 0.0, 1.0, options).failure, IntegrateFailure::none);

  // Euler at 0.1 on y' = -1000 y: |1 - 100| > 1, the state grows until it is not finite.
  auto stiff = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = -1000 * y[0]; }, {1.0});
  options.method = "euler";
  auto r = integrate(stiff, 0.0, 100.0, options);
  EXPECT_EQ(r.failure, IntegrateFailure::diverged);
  EXPECT_NE(r.message.find("diverged at t = "), std::string::npos) << r.message;
  EXPECT_TRUE(std::isfinite(stiff.state()[0]));  // the last good state is kept

  options.maxSteps = 3;
  r = integrate(fine, 0.0, 1.0, options);
  EXPECT_EQ(r.failure, IntegrateFailure::tooManySteps);
  options.maxSteps = 100'000'000;

  // y' = y^2, y(0) = 1 blows up at t = 1: the adaptive step shrinks to nothing.
  auto blowUp = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = y[0] * y[0]; }, {1.0});
  options.method = "dopri5";
  options.dt = 0;
  r = integrate(blowUp, 0.0, 2.0, options);
  EXPECT_EQ(r.failure, IntegrateFailure::stepTooSmall) << r.message;
  EXPECT_NEAR(r.t, 1.0, 1e-5);  // it stopped at the singularity (the numerical one, near 1)

  // Backward Euler's z = 1 + 0.6 z^2 has no real root: Newton fails, a StepFailure.
  auto noRoot = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = y[0] * y[0]; }, {1.0});
  options.method = "backward_euler";
  options.dt = 0.6;
  options.maxStepSplits = 0;  // in halves it gets further (fixed_step_split_test)
  r = integrate(noRoot, 0.0, 0.9, options);
  EXPECT_EQ(r.failure, IntegrateFailure::newtonFailed);
  EXPECT_EQ(r.status, IntegrateStatus::failed);
  EXPECT_EQ(noRoot.state()[0], 1.0);
}

}  // namespace
}  // namespace phase
