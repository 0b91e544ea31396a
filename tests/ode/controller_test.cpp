// The step-size controllers as objects: their factors against the formulas of HNW I (II.4),
// bounds, no growth after a rejection, and the same method run with I, PI and PID control.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "phase/ode/controller.hpp"
#include "phase/ode/error_controlled.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {
namespace {

TEST(Controller, IControllerIsTheElementaryFormula) {
  IController c;
  // q = 4 (dopri5): 0.9 * err^(-1/5).
  EXPECT_NEAR(c.accepted(0.01, 4), 0.9 * std::pow(0.01, -0.2), 1e-14);
  EXPECT_NEAR(c.accepted(0.5, 4), 0.9 * std::pow(0.5, -0.2), 1e-14);
}

TEST(Controller, PIControllerUsesThePreviousError) {
  PIController c(0.04);
  const double alpha = 0.2 - 0.75 * 0.04;
  EXPECT_NEAR(c.accepted(0.1, 4), 0.9 * std::pow(0.1, -alpha), 1e-14);  // no history: prev = 1
  EXPECT_NEAR(c.accepted(0.3, 4), 0.9 * std::pow(0.3, -alpha) * std::pow(0.1, 0.04), 1e-14);
}

TEST(Controller, PIDControllerUsesTwoPreviousErrors) {
  PIDController c(0.25, 0.5, 0.25);
  c.accepted(0.2, 4);
  c.accepted(0.4, 4);
  const double expected =
      0.9 * std::pow(0.5, -0.25 / 5) * std::pow(0.4, -0.5 / 5) * std::pow(0.2, -0.25 / 5);
  EXPECT_NEAR(c.accepted(0.5, 4), expected, 1e-14);
}

TEST(Controller, FactorsStayWithinTheirBounds) {
  IController c({.safety = 0.9, .minFactor = 0.2, .maxFactor = 10});
  EXPECT_EQ(c.accepted(1e-30, 4), 10);  // a vanishing error grows the step by at most 10
  EXPECT_EQ(c.rejected(1e30, 4), 0.2);  // a huge one shrinks it by at most 5
  EXPECT_LT(c.rejected(1.0001, 4), 1.0);
}

TEST(Controller, NoGrowthRightAfterARejection) {
  PIController c;
  EXPECT_LT(c.rejected(4.0, 4), 1.0);
  EXPECT_EQ(c.accepted(1e-6, 4), 1.0);  // would be 10 without the rejection
  EXPECT_GT(c.accepted(1e-6, 4), 1.0);  // and grows again after that
}

TEST(Controller, EveryKindReachesTheToleranceOnTheSameMethod) {
  for (ControllerKind kind : {ControllerKind::i, ControllerKind::pi, ControllerKind::pid}) {
    auto system = makeOdeSystem(
        [](std::span<const double> y, double, std::span<double> dy) {
          dy[0] = y[1];
          dy[1] = -y[0];
        },
        {1.0, 0.0});
    IntegrateOptions o;
    o.rtol = o.atol = 1e-8;
    o.controller = kind;
    const auto r = integrate(system, 0.0, 10.0, o);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(system.state()[0], std::cos(10.0), 1e-6) << static_cast<int>(kind);
    EXPECT_LT(r.stats.steps, 400u);
  }
}

/// The largest ratio between consecutive accepted steps of `method` on x'' = -x from a first
/// step of 1e-6, far below what the tolerance allows, so that the step grows by the upper bound.
double largestGrowth(const std::string& method, std::optional<ControllerKind> kind,
                     std::optional<ControllerLimits> limits) {
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) {
        dy[0] = y[1];
        dy[1] = -y[0];
      },
      {1.0, 0.0});
  IntegrateOptions o;
  o.method = method;
  o.rtol = o.atol = 1e-8;
  o.dt = 1e-6;
  o.controller = kind;
  o.controllerLimits = limits;
  std::vector<double> times;
  o.observer = [&](double t, std::span<const double>) { times.push_back(t); };
  EXPECT_TRUE(integrate(system, 0.0, 1.0, o).ok());
  double largest = 0;
  for (std::size_t i = 2; i < times.size(); ++i)
    largest = std::max(largest, (times[i] - times[i - 1]) / (times[i - 1] - times[i - 2]));
  return largest;
}

TEST(Controller, EachMethodRunsWithItsReferenceCodesBounds) {
  // Hairer's DOP853 lets the step grow by at most 6, DOPRI5 by 10.
  EXPECT_NEAR(largestGrowth("dop853", {}, {}), 6.0, 1e-9);
  EXPECT_NEAR(largestGrowth("dopri5", {}, {}), 10.0, 1e-9);
  const ControllerSettings dop853 =
      dynamic_cast<ErrorControlledStepper&>(*makeStepper("dop853")).controllerDefaults();
  EXPECT_EQ(dop853.kind, ControllerKind::i);
  EXPECT_EQ(dop853.limits.minFactor, 0.333);
}

TEST(Controller, ExplicitOptionsWinOverTheMethodsDefaults) {
  const ControllerLimits wide{.safety = 0.9, .minFactor = 0.2, .maxFactor = 10};
  EXPECT_NEAR(largestGrowth("dop853", {}, wide), 10.0, 1e-9);
  const ControllerLimits narrow{.safety = 0.9, .minFactor = 0.5, .maxFactor = 2};
  EXPECT_NEAR(largestGrowth("dopri5", ControllerKind::pid, narrow), 2.0, 1e-9);
  // The kind alone: dop853 with PI takes other steps than with its own I control.
  auto count = [](std::optional<ControllerKind> kind) {
    auto system = makeOdeSystem(
        [](std::span<const double> y, double, std::span<double> dy) {
          dy[0] = y[1];
          dy[1] = -y[0] * (1 + 0.5 * y[0] * y[0]);
        },
        {1.0, 0.0});
    IntegrateOptions o;
    o.method = "dop853";
    o.rtol = o.atol = 1e-10;
    o.controller = kind;
    return integrate(system, 0.0, 20.0, o).stats.evaluations;
  };
  EXPECT_EQ(count({}), count(ControllerKind::i));
  EXPECT_NE(count({}), count(ControllerKind::pi));
}

}  // namespace
}  // namespace phase
