// bdf: measured orders at each pinned order, the stiff reference problems with analytic and
// finite-difference Jacobians, Jacobian and factorisation reuse, dense output and events.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "phase/ode/bdf.hpp"
#include "phase/ode/integrate.hpp"
#include "stiff_problems.hpp"
#include "support/reference.hpp"

namespace phase {
namespace {

// y'' = -y as a first-order system: y = (cos t, -sin t).
auto oscillator() {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = y[1];
        f[1] = -y[0];
      },
      {1.0, 0.0});
}

struct OscillatorRun {
  IntegrateResult result;
  double error = 0;
};

OscillatorRun oscillatorRun(int maxOrder, double tol) {
  auto system = oscillator();
  auto stepper = makeStepper("bdf", MethodOptions().set("max_order", std::to_string(maxOrder)));
  IntegrateOptions o;
  o.rtol = o.atol = tol;
  const double t1 = 20;
  OscillatorRun run{integrate(system, *stepper, 0.0, t1, o)};
  run.error = std::hypot(system.state()[0] - std::cos(t1), system.state()[1] + std::sin(t1));
  return run;
}

TEST(Bdf, MeasuredOrderAtEachPinnedOrder) {
  // With max_order = k the method runs at order k once started (at tight tolerances a higher
  // order always proposes the longer step). The global error then falls as steps^-k: the
  // slope between two tolerances, measured on the oscillator's closed form.
  const double tolerances[5][2] = {
      {1e-4, 1e-6}, {1e-5, 1e-8}, {1e-6, 1e-9}, {1e-7, 1e-10}, {1e-7, 1e-11}};
  for (int k = 1; k <= 5; ++k) {
    const OscillatorRun a = oscillatorRun(k, tolerances[k - 1][0]);
    const OscillatorRun b = oscillatorRun(k, tolerances[k - 1][1]);
    ASSERT_TRUE(a.result.ok() && b.result.ok()) << k;
    const double p =
        std::log(a.error / b.error) / std::log(static_cast<double>(b.result.stats.steps) /
                                               static_cast<double>(a.result.stats.steps));
    std::printf("bdf max_order %d: %llu -> %llu steps, error %.3g -> %.3g, order %.2f\n", k,
                static_cast<unsigned long long>(a.result.stats.steps),
                static_cast<unsigned long long>(b.result.stats.steps), a.error, b.error, p);
    EXPECT_NEAR(p, k, 0.35) << "max_order " << k;
  }
}

TEST(Bdf, MaxOrderOutsideOneToFiveIsRefused) {
  EXPECT_THROW((void)makeStepper("bdf", MethodOptions().set("max_order", "6")),
               std::invalid_argument);
  EXPECT_THROW((void)makeStepper("bdf", MethodOptions().set("max_order", "0")),
               std::invalid_argument);
  BdfOptions o;
  o.maxOrder = 0;
  EXPECT_THROW((void)makeBdfStepper(o), std::invalid_argument);
  // bdf chooses its own steps: the controller's options are not among its options.
  EXPECT_THROW((void)makeStepper("bdf", MethodOptions().set("safety", "0.8")),
               std::invalid_argument);
}

// The stiff reference problems, as in stiff_test.cpp: worst relative error of any component.
struct Problem {
  const char* name;
  double t1;
  std::vector<double> reference;
  double atolPerRtol;  // atol = rtol * this (Robertson: per component, below)
  double bound;        // error bound, in units of rtol
};

double worstRelativeError(const OdeSystem& system, std::span<const double> reference) {
  std::vector<double> y(system.dimension());
  system.getState(y);
  double worst = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    worst = std::max(worst, std::abs(y[i] - reference[i]) / std::abs(reference[i]));
  return worst;
}

struct Measured {
  IntegrateResult result;
  double error = 0, wall = 0;
};

Measured solve(OdeSystem& system, const Problem& p, double rtol) {
  IntegrateOptions o;
  o.method = "bdf";
  o.rtol = rtol;
  if (std::string(p.name) == "Robertson") {
    o.atolPerComponent = {rtol * 1e-10, rtol * 1e-16, rtol * 1e-4};
  } else {
    o.atolPerComponent.assign(system.dimension(), rtol * p.atolPerRtol);
  }
  const auto start = std::chrono::steady_clock::now();
  Measured m{integrate(system, 0.0, p.t1, o)};
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.error = worstRelativeError(system, p.reference);
  return m;
}

