// auto: an explicit pair while the problem is not stiff, a stiff method while it is. Checked
// against the stability boundaries of the explicit methods' own stability polynomials, a
// non-stiff problem (where auto must be dopri5 step for step), and stiff reference problems.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "phase/ode/auto_switching.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/stepper.hpp"
#include "stiff_problems.hpp"
#include "support/reference.hpp"

namespace phase {
namespace {

/// The x > 0 where |R(-x)| = 1 for the polynomial R(z) = sum c_k z^k, by bisection on [lo, hi]
/// (|R| < 1 at lo, > 1 at hi).
double polynomialBoundary(const std::vector<double>& c, double lo, double hi) {
  const auto r = [&](double x) {
    double sum = 0, power = 1;
    for (double ck : c) {
      sum += ck * power;
      power *= -x;
    }
    return std::abs(sum) - 1;
  };
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (r(mid) < 0 ? lo : hi) = mid;
  }
  return lo;
}

std::unique_ptr<ErrorControlledStepper> adaptive(const char* name) {
  std::unique_ptr<Stepper> s = makeStepper(name);
  return std::unique_ptr<ErrorControlledStepper>(static_cast<ErrorControlledStepper*>(s.release()));
}

TEST(AutoSwitching, StabilityBoundariesMatchTheMethodsPolynomials) {
  // bs3's propagated solution is order 3 with 3 stages that count: R = 1 + z + z^2/2 + z^3/6.
  EXPECT_NEAR(realStabilityBoundary(*adaptive("bs3")),
              polynomialBoundary({1, 1, 1.0 / 2, 1.0 / 6}, 2, 3), 1e-9);
  // DOPRI5 (Hairer, Norsett & Wanner I, IV.2): R = sum_{k<=5} z^k/k! + z^6/600, whose
  // boundary is where R(-x) comes back up to +1.
  EXPECT_NEAR(realStabilityBoundary(*adaptive("dopri5")),
              polynomialBoundary({1, 1, 1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120, 1.0 / 600}, 3, 3.5),
              1e-9);
  EXPECT_EQ(realStabilityBoundary(*adaptive("rodas4")), std::numeric_limits<double>::infinity());
}

TEST(AutoSwitching, OnANonStiffProblemItIsDopri5StepForStep) {
  // The harmonic oscillator: h rho = h stays far below dopri5's boundary, so auto never
  // switches; its steps and states are dopri5's, plus 3 evaluations per 5 steps for the checks.
  const auto run = [](const char* method, IntegrateStats& stats) {
    auto system = makeOdeSystem(
        [](std::span<const double> y, double, std::span<double> f) {
          f[0] = y[1];
          f[1] = -y[0];
        },
        {1.0, 0.0});
    IntegrateOptions options;
    options.method = method;
    options.rtol = 1e-8;
    options.atol = 1e-10;
    const IntegrateResult r = integrate(system, 0.0, 20.0, options);
    EXPECT_TRUE(r.ok()) << r.message;
    stats = r.stats;
    const auto x = system.state();
    return std::vector<double>(x.begin(), x.end());
  };
  IntegrateStats dopri5, automatic;
  const std::vector<double> a = run("dopri5", dopri5);
  const std::vector<double> b = run("auto", automatic);
  EXPECT_EQ(a, b);
  EXPECT_EQ(automatic.steps, dopri5.steps);
  EXPECT_EQ(automatic.switches, 0u);
  EXPECT_EQ(automatic.stiffSteps, 0u);
  EXPECT_EQ(automatic.evaluations, dopri5.evaluations + 3 * (automatic.steps / 5));
}

TEST(AutoSwitching, RobertsonSwitchesToTheStiffMethodAndStaysThere) {
  // Robertson to 1e11, no Jacobian: dopri5 alone needs millions of steps here.
  auto system = test::robertsonWithoutJacobian();
  IntegrateOptions options;
  options.method = "auto";
  options.rtol = 1e-6;
  options.atolPerComponent = {1e-12, 1e-18, 1e-6};
  options.maxSteps = 20'000;
  const IntegrateResult r = integrate(system, 0.0, 1e11, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.switches, 1u);
  EXPECT_GT(r.stats.stiffTime, 0.999 * 1e11);
  EXPECT_LT(r.stats.steps, 2'000u);
  const std::vector<double> reference = test::referenceArray({"robertson", "y_end"});
  const auto y = system.state();
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(y[i], reference[i], 1e-4 * std::abs(reference[i])) << i;
}

TEST(AutoSwitching, EveryStiffMethodCanBeTheStiffOne) {
  // Robertson to 1e11 without a Jacobian at rtol 1e-6: one switch, and the reference reached.
  const std::vector<double> reference = test::referenceArray({"robertson", "y_end"});
  for (const char* stiff : {"rosenbrock23", "rodas4", "rodas5p", "radau5", "bdf"}) {
    auto system = test::robertsonWithoutJacobian();
    IntegrateOptions options;
    options.rtol = 1e-6;
    options.atolPerComponent = {1e-12, 1e-18, 1e-6};
    options.maxSteps = 50'000;
    auto stepper = makeStepper("auto", MethodOptions{}.set("stiff", stiff));
    const IntegrateResult r = integrate(system, *stepper, 0.0, 1e11, options);
    ASSERT_TRUE(r.ok()) << stiff << ": " << r.message;
    EXPECT_EQ(r.stats.switches, 1u) << stiff;
    const auto y = system.state();
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(y[i], reference[i], 1e-3 * std::abs(reference[i])) << stiff << " " << i;
  }
}

TEST(AutoSwitching, TheRtolPicksTheStiffMethod) {
  // By default auto takes rodas5p down to rtol 1e-8 and radau5 below it: step for step the same
  // run as auto told to use that one method. A stiff method given by name holds at every rtol.
  const auto run = [](double rtol, const MethodOptions& given) {
    auto system = test::robertsonWithoutJacobian();
    IntegrateOptions options;
    options.rtol = rtol;
    options.atolPerComponent = {1e-2 * rtol, 1e-8 * rtol, 1e-2 * rtol};
    options.maxSteps = 100'000;
    auto stepper = makeStepper("auto", given);
    const IntegrateResult r = integrate(system, *stepper, 0.0, 1e11, options);
    EXPECT_TRUE(r.ok()) << r.message;
    return std::pair{r.stats, std::vector<double>(system.state().begin(), system.state().end())};
  };
  const auto same = [](const auto& a, const auto& b) {
    return a.first.steps == b.first.steps && a.first.evaluations == b.first.evaluations &&
           a.first.jacobians == b.first.jacobians && a.second == b.second;
  };
  const MethodOptions automatic;
  const auto rodas5p = MethodOptions{}.set("stiff", "rodas5p");
  const auto radau5 = MethodOptions{}.set("stiff", "radau5");
  EXPECT_TRUE(same(run(1e-6, automatic), run(1e-6, rodas5p)));
  EXPECT_FALSE(same(run(1e-6, automatic), run(1e-6, radau5)));
  EXPECT_TRUE(same(run(1e-10, automatic), run(1e-10, radau5)));
  EXPECT_FALSE(same(run(1e-10, automatic), run(1e-10, rodas5p)));
  // The threshold and the tight method are options too.
  EXPECT_TRUE(same(run(1e-6, MethodOptions{}.set("tight_below", "1e-5")), run(1e-6, radau5)));
  EXPECT_TRUE(same(run(1e-10, MethodOptions{}.set("stiff_tight", "bdf")),
                   run(1e-10, MethodOptions{}.set("stiff", "bdf"))));
  EXPECT_TRUE(same(run(1e-10, MethodOptions{}.set("stiff_tight", "none")), run(1e-10, rodas5p)));
}

TEST(AutoSwitching, VanDerPolSwitchesBackAndForthAcrossItsFastTransition) {
  // epsilon = 1e-6 on [0, 2]: stiff on the slow branches, not stiff (h tiny) in the jump near
  // t = 0.8, where the stiff method's steps are small enough for dopri5.
  auto system = test::vanDerPol();
  IntegrateOptions options;
  options.method = "auto";
  options.rtol = 1e-6;
  options.atol = 1e-6;
  options.maxSteps = 200'000;
  const IntegrateResult r = integrate(system, 0.0, 2.0, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GE(r.stats.switches, 2u);
  EXPECT_GT(r.stats.stiffTime, 1.5);
  const auto y = system.state();
  EXPECT_NEAR(y[0], test::kVanDerPolAt2[0], 1e-4);
  EXPECT_NEAR(y[1], test::kVanDerPolAt2[1], 1e-3);
}

TEST(AutoSwitching, AFixedStepBeyondTheExplicitBoundarySwitchesBeforeItDiverges) {
  // y' = -1000 y at h = 0.01: h rho = 10 > 3.3, where dopri5's fixed steps grow by |R(-10)|.
  const auto run = [](const char* method) {
    auto system = makeOdeSystem(
        [](std::span<const double> y, double, std::span<double> f) { f[0] = -1000 * y[0]; }, {1.0});
    IntegrateOptions options;
    options.method = method;
    options.adaptive = false;
    options.dt = 0.01;
    const IntegrateResult r = integrate(system, 0.0, 1.0, options);
    return std::pair{r, system.state()[0]};
  };
  EXPECT_FALSE(run("dopri5").first.ok());
  const auto [r, y] = run("auto");
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.switches, 1u);
  EXPECT_EQ(r.stats.stiffSteps, r.stats.steps);
  EXPECT_LT(std::abs(y), 1e-6);  // exp(-1000) ~ 0: the stiff method damps it
}

TEST(AutoSwitching, FixedStepsUseTheFixedStepStiffMethod) {
  // y' = -1000 y at h = 0.01: stiff from the first step. By default the stiff method of fixed
  // steps is bdf (Newton iterations counted); stiff_fixed = none takes stiff (rodas5p, none),
  // and a stiff given alone is used at fixed steps too.
  const auto run = [](const MethodOptions& given) {
    auto system = makeOdeSystem(
        [](std::span<const double> y, double, std::span<double> f) { f[0] = -1000 * y[0]; }, {1.0});
    auto stepper = makeStepper("auto", given);
    IntegrateOptions options;
    options.adaptive = false;
    options.dt = 0.01;
    return integrate(system, *stepper, 0.0, 1.0, options);
  };
  const IntegrateResult byDefault = run({});
  ASSERT_TRUE(byDefault.ok()) << byDefault.message;
  EXPECT_EQ(byDefault.stats.stiffSteps, byDefault.stats.steps);
  EXPECT_GT(byDefault.stats.newtonIterations, 0u);
  for (const MethodOptions& rosenbrock :
       {MethodOptions{}.set("stiff_fixed", "none"), MethodOptions{}.set("stiff", "rodas4")}) {
    const IntegrateResult r = run(rosenbrock);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.stats.stiffSteps, r.stats.steps);
    EXPECT_EQ(r.stats.newtonIterations, 0u);
    EXPECT_GT(r.stats.factorizations, 0u);
  }
}

TEST(AutoSwitching, AReusedStepperChecksBeforeTheFirstFixedStepOfEachRun) {
  // The same stepper runs a non-stiff problem (it stays explicit), then y' = -1000 y at
  // h = 0.01 from t = 0 again: that run's first step must already be stiff.
  auto stepper = makeStepper("auto");
  IntegrateOptions options;
  options.adaptive = false;
  options.dt = 0.01;
  auto mild = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = -y[0]; }, {1.0});
  const IntegrateResult first = integrate(mild, *stepper, 0.0, 1.0, options);
  ASSERT_TRUE(first.ok()) << first.message;
  EXPECT_EQ(first.stats.stiffSteps, 0u);
  auto stiff = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = -1000 * y[0]; }, {1.0});
  const IntegrateResult second = integrate(stiff, *stepper, 0.0, 1.0, options);
  ASSERT_TRUE(second.ok()) << second.message;
  EXPECT_EQ(second.stats.switches, 1u);
  EXPECT_EQ(second.stats.stiffSteps, second.stats.steps);
}

