#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "phase/ode/implicit.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"
#include "support/methods.hpp"

namespace phase {
namespace {

// The lecture's circle, f(x, y) = (-y, x), written against the solver side alone.
auto circle() {
  return makeOdeSystem(
      [](std::span<const double> X, double, std::span<double> dX) {
        dX[0] = -X[1];
        dX[1] = X[0];
      },
      {1.0, 0.0});
}

TEST(Stepper, NamesAreTheDocumentedOnes) {
  const std::vector<std::string> expected{"euler", "midpoint", "trapezoid", "ralston",
                                          "heun3", "rk4",      "rk38"};
  const auto names = stepperNames();
  for (const auto& name : expected) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  for (const auto& name : names)
    EXPECT_EQ(makeStepper(name)->name(), name);
}

TEST(Stepper, UnknownNameThrowsAndListsTheValidOnes) {
  try {
    (void)makeStepper("rk5000");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("rk5000"), std::string::npos);
    for (const auto& name : stepperNames())
      EXPECT_NE(message.find(name), std::string::npos);
  }
}

TEST(Stepper, EulerSpiralsOutBySqrtOnePlusHSquaredPerStep) {
  auto system = circle();
  auto euler = makeStepper("euler");
  const double h = 0.1;
  double radius = 1.0;
  for (int k = 0; k < 100; ++k) {
    euler->step(system, k * h, h);
    const double r = std::hypot(system.state()[0], system.state()[1]);
    EXPECT_NEAR(r / radius, std::sqrt(1 + h * h), 1e-14);
    radius = r;
  }
  EXPECT_NEAR(radius, std::pow(1 + h * h, 50), 1e-12);
}

TEST(Stepper, MidpointMatchesTheLecturesTwoStageFormula) {
  // X1 = X0 + h f(X0 + h/2 f(X0)), written out by hand for the circle.
  auto system = circle();
  const double h = 0.3;
  makeStepper("midpoint")->step(system, 0.0, h);
  const double xm = 1.0, ym = 0.5 * h;  // X0 + h/2 f(X0), f(X0) = (0, 1)
  EXPECT_NEAR(system.state()[0], 1.0 + h * (-ym), 1e-15);
  EXPECT_NEAR(system.state()[1], 0.0 + h * xm, 1e-15);
}

TEST(Stepper, CountsEvaluations) {
  for (const auto& info : stepperInfos()) {
    if (!info.needs.empty()) continue;  // the circle is first-order only
    const std::string& name = info.name;
    // auto adds 3 every check_interval steps (AutoSwitching tests count them).
    if (name == "auto") continue;
    auto system = circle();
    auto stepper = makeStepper(name);
    for (int k = 0; k < 10; ++k)
      stepper->step(system, 0.0, 0.01);
    const std::uint64_t perStep = stepper->evaluations() / 10;
    // A method that counts Newton iterations (radau5) may take one more on some steps.
    const auto* counting = dynamic_cast<const CountsSolverWork*>(stepper.get());
    if (counting == nullptr || counting->solverCounters().newtonIterations == 0) {
      EXPECT_EQ(stepper->evaluations(), 10 * perStep) << name;
    }
    EXPECT_GE(perStep, static_cast<std::uint64_t>(std::max(1, stepper->order() - 0))) << name;
    stepper->resetEvaluations();
    EXPECT_EQ(stepper->evaluations(), 0u);
  }
}

/// Every registered method that needs more than an OdeSystem (StepperInfo::needs): the
/// splittings ("second-order system") and baraff_witkin ("mechanical system").
std::vector<std::string> methodsWithNeeds() {
  return test::stepperNamesWhere([](const StepperInfo& info) { return !info.needs.empty(); });
}

class MethodWithNeeds : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Registry, MethodWithNeeds, testing::ValuesIn(methodsWithNeeds()),
                         test::MethodName());

TEST_P(MethodWithNeeds, FirstOrderSystemsAreRefusedWithTheReason) {
  // The message names the method and what it needs, as StepperInfo::needs says it.
  const std::string& name = GetParam();
  const auto& infos = stepperInfos();
  const auto info = std::find_if(infos.begin(), infos.end(),
                                 [&name](const StepperInfo& i) { return i.name == name; });
  ASSERT_NE(info, infos.end());
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = -y[0]; }, {1.0});
  try {
    makeStepper(name)->step(system, 0.0, 0.1);
    FAIL() << name << ": no exception";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_NE(message.find(info->needs), std::string::npos) << message;
  }
}

TEST(Stepper, RejectsBadStepSizes) {
  auto system = circle();
  auto stepper = makeStepper("rk4");
  EXPECT_THROW(stepper->step(system, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(stepper->step(system, 0.0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(stepper->step(system, 0.0, INFINITY), std::invalid_argument);
}

TEST(Stepper, FollowsADimensionChangeBetweenSteps) {
  std::vector<double> init3{1.0, 2.0, 3.0};
  auto decay = [](std::span<const double> y, double, std::span<double> dy) {
    for (std::size_t i = 0; i < y.size(); ++i)
      dy[i] = -y[i];
  };
  auto small = makeOdeSystem(decay, {1.0});
  auto large = makeOdeSystem(decay, init3);
  auto stepper = makeStepper("rk4");
  stepper->step(small, 0.0, 0.1);
  stepper->step(large, 0.0, 0.1);
  stepper->step(small, 0.1, 0.1);
  const double factor = 1 - 0.1 + 0.005 - 0.1 * 0.1 * 0.1 / 6 + 1e-4 / 24;  // rk4 on y' = -y
  EXPECT_NEAR(small.state()[0], factor * factor, 1e-15);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(large.state()[i], factor * init3[i], 1e-15);
}

}  // namespace
}  // namespace phase
