// makeStepper(name, options): each method's settings, declared once in the registry with their
// defaults, refused when unknown or out of range, and acting on the method.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "phase/ode/integrate.hpp"
#include "phase/ode/method_options.hpp"
#include "phase/ode/number_format.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {
namespace {

auto vanDerPol() {  // mildly stiff (mu = 10), so implicit and Rosenbrock methods have work to do
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = y[1];
        f[1] = 10 * ((1 - y[0] * y[0]) * y[1]) - y[0];
      },
      {2.0, 0.0});
}

std::string messageOf(const std::string& method, const MethodOptions& options) {
  try {
    (void)makeStepper(method, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

class EveryMethod : public ::testing::TestWithParam<StepperInfo> {};

TEST_P(EveryMethod, ItsDeclaredDefaultsAreItsDefaults) {
  // Every default as text, given explicitly, must build the method that no options build: the
  // same steps to the last bit (the text a user reads in 'phase systems' is the value used).
  const StepperInfo& info = GetParam();
  MethodOptions defaults;
  for (const auto& spec : info.options)
    defaults.set(spec.name, spec.defaultValue);
  if (!info.needs.empty()) {  // symplectic and Baraff-Witkin: building is all we can check here
    EXPECT_NO_THROW((void)makeStepper(info.name, defaults));
    return;
  }
  auto plain = vanDerPol(), configured = vanDerPol();
  IntegrateOptions options;
  options.method = info.name;
  options.dt = 1e-3;
  if (info.adaptive) options.dt = 0;
  auto a = makeStepper(info.name), b = makeStepper(info.name, defaults);
  const auto ra = integrate(plain, *a, 0.0, 0.5, options);
  const auto rb = integrate(configured, *b, 0.0, 0.5, options);
  EXPECT_EQ(ra.stats.steps, rb.stats.steps);
  EXPECT_EQ(plain.state()[0], configured.state()[0]);
  EXPECT_EQ(plain.state()[1], configured.state()[1]);
}

TEST_P(EveryMethod, AnUnknownOptionListsTheValidOnesWithDefaults) {
  const StepperInfo& info = GetParam();
  const std::string message = messageOf(info.name, MethodOptions().set("no_such", "1"));
  EXPECT_NE(message.find("'" + info.name + "' has no option 'no_such'"), std::string::npos)
      << message;
  if (info.options.empty()) {
    EXPECT_NE(message.find("its options: none"), std::string::npos) << message;
  }
  for (const auto& spec : info.options) {
    EXPECT_NE(message.find(spec.name + " (default " + spec.defaultValue + ")"), std::string::npos)
        << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryMethod, ::testing::ValuesIn(stepperInfos()),
                         [](const auto& info) { return info.param.name; });

TEST(MethodOptions, BadValuesNameTheOptionAndWhatItExpects) {
  const auto expectMessage = [](const char* method, const char* name, const char* value,
                                const char* expected) {
    const std::string m = messageOf(method, MethodOptions().set(name, value));
    EXPECT_NE(m.find(std::string("option ") + name + ": expected " + expected), std::string::npos)
        << m;
    EXPECT_NE(m.find(std::string("got '") + value + "'"), std::string::npos) << m;
  };
  expectMessage("backward_euler", "newton_tolerance", "-1", "a number > 0");
  expectMessage("backward_euler", "newton_tolerance", "small", "a number > 0");
  expectMessage("backward_euler", "newton_iterations", "0", "a whole number >= 1");
  expectMessage("backward_euler", "newton_iterations", "2.5", "a whole number >= 1");
  expectMessage("backward_euler", "refresh_jacobian", "yes", "true or false");
  expectMessage("rodas4", "linear_solver", "qr", "one of automatic, dense_lu, sparse_lu");
  expectMessage("dopri5", "controller", "p", "one of i, pi, pid");
  expectMessage("dopri5", "safety", "1.5", "a number > 0 and <= 1");
  expectMessage("baraff_witkin", "preconditioner", "ilu",
                "one of diagonal, block_diagonal, symmetric_gauss_seidel");
}

TEST(MethodOptions, NewtonSettingsActOnTheImplicitMethods) {
  // One Newton iteration is not enough for backward Euler on y' = -sinh(5 y) from 2 at h = 1.
  auto hard = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = -std::sinh(5 * y[0]); },
      {2.0});
  EXPECT_NO_THROW(makeStepper("backward_euler")->step(hard, 0.0, 1.0));
  hard.setState(std::vector<double>{2.0});
  auto oneIteration = makeStepper("backward_euler", MethodOptions().set("newton_iterations", "1"));
  EXPECT_THROW(oneIteration->step(hard, 0.0, 1.0), StepFailure);
}

TEST(MethodOptions, ControllerSettingsActOnTheAdaptiveMethods) {
  // A smaller safety factor proposes smaller steps: more of them for the same tolerance.
  const auto steps = [](const MethodOptions& o) {
    auto system = vanDerPol();
    IntegrateOptions options;
    options.rtol = 1e-8;
    auto stepper = makeStepper("dopri5", o);
    return integrate(system, *stepper, 0.0, 5.0, options).stats.steps;
  };
  const auto standard = steps({});
  const auto cautious = steps(MethodOptions().set("safety", "0.5"));
  EXPECT_GT(cautious, standard * 5 / 4) << standard << " vs " << cautious;
  EXPECT_NE(steps(MethodOptions().set("controller", "i")), standard);
}

TEST(MethodOptions, OnlyKeepsTheOptionsAMethodHas) {
  MethodOptions mixed;
  mixed.set("newton_tolerance", "1e-10").set("cg_tolerance", "1e-4").set("safety", "0.8");
  const MethodOptions forBw = mixed.only(stepperInfo("baraff_witkin").options);
  ASSERT_EQ(forBw.values.size(), 1u);
  EXPECT_EQ(forBw.values.at("cg_tolerance"), "1e-4");
  EXPECT_TRUE(mixed.only(stepperInfo("rk4").options).empty());
  EXPECT_THROW((void)stepperInfo("rk5"), std::invalid_argument);
}

TEST(NumberFormat, NumbersPrintAsGiven) {
  EXPECT_EQ(formatNumber(-1e-9), "-1e-09");
  EXPECT_EQ(formatNumber(0.001), "0.001");
  EXPECT_EQ(formatNumber(2.5), "2.5");
  EXPECT_EQ(formatNumber(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(std::nan("")), "nan");
}

}  // namespace
}  // namespace phase