TEST(AutoSwitching, AChainAtRestUnderGravitySwitchesBeforeItsFirstFixedStep) {
  // 20 unit masses on springs of stiffness 10^4 in a line, the first held, starting at rest at
  // their rest lengths under gravity: f is g on every free mass, and J f is zero but next to the
  // held one, so a check started from f alone read h rho ~ 2 where it is 10 (rho = 2 sqrt(k)
  // = 200, h = 0.05) and dopri5 stepped on and diverged. State [x1, v1, x2, v2, ...].
  constexpr int kMasses = 20;
  constexpr double kStiffness = 1e4, kGravity = -9.81;
  std::vector<double> start(2 * kMasses, 0.0);
  for (int i = 0; i < kMasses; ++i)
    start[static_cast<std::size_t>(2 * i)] = i;
  const auto chain = [](std::span<const double> y, double, std::span<double> f) {
    const auto x = [&](int i) { return y[static_cast<std::size_t>(2 * i)]; };
    f[0] = f[1] = 0;  // held
    for (int i = 1; i < kMasses; ++i) {
      double force = kGravity - kStiffness * (x(i) - x(i - 1) - 1);
      if (i + 1 < kMasses) force += kStiffness * (x(i + 1) - x(i) - 1);
      f[static_cast<std::size_t>(2 * i)] = y[static_cast<std::size_t>(2 * i + 1)];
      f[static_cast<std::size_t>(2 * i + 1)] = force;
    }
  };
  // The largest |x_i - i| of a run: the sag under gravity is below 0.2 (the weight below each
  // spring over k, summed), so a run that stays near it is stable.
  const auto run = [&](const char* method) {
    auto system = makeOdeSystem(chain, start);
    IntegrateOptions options;
    options.method = method;
    options.adaptive = false;
    options.dt = 0.05;
    double largest = 0;
    options.observer = [&](double, std::span<const double> y) {
      for (int i = 0; i < kMasses; ++i)
        largest = std::max(largest, std::abs(y[static_cast<std::size_t>(2 * i)] - i));
    };
    const IntegrateResult r = integrate(system, 0.0, 2.0, options);
    return std::pair{r, largest};
  };
  EXPECT_GT(run("dopri5").second, 1e3);
  const auto [r, largest] = run("auto");
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.switches, 1u);
  EXPECT_EQ(r.stats.stiffSteps, r.stats.steps);
  EXPECT_LT(largest, 0.5);
}

