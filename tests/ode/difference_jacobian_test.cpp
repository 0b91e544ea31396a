// Finite-difference Jacobians scaled by the error weights: a differenced Jacobian of tiny
// components against the analytic one, and every adaptive method that uses a Jacobian on the
// stiff reference problems with differences against the same method with the analytic one.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "phase/ode/integrate.hpp"
#include "phase/ode/jacobian.hpp"
#include "stiff_problems.hpp"
#include "support/methods.hpp"
#include "support/reference.hpp"

namespace phase {
namespace {

// f = (-k y0^2 + y1, y0 - y1), k = 3e7, at y0 = 1e-13, y1 = 2e-13: Robertson's y2 in
// miniature. df0/dy0 = -2 k y0 = -6e-6 beside df0/dy1 = 1. Its second derivative -2 k makes a
// forward difference with increment s wrong by k s in that entry.
constexpr double kK = 3e7;
auto tinyComponents() {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = -kK * y[0] * y[0] + y[1];
        f[1] = y[0] - y[1];
      },
      {1e-13, 2e-13});
}

// Largest |J - analytic| relative to the largest |entry| of its row in the analytic matrix.
double rowRelativeError(const Eigen::MatrixXd& J, const Eigen::MatrixXd& analytic) {
  double worst = 0;
  for (Eigen::Index r = 0; r < J.rows(); ++r) {
    const double scale = analytic.row(r).cwiseAbs().maxCoeff();
    worst = std::max(worst, (J.row(r) - analytic.row(r)).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

TEST(DifferenceJacobian, TinyComponentsMatchTheAnalyticJacobianWithErrorWeights) {
  auto system = tinyComponents();
  const std::vector<double> y{1e-13, 2e-13};
  std::vector<double> f(2);
  system.evaluateDerivatives(y, 0.0, f);
  Eigen::MatrixXd analytic(2, 2);
  analytic << -2 * kK * y[0], 1, 1, -1;

  // The increment of earlier versions, sqrt(eps) max(|y_j|, 1) = 1.5e-8, is 1.5e5 times y0:
  // df0/dy0 comes out as -k (2 y0 + 1.5e-8) = -0.45 instead of -6e-6, an error of 0.45 of
  // the row's largest entry.
  const double old = std::sqrt(std::numeric_limits<double>::epsilon());
  std::vector<double> yp{y[0] + old, y[1]}, fp(2);
  system.evaluateDerivatives(yp, 0.0, fp);
  const double oldEntry = (fp[0] - f[0]) / (yp[0] - y[0]);
  EXPECT_GT(std::abs(oldEntry - analytic(0, 0)), 0.4);

  // Weights of rtol 1e-8 and atol 1e-24 (Robertson's y2 at rtol 1e-8): the increment of y0
  // is sqrt(eps) y0 = 1.5e-21, the truncation error k 1.5e-21 ~ 5e-14; rounding in f0
  // (~2e-13 eps / 1.5e-21) leaves ~3e-8 of the row's scale. Measured: 1.6e-8.
  JacobianEvaluator evaluator(JacobianSource::denseDifferences);
  const std::vector<double> weights{1e-8 * y[0] + 1e-24, 1e-8 * y[1] + 1e-24};
  evaluator.setScale(weights, 1.0);
  const Eigen::MatrixXd J(evaluator.evaluate(system, y, 0.0, f));
  EXPECT_LT(rowRelativeError(J, analytic), 1e-6) << J;
  EXPECT_NEAR(J(0, 0), analytic(0, 0), 1e-2 * std::abs(analytic(0, 0)));
  EXPECT_EQ(evaluator.evaluations(), 2u);

  // Without weights the evaluator falls back to that old increment, and fails as computed.
  evaluator.clearScale();
  const Eigen::MatrixXd unscaled(evaluator.evaluate(system, y, 0.0, f));
  EXPECT_NEAR(unscaled(0, 0), oldEntry, 1e-6 * std::abs(oldEntry));
  EXPECT_GT(rowRelativeError(unscaled, analytic), 0.4);
}

// f_i = k_i y_i^2 with a diagonal pattern: all columns share one evaluation of f, and each
// keeps an increment of its own scale (1e-13, 1e3 and a zero component).
class Diagonal final : public OdeSystem, public JacobianProvider {
 public:
  static constexpr double k[3] = {3e7, 2.0, 5.0};
  std::size_t dimension() const override { return 3; }
  void getState(std::span<double>) const override {}
  void setState(std::span<const double>) override {}
  void evaluateDerivatives(std::span<const double> y, double, std::span<double> f) const override {
    for (std::size_t i = 0; i < 3; ++i)
      f[i] = k[i] * y[i] * y[i];
  }
  Eigen::SparseMatrix<double> jacobianPattern() const override {
    Eigen::SparseMatrix<double> p(3, 3);
    p.setIdentity();
    return p;
  }
  bool hasJacobian() const override { return false; }
};

TEST(DefiniteJacobian, NeedsAMechanicalSystem) {
  // Robertson is no MechanicalSystem: the definite form of its Jacobian does not exist.
  auto system = test::robertsonWithoutJacobian();
  JacobianEvaluator evaluator(JacobianSource::definite);
  std::vector<double> X(system.dimension()), f(system.dimension());
  system.getState(X);
  system.evaluateDerivatives(X, 0.0, f);
  try {
    (void)evaluator.evaluate(system, X, 0.0, f);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a mechanical system"), std::string::npos) << e.what();
  }
}

TEST(DifferenceJacobian, ColouredColumnsKeepTheirOwnIncrements) {
  const Diagonal system;
  const std::vector<double> y{1e-13, 1e3, 0};
  std::vector<double> f(3);
  system.evaluateDerivatives(y, 0.0, f);
  JacobianEvaluator evaluator(JacobianSource::colouredDifferences);
  const std::vector<double> weights{1e-8 * y[0] + 1e-24, 1e-8 * y[1] + 1e-6, 1e-6};
  evaluator.setScale(weights, 0.1);
  const Eigen::MatrixXd J(evaluator.evaluate(system, y, 0.0, f));
  EXPECT_EQ(evaluator.colours(), 1u);
  EXPECT_EQ(evaluator.evaluations(), 1u);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(J(i, i), 2 * Diagonal::k[i] * y[static_cast<std::size_t>(i)],
                1e-6 * 2 * Diagonal::k[i] * y[static_cast<std::size_t>(i)])
        << i;
  // At zero, df/dy = 0 and the difference is k sigma: sigma is at most a hundredth of the
  // weight.
  EXPECT_GE(J(2, 2), 0.0);
  EXPECT_LE(J(2, 2), Diagonal::k[2] * 1e-8);
}

// ---- Every adaptive method that uses a Jacobian: differences against analytic. ----

struct Run {
  std::uint64_t steps = 0, evaluations = 0;
  double seconds = 0, error = 0;
};

template <class System>
Run solve(System system, const std::string& method, const char* jacobian, double t1, double rtol,
          std::vector<double> atol, std::span<const double> reference) {
  auto stepper = makeStepper(method, MethodOptions{}.set("jacobian", jacobian));
  IntegrateOptions options;
  options.rtol = rtol;
  options.atolPerComponent = std::move(atol);
  options.maxSteps = 200'000;  // the old increments took millions on Robertson
  const auto start = std::chrono::steady_clock::now();
  const auto r = integrate(system, *stepper, 0.0, t1, options);
  Run run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(r.ok()) << method << " " << jacobian << ": " << r.message;
  run.steps = r.stats.steps;
  run.evaluations = r.stats.evaluations;
  std::vector<double> y(system.dimension());
  system.getState(y);
  for (std::size_t i = 0; i < y.size(); ++i)
    run.error = std::max(run.error, std::abs(y[i] - reference[i]) / std::abs(reference[i]));
  return run;
}

// Differences take at most 1.3 times the analytic run's steps and reach an error within
// errorFactor (3 unless said) times of it.
void compare(const char* problem, const std::string& method, double rtol, const Run& differences,
             const Run& analytic, double errorFactor = 3) {
  std::printf(
      "%-10s %-12s rtol %-6g  differences: %7llu steps %8llu f %9.3g s error %.2g  |  "
      "analytic: %7llu steps %8llu f %9.3g s error %.2g\n",
      problem, method.c_str(), rtol, static_cast<unsigned long long>(differences.steps),
      static_cast<unsigned long long>(differences.evaluations), differences.seconds,
      differences.error, static_cast<unsigned long long>(analytic.steps),
      static_cast<unsigned long long>(analytic.evaluations), analytic.seconds, analytic.error);
  EXPECT_LE(static_cast<double>(differences.steps), 1.3 * static_cast<double>(analytic.steps))
      << problem << " " << method << " rtol " << rtol;
  EXPECT_LE(differences.error, errorFactor * analytic.error)
      << problem << " " << method << " rtol " << rtol;
}

std::vector<std::string> adaptiveMethodsWithAJacobian() {
  return test::stepperNamesWhere([](const StepperInfo& info) {
    if (!info.adaptive) return false;
    for (const auto& option : info.options)
      if (option.name == "jacobian") return true;
    return false;
  });
}

class DifferenceJacobianPerMethod : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Registry, DifferenceJacobianPerMethod,
                         testing::ValuesIn(adaptiveMethodsWithAJacobian()), test::MethodName());

// Tolerances each method is run at: its order decides how tight a run stays fast.
std::vector<double> tolerances(const std::string& method) {
  if (stepperInfo(method).order >= 3) return {1e-4, 1e-8};
  return {1e-4, 1e-6};
}

TEST_P(DifferenceJacobianPerMethod, Robertson) {
  const std::string& method = GetParam();
  const std::vector<double> reference = test::referenceArray({"robertson", "y_end"});
  for (double rtol : tolerances(method)) {
    const std::vector<double> atol{rtol * 1e-10, rtol * 1e-16, rtol * 1e-4};
    compare("Robertson", method, rtol,
            solve(test::robertsonWithoutJacobian(), method, "dense_differences", 1e11, rtol, atol,
                  reference),
            solve(test::Robertson(), method, "analytic", 1e11, rtol, atol, reference));
  }
}

TEST_P(DifferenceJacobianPerMethod, Hires) {
  const std::string& method = GetParam();
  const std::vector<double> reference = test::referenceArray({"hires", "y_end"});
  for (double rtol : tolerances(method)) {
    const std::vector<double> atol(8, rtol * 1e-4);
    // Below rtol 1e-7 the same steps reach 5 to 8 times the analytic error (rodas4, measured:
    // 5.6e-10 against 8.5e-11 at 1e-8, 5.6e-11 against 7.5e-12 at 1e-9): the increments
    // sqrt(eps) |y_j| leave J wrong by ~1e-8 relative, which a Rosenbrock method carries into
    // its solution. Hairer's larger sqrt(eps max(1e-5, |y_j|)) gains a factor 3 here but
    // takes Robertson from 1,690 steps to over 200,000 at 1e-8 (y2 ~ 1e-13 needs an increment
    // of its own size).
    compare("HIRES", method, rtol,
            solve(test::hires(), method, "dense_differences", 321.8122, rtol, atol, reference),
            solve(test::hiresWithJacobian(), method, "analytic", 321.8122, rtol, atol, reference),
            rtol < 1e-7 ? 10 : 3);
  }
}

TEST_P(DifferenceJacobianPerMethod, Oregonator) {
  const std::string& method = GetParam();
  const std::vector<double> reference = test::referenceArray({"orego", "y_end"});
  for (double rtol : tolerances(method)) {
    const std::vector<double> atol(3, rtol * 1e-2);
    compare("OREGO", method, rtol,
            solve(test::orego(), method, "dense_differences", 360.0, rtol, atol, reference),
            solve(test::oregoWithJacobian(), method, "analytic", 360.0, rtol, atol, reference));
  }
}

TEST_P(DifferenceJacobianPerMethod, VanDerPol) {
  const std::string& method = GetParam();
  for (double rtol : tolerances(method)) {
    const std::vector<double> atol(2, rtol);
    compare(
        "VDPOL", method, rtol,
        solve(test::vanDerPol(), method, "dense_differences", 2.0, rtol, atol, test::kVanDerPolAt2),
        solve(test::vanDerPolWithJacobian(), method, "analytic", 2.0, rtol, atol,
              test::kVanDerPolAt2));
  }
}

// ---- Every fixed-step method that uses a Jacobian (Newton): the same steps by construction,
// so the difference Jacobian must give the same accuracy. ----

std::vector<std::string> fixedStepMethodsWithAJacobian() {
  return test::stepperNamesWhere([](const StepperInfo& info) {
    if (info.adaptive || !info.needs.empty()) return false;
    for (const auto& option : info.options)
      if (option.name == "jacobian") return true;
    return false;
  });
}

class DifferenceJacobianPerFixedStepMethod : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Registry, DifferenceJacobianPerFixedStepMethod,
                         testing::ValuesIn(fixedStepMethodsWithAJacobian()), test::MethodName());

template <class System>
Run solveFixed(System system, const std::string& method, const char* jacobian, double t1, double dt,
               std::span<const double> reference) {
  auto stepper = makeStepper(method, MethodOptions{}.set("jacobian", jacobian));
  IntegrateOptions options;
  options.dt = dt;
  const auto r = integrate(system, *stepper, 0.0, t1, options);
  EXPECT_TRUE(r.ok()) << method << " " << jacobian << ": " << r.message;
  Run run;
  run.steps = r.stats.steps;
  run.evaluations = r.stats.evaluations;
  std::vector<double> y(system.dimension());
  system.getState(y);
  for (std::size_t i = 0; i < y.size(); ++i)
    run.error = std::max(run.error, std::abs(y[i] - reference[i]) / std::abs(reference[i]));
  return run;
}

TEST_P(DifferenceJacobianPerFixedStepMethod, RobertsonAndHires) {
  const std::string& method = GetParam();
  // Robertson to t = 40 against rodas4 with the analytic Jacobian at rtol 1e-11, which agrees
  // with the published y(40) = (0.7158270687, 9.185534764e-6, 0.2841637457) (Hairer &
  // Wanner II, section IV.10) to 1e-9.
  test::Robertson exact;
  IntegrateOptions tight;
  tight.method = "rodas4";
  tight.rtol = 1e-11;
  tight.atolPerComponent = {1e-20, 1e-26, 1e-14};
  ASSERT_TRUE(integrate(exact, 0.0, 40.0, tight).ok());
  std::vector<double> at40(3);
  exact.getState(at40);
  EXPECT_NEAR(at40[0], 0.7158270687, 1e-9);
  EXPECT_NEAR(at40[1], 9.185534764e-6, 1e-15);
  compare(
      "Robertson", method, 0,
      solveFixed(test::robertsonWithoutJacobian(), method, "dense_differences", 40.0, 0.01, at40),
      solveFixed(test::Robertson(), method, "analytic", 40.0, 0.01, at40));
  const std::vector<double> reference = test::referenceArray({"hires", "y_end"});
  compare("HIRES", method, 0,
          solveFixed(test::hires(), method, "dense_differences", 321.8122, 0.05, reference),
          solveFixed(test::hiresWithJacobian(), method, "analytic", 321.8122, 0.05, reference));
}

}  // namespace
}  // namespace phase
