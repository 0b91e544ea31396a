// Implicit and Rosenbrock methods: measured orders, error estimates, dense output, the stiff
// reference problems against problems.json, linear solvers and Newton's failure message.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <type_traits>

#include "phase/ode/implicit.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/linear_solver.hpp"
#include "phase/ode/rosenbrock.hpp"
#include "stiff_problems.hpp"
#include "support/reference.hpp"

namespace phase {
namespace {

// The Brusselator (HNW I), y(20) from problems.json: smooth and nonlinear, for orders.
auto brusselator() {
  return makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = 1 + y[0] * y[0] * y[1] - 4 * y[0];
        f[1] = 3 * y[0] - y[0] * y[0] * y[1];
      },
      {1.5, 3.0});
}

double brusselatorError(const std::string& method, double h) {
  static const std::vector<double> reference = test::referenceArray({"brusselator", "y_end"});
  auto system = brusselator();
  IntegrateOptions options;
  options.method = method;
  options.dt = h;
  options.adaptive = false;  // the Rosenbrock methods at a fixed step too
  EXPECT_TRUE(integrate(system, 0.0, 20.0, options).ok());
  return std::hypot(system.state()[0] - reference[0], system.state()[1] - reference[1]);
}

TEST(StiffMethods, MeasuredOrdersOnTheBrusselator) {
  for (const auto& [name, order, h] :
       std::vector<std::tuple<std::string, int, double>>{{"backward_euler", 1, 0.005},
                                                         {"implicit_midpoint", 2, 0.02},
                                                         {"crank_nicolson", 2, 0.02},
                                                         {"bdf2", 2, 0.01},
                                                         {"rosenbrock23", 2, 0.02},
                                                         {"rodas4", 4, 0.02}}) {
    const double p = std::log2(brusselatorError(name, h) / brusselatorError(name, h / 2));
    EXPECT_NEAR(p, order, 0.2) << name;
  }
}

