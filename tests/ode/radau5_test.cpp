// radau5 (Radau IIA, order 5, after Hairer's RADAU5): measured order, error estimate, dense
// output, events, Jacobian reuse, Newton failure, Gustafsson's controller, and the stiff
// reference problems with analytic and difference Jacobians.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "phase/ode/controller.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/radau.hpp"
#include "stiff_runs.hpp"
#include "support/reference.hpp"

namespace phase {
namespace {

// y' = -2 t y^2, y(0) = 1: y = 1 / (1 + t^2). Smooth, nonlinear, non-autonomous.
auto rational() {
  return makeOdeSystem(
      [](std::span<const double> y, double t, std::span<double> f) { f[0] = -2 * t * y[0] * y[0]; },
      {1.0});
}
double rationalSolution(double t) {
  return 1 / (1 + t * t);
}

double fixedStepError(double h) {
  auto system = rational();
  IntegrateOptions options;
  options.method = "radau5";
  options.dt = h;
  options.adaptive = false;
  EXPECT_TRUE(integrate(system, 0.0, 3.0, options).ok());
  return std::abs(system.state()[0] - rationalSolution(3.0));
}

TEST(Radau5, MeasuredOrderFiveAtFixedSteps) {
  const double e1 = fixedStepError(0.1), e2 = fixedStepError(0.05), e3 = fixedStepError(0.025);
  std::printf("radau5 fixed steps: errors %.3g %.3g %.3g\n", e1, e2, e3);
  EXPECT_NEAR(std::log2(e2 / e3), 5, 0.3);
  EXPECT_NEAR(std::log2(e1 / e2), 5, 0.5);
}

TEST(Radau5, ErrorEstimateShrinksAsHToTheFourth) {
  auto stepper = makeRadauStepper();
  auto system = rational();
  std::vector<double> x{rationalSolution(0.5)}, xNew(1), error(1);
  std::vector<double> norms;
  for (double h : {0.04, 0.02}) {
    stepper->attempt(system, 0.5, x, h, xNew, error);
    norms.push_back(std::abs(error[0]));
    // The step itself is of order 5: its local error is far below the estimate.
    EXPECT_LT(std::abs(xNew[0] - rationalSolution(0.5 + h)), 0.1 * norms.back());
  }
  EXPECT_NEAR(std::log2(norms[0] / norms[1]), stepper->errorOrder() + 1, 0.3);
}

TEST(Radau5, DenseOutputIsTheCollocationPolynomial) {
  // Inside one step the collocation polynomial is of order 3 (stage order): its error at the
  // middle shrinks as h^4; at the step's end it is the step's result.
  auto stepper = makeRadauStepper();
  auto system = rational();
  std::vector<double> x{rationalSolution(0.5)}, xNew(1), error(1), mid(1), end(1);
  std::vector<double> gaps;
  for (double h : {0.1, 0.05}) {
    stepper->reset();
    stepper->attempt(system, 0.5, x, h, xNew, error);
    stepper->accept(system);
    stepper->interpolate(0.5 + h, end);
    EXPECT_NEAR(end[0], xNew[0], 1e-15);
    stepper->interpolate(0.5, end);
    EXPECT_NEAR(end[0], x[0], 1e-15);
    stepper->interpolate(0.5 + h / 2, mid);
    gaps.push_back(std::abs(mid[0] - rationalSolution(0.5 + h / 2)));
  }
  EXPECT_GT(std::log2(gaps[0] / gaps[1]), 3.7);
}

TEST(Radau5, OutputTimesAndEventsFollowTheClosedForm) {
  auto system = rational();
  IntegrateOptions options;
  options.method = "radau5";
  options.rtol = 1e-8;
  options.atol = 1e-10;
  for (int i = 1; i <= 30; ++i)
    options.outputTimes.push_back(0.1 * i);
  Event e;  // y falls through 0.5 at t = 1
  e.g = [](double, std::span<const double> y) { return y[0] - 0.5; };
  e.direction = EventDirection::falling;
  options.events.push_back(e);
  std::vector<double> times, values;
  options.observer = [&](double t, std::span<const double> y) {
    times.push_back(t);
    values.push_back(y[0]);
  };
  const auto r = integrate(system, 0.0, 3.0, options);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(times.size(), 30u);
  double worst = 0;
  for (std::size_t i = 0; i < times.size(); ++i)
    worst = std::max(worst, std::abs(values[i] - rationalSolution(times[i])));
  EXPECT_LT(worst, 1e-7);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, 1.0, 1e-7);
  // The output times come from the dense output: they do not shorten a step.
  auto plain = rational();
  IntegrateOptions noOutput = options;
  noOutput.outputTimes.clear();
  noOutput.observer = nullptr;
  noOutput.events.clear();
  EXPECT_EQ(integrate(plain, 0.0, 3.0, noOutput).stats.steps, r.stats.steps);
}

TEST(Radau5, KeepsItsJacobianOverManySteps) {
  for (const std::string problem : {"robertson", "hires", "vdpol"}) {
    const auto run = test::runStiffProblem(problem, "radau5", 1e-6, true);
    ASSERT_TRUE(run.result.ok()) << run.result.message;
    const auto& s = run.result.stats;
    std::printf("radau5 %s 1e-6: %llu steps, %llu Jacobians, %llu LUs, %llu Newton, %llu fail\n",
                problem.c_str(), static_cast<unsigned long long>(s.steps),
                static_cast<unsigned long long>(s.jacobians),
                static_cast<unsigned long long>(s.factorizations),
                static_cast<unsigned long long>(s.newtonIterations),
                static_cast<unsigned long long>(s.convergenceFailures));
    EXPECT_LT(2 * s.jacobians, s.steps) << problem;
    EXPECT_GE(s.newtonIterations, s.steps) << problem;
  }
}

TEST(Radau5, AFixedStepWhoseNewtonFailsSaysToTakeASmallerDt) {
  // y' = y^2 from 1 at a fixed step of 2: no collocation solution, and no retry either.
  auto blowUp = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = y[0] * y[0]; }, {1.0});
  IntegrateOptions options;
  options.method = "radau5";
  options.adaptive = false;
  options.dt = 2.0;
  options.maxStepSplits = 0;  // the step itself (halves fail too: fixed_step_split_test)
  const auto r = integrate(blowUp, 0.0, 2.0, options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.failure, IntegrateFailure::newtonFailed);
  EXPECT_NE(r.message.find("at t = 0 (step h = 2)"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("a fixed step cannot shrink: try a smaller dt"), std::string::npos)
      << r.message;
  EXPECT_EQ(r.message.find("retried"), std::string::npos) << r.message;
}