void print(const Problem& p, double rtol, const char* jacobian, const Measured& m) {
  const auto& s = m.result.stats;
  std::printf("| %s | %g | %s | %llu | %llu | %llu | %llu | %llu | %llu | %llu | %.2e | %.2f |\n",
              p.name, rtol, jacobian, static_cast<unsigned long long>(s.steps),
              static_cast<unsigned long long>(s.rejected),
              static_cast<unsigned long long>(s.evaluations),
              static_cast<unsigned long long>(s.jacobians),
              static_cast<unsigned long long>(s.factorizations),
              static_cast<unsigned long long>(s.newtonIterations),
              static_cast<unsigned long long>(s.convergenceFailures), m.error, 1e3 * m.wall);
}

template <class Analytic, class Differenced>
void checkProblem(const Problem& p, Analytic makeAnalytic, Differenced makeDifferenced) {
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    auto analytic = makeAnalytic();
    auto differenced = makeDifferenced();
    const Measured a = solve(analytic, p, rtol);
    const Measured d = solve(differenced, p, rtol);
    ASSERT_TRUE(a.result.ok()) << p.name << ": " << a.result.message;
    ASSERT_TRUE(d.result.ok()) << p.name << ": " << d.result.message;
    print(p, rtol, "analytic", a);
    print(p, rtol, "differences", d);
    EXPECT_LT(a.error, p.bound * rtol) << p.name << " rtol " << rtol;
    EXPECT_LT(d.error, p.bound * rtol) << p.name << " rtol " << rtol << " (differences)";
    // Differences must cost no more than 1.3 times the steps, and reach an error within 3 times.
    EXPECT_LE(static_cast<double>(d.result.stats.steps),
              1.3 * static_cast<double>(a.result.stats.steps))
        << p.name << " rtol " << rtol;
    EXPECT_LT(d.error, 3 * std::max(a.error, 0.01 * rtol)) << p.name << " rtol " << rtol;
    // Modified Newton: J and its LU are kept over many steps.
    for (const Measured* m : {&a, &d}) {
      const auto& s = m->result.stats;
      EXPECT_GT(s.jacobians, 0u);
      EXPECT_LT(5 * s.jacobians, s.steps) << p.name << " rtol " << rtol;
      EXPECT_LT(s.factorizations, s.steps) << p.name << " rtol " << rtol;
      EXPECT_GE(s.newtonIterations, s.steps);
    }
  }
}

TEST(Bdf, RobertsonAgainstTheReference) {
  const Problem p{"Robertson", 1e11, test::referenceArray({"robertson", "y_end"}), 0, 100};
  checkProblem(
      p, [] { return test::Robertson(); }, [] { return test::robertsonWithoutJacobian(); });
}

TEST(Bdf, HiresAgainstTheReference) {
  const Problem p{"HIRES", 321.8122, test::referenceArray({"hires", "y_end"}), 1e-4, 100};
  checkProblem(p, test::hiresWithJacobian, test::hires);
}

TEST(Bdf, OregonatorAgainstTheReference) {
  // Its relaxation oscillations amplify local errors (see stiff_test.cpp).
  const Problem p{"OREGO", 360.0, test::referenceArray({"orego", "y_end"}), 1e-2, 1000};
  checkProblem(p, test::oregoWithJacobian, test::orego);
}

TEST(Bdf, VanDerPolAgainstThePublishedValue) {
  const Problem p{"VDPOL", 2.0, {test::kVanDerPolAt2[0], test::kVanDerPolAt2[1]}, 1, 100};
  checkProblem(p, test::vanDerPolWithJacobian, test::vanDerPol);
}