double maxAbs(std::span<const double> v) {
  double m = 0;
  for (double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

TEST(StiffMethods, RosenbrockErrorEstimatesShrinkAsHToTheQPlusOne) {
  for (const std::string name : {"rosenbrock23", "rodas4"}) {
    auto stepper = makeRosenbrockStepper(name);
    auto system = brusselator();
    std::vector<double> x{1.5, 3.0}, xNew(2), error(2);
    std::vector<double> norms;
    for (double h : {0.02, 0.01}) {
      stepper->attempt(system, 0.0, x, h, xNew, error);
      norms.push_back(maxAbs(error));
    }
    EXPECT_NEAR(std::log2(norms[0] / norms[1]), stepper->errorOrder() + 1, 0.25) << name;
  }
}

TEST(StiffMethods, RosenbrockDenseOutputMatchesAShorterStep) {
  // interpolate(t + h/2) against a step of h/2: the difference is the interpolant's local
  // error, O(h^(p*+1)) for an interpolant of order p* (3 for both methods' own extensions,
  // which are as accurate as ode23s's and rodas.f's).
  for (const std::string name : {"rosenbrock23", "rodas4"}) {
    auto stepper = makeRosenbrockStepper(name);
    auto half = makeRosenbrockStepper(name);
    auto system = brusselator();
    std::vector<double> x{1.5, 3.0}, xNew(2), error(2), mid(2), end(2), midStep(2);
    std::vector<double> gaps;
    for (double h : {0.04, 0.02}) {
      stepper->attempt(system, 0.0, x, h, xNew, error);
      stepper->accept(system);
      stepper->interpolate(0.0, end);
      EXPECT_NEAR(maxAbs(std::vector<double>{end[0] - x[0], end[1] - x[1]}), 0, 1e-14) << name;
      stepper->interpolate(h, end);
      EXPECT_NEAR(maxAbs(std::vector<double>{end[0] - xNew[0], end[1] - xNew[1]}), 0, 1e-14)
          << name;
      stepper->interpolate(h / 2, mid);
      half->attempt(system, 0.0, x, h / 2, midStep, error);
      gaps.push_back(std::hypot(mid[0] - midStep[0], mid[1] - midStep[1]));
    }
    EXPECT_GT(std::log2(gaps[0] / gaps[1]), 2.7) << name;
  }
}

// The library's adaptive driver with per-component absolute tolerances, first step chosen
// automatically.
IntegrateOptions stiffOptions(const std::string& method, double rtol, std::vector<double> atol) {
  IntegrateOptions options;
  options.method = method;
  options.rtol = rtol;
  options.atolPerComponent = std::move(atol);
  return options;
}

TEST(StiffMethods, RobertsonToTenToTheElevenAgainstTheReference) {
  const std::vector<double> reference = test::referenceArray({"robertson", "y_end"});
  for (const std::string name : {"rosenbrock23", "rodas4"}) {
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      if (name == "rosenbrock23" && rtol < 1e-6) continue;  // order 2: too many steps
      test::Robertson system;
      // y1 ends near 2e-8 and y2 near 8e-14: their absolute tolerances sit below those scales
      // so that the relative error of every component is controlled.
      const std::vector<double> atol{rtol * 1e-10, rtol * 1e-16, rtol * 1e-4};
      const auto r = integrate(system, 0.0, 1e11, stiffOptions(name, rtol, atol));
      ASSERT_TRUE(r.ok()) << name << ": " << r.message;
      std::vector<double> y(3);
      system.getState(y);
      double worst = 0;  // largest relative error of the three components
      for (int i = 0; i < 3; ++i)
        worst = std::max(worst, std::abs(y[i] - reference[i]) / std::abs(reference[i]));
      // Global error grows past the local tolerance over 1e11 s of decay; 100 rtol bounds it.
      EXPECT_LT(worst, 100 * rtol) << name << " rtol " << rtol << " steps " << r.stats.steps;
      std::printf("Robertson %s rtol %g: %llu steps, worst relative error %.3g\n", name.c_str(),
                  rtol, static_cast<unsigned long long>(r.stats.steps), worst);
    }
  }
}

TEST(StiffMethods, HiresAgainstTheReference) {
  const std::vector<double> reference = test::referenceArray({"hires", "y_end"});
  for (const std::string name : {"rosenbrock23", "rodas4"}) {
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      if (name == "rosenbrock23" && rtol < 1e-6) continue;
      auto system = test::hires();
      const std::vector<double> atol(8, rtol * 1e-4);
      const auto r = integrate(system, 0.0, 321.8122, stiffOptions(name, rtol, atol));
      ASSERT_TRUE(r.ok()) << name << ": " << r.message;
      double worst = 0;
      for (int i = 0; i < 8; ++i) {
        worst = std::max(worst, std::abs(system.state()[static_cast<std::size_t>(i)] -
                                         reference[static_cast<std::size_t>(i)]) /
                                    std::abs(reference[static_cast<std::size_t>(i)]));
      }
      EXPECT_LT(worst, 100 * rtol) << name << " rtol " << rtol << " steps " << r.stats.steps;
      EXPECT_GT(r.stats.jacobians, 0u) << name;  // the driver reports the linear algebra
      EXPECT_GE(r.stats.factorizations, r.stats.steps) << name;
      std::printf("HIRES %s rtol %g: %llu steps, worst relative error %.3g\n", name.c_str(), rtol,
                  static_cast<unsigned long long>(r.stats.steps), worst);
    }
  }
}

// Worst relative error of `system`'s state against `reference`.
double worstRelativeError(const OdeSystem& system, std::span<const double> reference) {
  std::vector<double> y(system.dimension());
  system.getState(y);
  double worst = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    worst = std::max(worst, std::abs(y[i] - reference[i]) / std::abs(reference[i]));
  return worst;
}