TEST(Radau5, NewtonFailureFailsTheAttemptAndTheDriverRetries) {
  // y' = y^2, y(0) = 1 blows up at t = 1: a step of 2 has no collocation solution.
  auto blowUp = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = y[0] * y[0]; }, {1.0});
  auto stepper = makeRadauStepper();
  std::vector<double> x{1.0}, xNew(1), error(1);
  EXPECT_THROW(stepper->attempt(blowUp, 0.0, x, 2.0, xNew, error), NewtonFailure);
  // With one Newton iteration allowed most attempts fail; the run still gets there.
  auto system = rational();
  IntegrateOptions options;
  options.rtol = 1e-6;
  RadauOptions one;
  one.maxNewtonIterations = 2;
  auto strict = makeRadauStepper("radau5", one);
  const auto r = integrate(system, *strict, 0.0, 3.0, options);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.stats.convergenceFailures, 0u);
  EXPECT_NEAR(system.state()[0], rationalSolution(3.0), 1e-5);
}

TEST(Radau5, GustafssonControllerPredictsFromTheLastTwoSteps) {
  const ControllerLimits limits{0.9, 0.2, 8};
  auto c = makeController(ControllerKind::gustafsson, limits);
  // No history: the elementary factor 0.9 * 0.5^(-1/4) = 1.07 lies in [1, 1.2]: h is kept.
  EXPECT_EQ(c->accepted(0.5, 3), 1.0);
  // A small error: elementary 0.9 * 0.01^(-1/4), the prediction larger still.
  const double grow = c->accepted(0.01, 3);
  EXPECT_NEAR(grow, 0.9 * std::pow(0.01, -0.25), 1e-12);
  // The error jumps to 0.9: the prediction (h_n / h_n-1) (err_n-1 / err_n)^(1/4) err_n^(-1/4)
  // shrinks the step although it was accepted.
  const double predicted = 0.9 * grow * std::pow(0.01 / 0.9, 0.25) * std::pow(0.9, -0.25);
  EXPECT_LT(predicted, 0.9 * std::pow(0.9, -0.25));
  EXPECT_NEAR(c->accepted(0.9, 3), predicted, 1e-12);
}

TEST(Radau5, StiffReferenceProblemsWithAnalyticAndDifferenceJacobians) {
  test::expectReferenceProblemsWithBothJacobians("radau5");
}

TEST(Radau5, SparseLUGivesTheDenseRun) {
  // HIRES with both matrices factorised by sparse LU (the complex one included) takes the
  // steps of the dense run and reaches its error.
  const std::vector<double> reference = test::referenceArray({"hires", "y_end"});
  std::vector<IntegrateResult> runs;
  std::vector<double> errors;
  for (const char* kind : {"dense_lu", "sparse_lu"}) {
    auto system = test::hiresWithJacobian();
    auto stepper = makeStepper("radau5", MethodOptions{}.set("linear_solver", kind));
    IntegrateOptions options;
    options.rtol = 1e-6;
    options.atolPerComponent.assign(8, 1e-10);
    runs.push_back(integrate(system, *stepper, 0.0, 321.8122, options));
    ASSERT_TRUE(runs.back().ok()) << kind << ": " << runs.back().message;
    std::vector<double> y(8);
    system.getState(y);
    double worst = 0;
    for (std::size_t i = 0; i < 8; ++i)
      worst = std::max(worst, std::abs(y[i] - reference[i]) / reference[i]);
    errors.push_back(worst);
  }
  EXPECT_NEAR(static_cast<double>(runs[1].stats.steps), static_cast<double>(runs[0].stats.steps),
              0.02 * static_cast<double>(runs[0].stats.steps));
  EXPECT_LT(errors[1], 2 * errors[0] + 1e-12);
  EXPECT_LT(errors[1], 100 * 1e-6);
}

// The table of docs/stiff.md (run with --gtest_also_run_disabled_tests; wall times depend on
// the machine). Analytic Jacobians.
TEST(Radau5, DISABLED_PrintsTheDocsTable) {
  for (const auto& problem : test::stiffProblemNames())
    for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10})
      for (const std::string method : {"radau5", "rodas5p", "rodas4"})
        test::printStiffRun(problem, method, rtol,
                            test::runStiffProblem(problem, method, rtol, true));
}

}  // namespace
}  // namespace phase
