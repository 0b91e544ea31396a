#include <gtest/gtest.h>

#include <cmath>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {
namespace {

// y' = t^3 - t y, y(0) = 0, with y(1) = 0.2130613194252668472 (Apache Commons Math / SciPy
// test problem, tests/data/README.md): a non-particle ODE through the adapter.
auto cubicProblem() {
  return makeOdeSystem([](std::span<const double> y, double t,
                          std::span<double> dy) { dy[0] = t * t * t - t * y[0]; },
                       {0.0});
}

TEST(CallableSystem, Rk4ReachesThePublishedValue) {
  auto system = cubicProblem();
  auto stepper = makeStepper("rk4");
  const int steps = 1000;
  for (int k = 0; k < steps; ++k)
    stepper->step(system, k * 1e-3, 1e-3);
  EXPECT_NEAR(system.state()[0], 0.2130613194252668472, 1e-12);
  EXPECT_EQ(stepper->evaluations(), 4u * steps);
}

TEST(CallableSystem, EveryStepperConvergesOnIt) {
  for (const auto& info : stepperInfos()) {
    if (!info.needs.empty()) continue;  // a first-order system: see SymplecticFirstOrder tests
    const std::string& name = info.name;
    SCOPED_TRACE(name);
    auto system = cubicProblem();
    IntegrateOptions options;
    options.method = name;
    options.dt = 1e-3;
    ASSERT_TRUE(integrate(system, 0.0, 1.0, options).ok());
    EXPECT_NEAR(system.state()[0], 0.2130613194252668472, 1e-3);
  }
}

TEST(CallableSystem, WrongSizedSpansThrow) {
  auto system = cubicProblem();
  std::vector<double> two(2);
  EXPECT_THROW(system.getState(two), std::invalid_argument);
  EXPECT_THROW(system.setState(two), std::invalid_argument);
  std::vector<double> one(1);
  EXPECT_THROW(system.evaluateDerivatives(two, 0.0, one), std::invalid_argument);
  EXPECT_THROW(system.evaluateDerivatives(one, 0.0, two), std::invalid_argument);
}

TEST(CallableSystem, EvaluateDoesNotChangeTheState) {
  auto system = cubicProblem();
  std::vector<double> x{5.0}, dx(1);
  system.evaluateDerivatives(x, 2.0, dx);
  EXPECT_DOUBLE_EQ(dx[0], 8.0 - 10.0);
  EXPECT_EQ(system.state()[0], 0.0);
}

}  // namespace
}  // namespace phase