TEST(StiffMethods, OregonatorAgainstTheReference) {
  const std::vector<double> reference = test::referenceArray({"orego", "y_end"});
  for (const std::string name : {"rosenbrock23", "rodas4"}) {
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      if (name == "rosenbrock23" && rtol < 1e-6) continue;
      auto system = test::orego();
      const std::vector<double> atol(3, rtol * 1e-2);
      const auto r = integrate(system, 0.0, 360.0, stiffOptions(name, rtol, atol));
      ASSERT_TRUE(r.ok()) << name << ": " << r.message;
      const double worst = worstRelativeError(system, reference);
      // Over its relaxation oscillations the global error exceeds the local tolerance, by far
      // for the second-order method (measured 140 and 340 rtol; rodas4 under 2 rtol).
      const double bound = name == "rodas4" ? 10 * rtol : 1000 * rtol;
      EXPECT_LT(worst, bound) << name << " rtol " << rtol << " steps " << r.stats.steps;
      std::printf("OREGO %s rtol %g: %llu steps, worst relative error %.3g\n", name.c_str(), rtol,
                  static_cast<unsigned long long>(r.stats.steps), worst);
    }
  }
}

TEST(StiffMethods, VanDerPolAgainstThePublishedValue) {
  for (const std::string name : {"rosenbrock23", "rodas4"}) {
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      if (name == "rosenbrock23" && rtol < 1e-6) continue;
      auto system = test::vanDerPol();
      const std::vector<double> atol(2, rtol);
      const auto r = integrate(system, 0.0, 2.0, stiffOptions(name, rtol, atol));
      ASSERT_TRUE(r.ok()) << name << ": " << r.message;
      const double worst = worstRelativeError(system, test::kVanDerPolAt2);
      EXPECT_LT(worst, 100 * rtol) << name << " rtol " << rtol << " steps " << r.stats.steps;
      std::printf("VDPOL %s rtol %g: %llu steps, worst relative error %.3g\n", name.c_str(), rtol,
                  static_cast<unsigned long long>(r.stats.steps), worst);
    }
  }
}

TEST(StiffMethods, BackwardEulerIsStableWhereRk4IsNot) {
  // y' = -1e4 (y - cos t): h = 0.01 is 100 times rk4's stability limit.
  auto make = [] {
    return makeOdeSystem([](std::span<const double> y, double t,
                            std::span<double> f) { f[0] = -1e4 * (y[0] - std::cos(t)); },
                         {0.0});
  };
  IntegrateOptions options;
  options.dt = 0.01;
  for (const std::string name : {"backward_euler", "bdf2", "rosenbrock23", "rodas4"}) {
    auto system = make();
    options.method = name;
    ASSERT_TRUE(integrate(system, 0.0, 2.0, options).ok()) << name;
    EXPECT_NEAR(system.state()[0], std::cos(2.0), 2e-4) << name;  // the slow manifold
  }
  auto system = make();
  options.method = "rk4";
  EXPECT_FALSE(integrate(system, 0.0, 2.0, options).ok());
}

TEST(StiffMethods, NewtonFailureSaysWhatWhereAndWhatToTry) {
  // y' = y^2, y(0) = 1: backward Euler's z = 1 + 0.6 z^2 has no real root.
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = y[0] * y[0]; }, {1.0});
  IntegrateOptions options;
  options.method = "backward_euler";
  options.dt = 0.6;
  options.maxStepSplits = 0;  // the step itself (fixed_step_split_test splits it)
  const auto result = integrate(system, 0.0, 0.9, options);
  EXPECT_EQ(result.status, IntegrateStatus::failed);
  for (const char* word : {"backward_euler", "Newton", "t = 0", "try a smaller step"})
    EXPECT_NE(result.message.find(word), std::string::npos) << result.message;
  EXPECT_EQ(system.state()[0], 1.0);  // the state from before the failed step

  ImplicitOptions oneIteration;
  oneIteration.maxNewtonIterations = 1;
  auto stepper = makeImplicitStepper("backward_euler", oneIteration);
  auto hard = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = -std::sinh(5 * y[0]); },
      {2.0});
  EXPECT_THROW(stepper->step(hard, 0.0, 1.0), NewtonFailure);
  EXPECT_EQ(hard.state()[0], 2.0);  // a StepFailure leaves the state as it was
  static_assert(std::is_base_of_v<StepFailure, NewtonFailure>, "part of Stepper::step's contract");
}