TEST(Bdf, DenseOutputFollowsTheClosedForm) {
  // Output at 201 times from the interpolating polynomial of each step, against cos t: within
  // a small multiple of the tolerance, as the steps' own ends are.
  for (double tol : {1e-5, 1e-8}) {
    auto system = oscillator();
    IntegrateOptions o;
    o.method = "bdf";
    o.rtol = o.atol = tol;
    for (int k = 0; k <= 200; ++k)
      o.outputTimes.push_back(0.1 * k);
    double worst = 0;
    int calls = 0;
    o.observer = [&](double t, std::span<const double> X) {
      worst = std::max({worst, std::abs(X[0] - std::cos(t)), std::abs(X[1] + std::sin(t))});
      ++calls;
    };
    const auto r = integrate(system, 0.0, 20.0, o);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(calls, 201);
    const double end =
        std::hypot(system.state()[0] - std::cos(20.0), system.state()[1] + std::sin(20.0));
    EXPECT_LT(worst, 3 * std::max(end, tol)) << tol;
    EXPECT_LT(worst, 300 * tol) << tol;
    EXPECT_LT(r.stats.steps, 100u * static_cast<unsigned>(-std::log10(tol)));  // not tiny steps
  }
}

TEST(Bdf, DenseOutputOfAnOrderOneStepIsTheLineThroughItsEnds) {
  // One order-1 step from the start is backward Euler; after it the interpolant is the line
  // through both ends, so at the middle it matches (y0 + y1) / 2 exactly.
  auto stepper = makeBdfStepper();
  auto system = oscillator();
  std::vector<double> x{1.0, 0.0}, xNew(2), error(2), mid(2), end(2);
  stepper->attempt(system, 0.0, x, 0.01, xNew, error);
  stepper->accept(system);
  stepper->interpolate(0.01, end);
  EXPECT_EQ(end[0], xNew[0]);
  EXPECT_EQ(end[1], xNew[1]);
  stepper->interpolate(0.0, end);
  EXPECT_NEAR(end[0], 1.0, 1e-15);
  EXPECT_NEAR(end[1], 0.0, 1e-15);
  stepper->interpolate(0.005, mid);
  EXPECT_NEAR(mid[0], 0.5 * (1.0 + xNew[0]), 1e-15);
  EXPECT_NEAR(mid[1], 0.5 * (0.0 + xNew[1]), 1e-15);
}

TEST(Bdf, BouncingImpactsMatchTheClosedForm) {
  // The bouncing oscillator of events_test.cpp: x = |sin(t + 1.2)|, impacts at k pi - 1.2.
  // Each bounce restarts bdf at order 1 from the changed state.
  const auto impacts = reference::numbers({"bouncing", "impacts"});
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) {
        dy[0] = y[1];
        dy[1] = -y[0];
      },
      reference::numbers({"bouncing", "x0"}));
  Event bounce;
  bounce.g = [](double, std::span<const double> X) { return X[0]; };
  bounce.direction = EventDirection::falling;
  bounce.action = [](double, std::span<double> X) { X[1] = -X[1]; };
  IntegrateOptions o;
  o.method = "bdf";
  o.rtol = o.atol = 1e-10;
  o.events = {bounce};
  double worst = 0;
  for (int k = 0; k <= 120; ++k)
    o.outputTimes.push_back(k * 0.1);
  o.observer = [&](double t, std::span<const double> X) {
    worst = std::max(worst, std::abs(X[0] - std::abs(std::sin(t + 1.2))));
  };
  const auto r = integrate(system, 0.0, 12.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), impacts.size());
  for (std::size_t i = 0; i < impacts.size(); ++i)
    EXPECT_NEAR(r.events[i].t, impacts[i], 1e-7) << i;
  EXPECT_LT(worst, 1e-7);
}

TEST(Bdf, TerminalEventAndHmax) {
  // Stop where cos t first falls to zero (t = pi/2), with steps of at most 0.05.
  auto system = oscillator();
  Event zero;
  zero.g = [](double, std::span<const double> X) { return X[0]; };
  zero.terminal = true;
  IntegrateOptions o;
  o.method = "bdf";
  o.rtol = o.atol = 1e-9;
  o.hmax = 0.05;
  o.events = {zero};
  const auto r = integrate(system, 0.0, 10.0, o);
  EXPECT_EQ(r.status, IntegrateStatus::event);
  EXPECT_NEAR(r.t, std::numbers::pi / 2, 1e-7);
  EXPECT_GE(r.stats.steps, static_cast<std::uint64_t>(std::numbers::pi / 2 / 0.05));
}