TEST(AutoSwitching, AtFixedStepsARotationStaysExplicit) {
  // x' = -y, y' = x from (1, 0): rho = 1, h = 0.05. Where y ~ 0 the error weights of x and y
  // differ a thousandfold, and the weighted J's norm (which the check used to read as rho) is
  // ~1000: auto went stiff for 15 of 40 steps. Its spectral radius is 1 in any weighting.
  auto rotation = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = -y[1];
        f[1] = y[0];
      },
      {1.0, 0.0});
  IntegrateOptions options;
  options.method = "auto";
  options.adaptive = false;
  options.dt = 0.05;
  const IntegrateResult r = integrate(rotation, 0.0, 2.0, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.switches, 0u);
  EXPECT_EQ(r.stats.stiffSteps, 0u);
}

TEST(AutoSwitching, BadChoicesAreRefused) {
  EXPECT_THROW(makeStepper("auto", MethodOptions{}.set("stiff", "dopri5")), std::invalid_argument);
  EXPECT_THROW(makeStepper("auto", MethodOptions{}.set("explicit", "rodas4")),
               std::invalid_argument);
  EXPECT_THROW(makeStepper("auto", MethodOptions{}.set("explicit", "rk4")), std::invalid_argument);
  EXPECT_THROW(makeStepper("auto", MethodOptions{}.set("check_interval", "0")),
               std::invalid_argument);
  EXPECT_THROW(makeStepper("auto", MethodOptions{}.set("stiff_tight", "dop853")),
               std::invalid_argument);
  EXPECT_THROW(makeStepper("auto", MethodOptions{}.set("stiff_fixed", "dopri5")),
               std::invalid_argument);
  EXPECT_THROW(makeStepper("auto", MethodOptions{}.set("tight_below", "0")), std::invalid_argument);
  EXPECT_THROW(makeStepper("auto", MethodOptions{}.set("tight_below", "-1e-8")),
               std::invalid_argument);
  for (const char* stiff : {"rosenbrock23", "rodas4", "rodas5p", "radau5", "bdf"})
    EXPECT_NO_THROW(makeStepper("auto", MethodOptions{}.set("stiff", stiff))) << stiff;
}

}  // namespace
}  // namespace phase