TEST(StiffMethods, SingularIterationMatrixEndsTheRunAndSaysSo) {
  // y' = lambda y with the step that makes the iteration matrix exactly zero: backward Euler
  // 1 - h lambda (h = 1, lambda = 1), rodas4 1/(gamma h) - lambda (gamma = 1/4, lambda = 4).
  // A fixed-step run stops with singularMatrix, the message naming the matrix and t;
  // the state is the one before the failed step.
  for (const auto& [name, lambda] :
       std::vector<std::pair<std::string, double>>{{"backward_euler", 1.0}, {"rodas4", 4.0}}) {
    auto system = makeOdeSystem(
        [lambda](std::span<const double> y, double, std::span<double> f) { f[0] = lambda * y[0]; },
        {1.0});
    IntegrateOptions options;
    options.method = name;
    options.dt = 1.0;
    options.adaptive = false;
    const auto r = integrate(system, 0.0, 2.0, options);
    EXPECT_EQ(r.failure, IntegrateFailure::singularMatrix) << name;
    for (const char* word : {"singular", "t = 0"})
      EXPECT_NE(r.message.find(word), std::string::npos) << name << ": " << r.message;
    EXPECT_EQ(system.state()[0], 1.0) << name;
  }
}

TEST(LinearSolvers, EveryKindSolvesASymmetricPositiveDefiniteSystem) {
  const int n = 300;  // a 1-D Laplacian plus the identity
  Eigen::SparseMatrix<double> A(n, n);
  for (int i = 0; i < n; ++i) {
    A.insert(i, i) = 3;
    if (i > 0) A.insert(i, i - 1) = -1;
    if (i + 1 < n) A.insert(i, i + 1) = -1;
  }
  A.makeCompressed();
  std::vector<double> b(n), x(n);
  for (int i = 0; i < n; ++i)
    b[static_cast<std::size_t>(i)] = std::sin(0.1 * i);
  const Eigen::VectorXd expected =
      Eigen::MatrixXd(A).lu().solve(Eigen::Map<Eigen::VectorXd>(b.data(), n));
  for (auto kind : {LinearSolverKind::denseLU, LinearSolverKind::sparseLU,
                    LinearSolverKind::conjugateGradientDiagonal,
                    LinearSolverKind::conjugateGradientIncompleteCholesky}) {
    LinearSolverOptions options;
    options.kind = kind;
    auto solver = makeLinearSolver(options, n);
    ASSERT_TRUE(solver->factorize(A)) << toString(kind);
    ASSERT_TRUE(solver->solve(b, x)) << toString(kind);
    EXPECT_LT((Eigen::Map<Eigen::VectorXd>(x.data(), n) - expected).cwiseAbs().maxCoeff(), 1e-8)
        << toString(kind);
  }
  // A singular matrix is reported, not solved.
  Eigen::SparseMatrix<double> singular(2, 2);
  singular.insert(0, 0) = 1;
  singular.insert(1, 0) = 1;
  singular.insert(0, 1) = 1;
  singular.insert(1, 1) = 1;
  singular.makeCompressed();
  LinearSolverOptions dense;
  dense.kind = LinearSolverKind::denseLU;
  EXPECT_FALSE(makeLinearSolver(dense, 2)->factorize(singular));
}

}  // namespace
}  // namespace phase