TEST(Bdf, NewtonFailureRetriesWithASmallerStep) {
  // y' = -y^3 / eps, y(0) = 1 (eps = 1e-4): a fast decay with a very nonlinear start. A large
  // first step (dt) makes Newton fail; the driver retries smaller and the run ends on
  // y(t) = 1 / sqrt(1 + 2 t / eps).
  const double eps = 1e-4;
  auto system = makeOdeSystem([eps](std::span<const double> y, double,
                                    std::span<double> f) { f[0] = -y[0] * y[0] * y[0] / eps; },
                              {1.0});
  IntegrateOptions o;
  o.method = "bdf";
  o.rtol = 1e-6;
  o.atol = 1e-10;
  o.dt = 1.0;
  const auto r = integrate(system, 0.0, 1.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.stats.convergenceFailures, 0u);
  EXPECT_GE(r.stats.rejected, r.stats.convergenceFailures);
  EXPECT_NEAR(system.state()[0], 1 / std::sqrt(1 + 2 / eps), 1e-4 / std::sqrt(1 + 2 / eps));
}

TEST(Bdf, AFixedStepWhoseNewtonFailsSaysToTakeASmallerDt) {
  // y' = y^2 from 1 at a fixed step of 2: no solution of the implicit equation near y_pred.
  auto blowUp = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = y[0] * y[0]; }, {1.0});
  IntegrateOptions options;
  options.method = "bdf";
  options.adaptive = false;
  options.dt = 2.0;
  options.maxStepSplits = 0;  // the step itself
  const auto r = integrate(blowUp, 0.0, 2.0, options);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message.find("a fixed step cannot shrink: try a smaller dt"), std::string::npos)
      << r.message;
  EXPECT_EQ(r.message.find("retried"), std::string::npos) << r.message;
}

TEST(Bdf, AFixedStepIteratesNewtonOnWhileItContracts) {
  // y' = -sinh(5 y) from 0.5 at a fixed step of 0.1, taken whole (no splits): from the explicit
  // prediction 0.5 - 0.1 sinh(2.5) = -0.1 Newton needs 18 iterations, past the 4 an adaptive
  // step allows before it shrinks. The result is backward Euler's root of
  // z = 0.5 - 0.1 sinh(5 z).
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = -std::sinh(5 * y[0]); },
      {0.5});
  IntegrateOptions options;
  options.method = "bdf";
  options.adaptive = false;
  options.dt = 0.1;
  options.maxStepSplits = 0;
  const auto r = integrate(system, 0.0, 0.1, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.stats.newtonIterations, 4u);
  const double z = system.state()[0];
  // To Newton's tolerance: 0.006 of the weight 1e-9 + 1e-6 |y| (the default rtol and atol).
  EXPECT_NEAR(z, 0.5 - 0.1 * std::sinh(5 * z), 1e-8);
}

TEST(Bdf, FixedStepsRunAtTheGivenStep) {
  // adaptive = false: steps of exactly dt (the order still chosen from the estimates).
  auto system = oscillator();
  IntegrateOptions o;
  o.method = "bdf";
  o.adaptive = false;
  o.dt = 0.01;
  const auto r = integrate(system, 0.0, 1.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.stats.steps, 100u);
  EXPECT_NEAR(system.state()[0], std::cos(1.0), 1e-3);
}

TEST(Bdf, SingularIterationMatrixIsNamed) {
  // y' = y at a fixed step h = 1: the first (order-1) step's I - c J = 1 - h is zero. A fixed
  // step cannot be retried, so the run stops there with the reason; the state is kept.
  auto system = test::withJacobian(
      makeOdeSystem([](std::span<const double> y, double, std::span<double> f) { f[0] = y[0]; },
                    {1.0}),
      [](std::span<const double>, double* J) { J[0] = 1; });
  IntegrateOptions o;
  o.method = "bdf";
  o.adaptive = false;
  o.dt = 1.0;
  const auto r = integrate(system, 0.0, 2.0, o);
  EXPECT_EQ(r.failure, IntegrateFailure::singularMatrix);
  for (const char* word : {"bdf", "singular", "t = 0"})
    EXPECT_NE(r.message.find(word), std::string::npos) << r.message;
  std::vector<double> y(1);
  system.getState(y);
  EXPECT_EQ(y[0], 1.0);
}

}  // namespace
}  // namespace phase
