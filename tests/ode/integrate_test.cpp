#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "support/reference_odes.hpp"

namespace phase {
namespace {

using reference::oscillator;

TEST(Integrate, EndsExactlyOnT1WithAShortenedLastStep) {
  auto system = oscillator();
  IntegrateOptions options;
  options.method = "rk4";  // fixed steps of dt
  options.dt = 0.3;
  const auto r = integrate(system, 0.0, 1.0, options);  // steps 0.3, 0.3, 0.3, 0.1
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.stats.steps, 4u);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_NEAR(system.state()[0], std::cos(1.0), 1e-3);
}

TEST(Integrate, ObserverAtOutputTimesOffTheStepGrid) {
  auto system = oscillator();
  IntegrateOptions options;
  options.method = "rk4";  // fixed steps of dt
  options.dt = 0.01;
  for (int k = 0; k <= 30; ++k)
    options.outputTimes.push_back(k / 30.0 * 2.0);  // 1/15 s frames
  std::vector<double> seen;
  double worst = 0;
  options.observer = [&](double t, std::span<const double> X) {
    seen.push_back(t);
    worst = std::max({worst, std::abs(X[0] - std::cos(t)), std::abs(X[1] + std::sin(t))});
  };
  const auto r = integrate(system, 0.0, 2.0, options);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(seen, options.outputTimes);
  // rk4 at 0.01 is good to ~1e-10; the cubic Hermite interpolant adds ~h^4/384 ~ 3e-11.
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(r.stats.steps, 200u);  // output never changed the steps
}

TEST(Integrate, ObserverEveryStepWithoutOutputTimes) {
  auto system = oscillator();
  IntegrateOptions options;
  options.method = "rk4";  // fixed steps of dt
  options.dt = 0.25;
  int calls = 0;
  options.observer = [&](double, std::span<const double>) { ++calls; };
  ASSERT_TRUE(integrate(system, 0.0, 1.0, options).ok());
  EXPECT_EQ(calls, 5);
}

TEST(Integrate, DivergenceIsReportedAndTheLastGoodStateKept) {
  // y' = y^2, y(0) = 1 blows up at t = 1.
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) { dy[0] = y[0] * y[0]; }, {1.0});
  IntegrateOptions options;
  options.method = "euler";
  options.dt = 0.05;
  const auto r = integrate(system, 0.0, 100.0, options);
  EXPECT_EQ(r.status, IntegrateStatus::failed);
  EXPECT_NE(r.message.find("diverged at t = "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("try a smaller step or another integrator"), std::string::npos);
  EXPECT_TRUE(std::isfinite(system.state()[0]));
  EXPECT_LT(r.t, 100.0);
}

TEST(Integrate, BadOptionsThrow) {
  auto system = oscillator();
  IntegrateOptions options;
  options.method = "rk4";  // fixed steps of dt
  options.dt = 0.1;
  EXPECT_THROW(integrate(system, 1.0, 0.0, options), std::invalid_argument);
  options.dt = -0.1;
  EXPECT_THROW(integrate(system, 0.0, 1.0, options), std::invalid_argument);
  options.dt = 0.1;
  options.method = "nope";
  EXPECT_THROW(integrate(system, 0.0, 1.0, options), std::invalid_argument);
  options.method = "rk4";
  options.outputTimes = {0.5, 0.2};
  EXPECT_THROW(integrate(system, 0.0, 1.0, options), std::invalid_argument);
  options.outputTimes = {2.0};
  EXPECT_THROW(integrate(system, 0.0, 1.0, options), std::invalid_argument);
}

}  // namespace
}  // namespace phase

namespace phase {
namespace {

TEST(IntegrateAdaptive, FailsWithAClearMessageWhenTheStepUnderflows) {
  // y' = y^2 from y(0) = 1 has a pole at t = 1: the step shrinks until t cannot resolve it.
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) { dy[0] = y[0] * y[0]; }, {1.0});
  const auto r = integrate(system, 0.0, 2.0, IntegrateOptions{});
  EXPECT_EQ(r.status, IntegrateStatus::failed);
  EXPECT_NE(r.message.find("below the resolution of t"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("h = "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("at t = 1.0000"), std::string::npos) << r.message;
  EXPECT_NEAR(r.t, 1.0, 1e-3);
}

TEST(IntegrateAdaptive, MaxStepsAndHmax) {
  auto system = oscillator();
  IntegrateOptions o;
  o.maxSteps = 5;
  auto r = integrate(system, 0.0, 100.0, o);
  EXPECT_EQ(r.status, IntegrateStatus::failed);
  EXPECT_NE(r.message.find("maxSteps = 5"), std::string::npos) << r.message;
  auto again = oscillator();
  o.maxSteps = 1000;
  o.hmax = 0.01;
  r = integrate(again, 0.0, 1.0, o);
  ASSERT_TRUE(r.ok());
  EXPECT_GE(r.stats.steps, 100u);
}

TEST(IntegrateAdaptive, OutputTimesNeverShortenSteps) {
  auto a = oscillator(), b = oscillator();
  IntegrateOptions o;
  const auto plain = integrate(a, 0.0, 5.0, o);
  for (int k = 0; k <= 500; ++k)
    o.outputTimes.push_back(k * 0.01);
  double worst = 0;
  o.observer = [&](double t, std::span<const double> X) {
    worst = std::max(worst, std::abs(X[0] - std::cos(t)));
  };
  const auto dense = integrate(b, 0.0, 5.0, o);
  EXPECT_EQ(dense.stats.steps, plain.stats.steps);
  EXPECT_EQ(dense.stats.evaluations, plain.stats.evaluations);
  EXPECT_LT(worst, 1e-5);  // rtol 1e-6
  EXPECT_EQ(b.state()[0], a.state()[0]);
}

TEST(IntegrateAdaptive, PerComponentAbsoluteTolerance) {
  auto system = oscillator();
  IntegrateOptions o;
  o.atolPerComponent = {1e-9};  // wrong size
  EXPECT_THROW(integrate(system, 0.0, 1.0, o), std::invalid_argument);
  o.atolPerComponent = {1e-9, -1};
  EXPECT_THROW(integrate(system, 0.0, 1.0, o), std::invalid_argument);
  o.atolPerComponent = {1e-12, 1e-12};
  o.rtol = 1e-12;
  ASSERT_TRUE(integrate(system, 0.0, 1.0, o).ok());
  EXPECT_NEAR(system.state()[0], std::cos(1.0), 1e-10);
  o.rtol = NAN;
  EXPECT_THROW(integrate(system, 0.0, 1.0, o), std::invalid_argument);
}

}  // namespace
}  // namespace phase
