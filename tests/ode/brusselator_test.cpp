// The 2-D Brusselator (tests/support/brusselator.hpp), N = 32 (2,048 equations), through the
// stiff methods with the analytic Jacobian and with coloured differences (pattern only), against
// tests/data/brusselator32.txt (SciPy's Radau at 1e-12, scripts/brusselator_reference.py).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/method_options.hpp"
#include "support/brusselator.hpp"

namespace phase {
namespace {

struct Reference {
  int N = 0;
  double tEnd = 0;
  std::vector<double> X;
};

const Reference& reference32() {
  static const Reference ref = [] {
    Reference r;
    std::ifstream in(std::string(PHASE_REFERENCE_DIR) + "/brusselator32.txt");
    std::string line;
    std::vector<double> numbers;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      numbers.push_back(std::stod(line));
    }
    if (numbers.size() >= 2) {
      r.N = static_cast<int>(numbers[0]);
      r.tEnd = numbers[1];
      r.X.assign(numbers.begin() + 2, numbers.end());
    }
    return r;
  }();
  return ref;
}

struct BrusselatorRun {
  IntegrateResult result;
  double error = 0;  ///< max |X - X_ref| (the components are of order 1)
  double seconds = 0;
};

BrusselatorRun run(const std::string& method, bool analytic, double rtol,
                   MethodOptions options = {}) {
  const Reference& ref = reference32();
  test::Brusselator2D system(ref.N, analytic);
  options.set("jacobian", analytic ? "analytic" : "coloured_differences");
  std::string label;
  for (const auto& [name, value] : options.values)
    label += (label.empty() ? "" : ",") + name + "=" + value;
  auto stepper = makeStepper(method, options);
  IntegrateOptions o;
  o.rtol = o.atol = rtol;
  o.maxSteps = 100'000;
  BrusselatorRun r;
  const auto start = std::chrono::steady_clock::now();
  r.result = integrate(system, *stepper, 0.0, ref.tEnd, o);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<double> X(system.dimension());
  system.getState(X);
  for (std::size_t i = 0; i < X.size(); ++i)
    r.error = std::max(r.error, std::abs(X[i] - ref.X[i]));
  std::printf(
      "%-8s %s rtol %.0e: steps %llu, f %llu, J %llu, LU %llu, Newton %llu, lin it %llu, "
      "error %.2e, %.3f s\n",
      method.c_str(), label.c_str(), rtol, static_cast<unsigned long long>(r.result.stats.steps),
      static_cast<unsigned long long>(r.result.stats.evaluations),
      static_cast<unsigned long long>(r.result.stats.jacobians),
      static_cast<unsigned long long>(r.result.stats.factorizations),
      static_cast<unsigned long long>(r.result.stats.newtonIterations),
      static_cast<unsigned long long>(r.result.stats.linearIterations), r.error, r.seconds);
  return r;
}

TEST(Brusselator2D, ReferenceIsReadable) {
  const Reference& ref = reference32();
  ASSERT_EQ(ref.N, 32);
  ASSERT_EQ(ref.X.size(), 2u * 32 * 32);
  EXPECT_GT(ref.tEnd, 0);
}

TEST(Brusselator2D, AnalyticJacobianMatchesColouredDifferences) {
  test::Brusselator2D analytic(8, true), pattern(8, false);
  std::vector<double> X(analytic.dimension()), f(X.size());
  analytic.getState(X);
  for (std::size_t i = 0; i < X.size(); ++i)
    X[i] += 0.1 * std::sin(static_cast<double>(i));  // off the grid-aligned start
  analytic.evaluateDerivatives(X, 0.0, f);
  JacobianEvaluator exact(JacobianSource::analytic),
      differences(JacobianSource::colouredDifferences);
  const Eigen::SparseMatrix<double> Ja = exact.evaluate(analytic, X, 0.0, f);
  const Eigen::SparseMatrix<double> Jd = differences.evaluate(pattern, X, 0.0, f);
  EXPECT_LT((Eigen::MatrixXd(Ja) - Eigen::MatrixXd(Jd)).cwiseAbs().maxCoeff(), 1e-5);
  // 6 non-zeros per row: a colouring needs at least 6 colours, and far fewer than 128 columns.
  EXPECT_GE(differences.colours(), 6u);
  EXPECT_LE(differences.colours(), 12u);
  EXPECT_EQ(differences.evaluations(), differences.colours());
}

struct Case {
  const char* method;
  double rtol;
  double factor;  // error bound: factor * rtol
};

class BrusselatorMethods : public testing::TestWithParam<Case> {};

TEST_P(BrusselatorMethods, ReachesTheReferenceWithAnalyticJacobianAndDifferences) {
  const Case c = GetParam();
#ifdef PHASE_SANITIZED
  // Under the sanitizers (about ten times slower) bdf and rodas5p keep the Brusselator's sparse
  // path covered; radau5's 60 real and complex sparse LUs and rodas4 are left to Release.
  if (std::string(c.method) == "radau5" || std::string(c.method) == "rodas4") {
    GTEST_SKIP() << "slow under the sanitizers";
  }
#endif
  const BrusselatorRun exact = run(c.method, true, c.rtol);
  const BrusselatorRun differenced = run(c.method, false, c.rtol);
  ASSERT_TRUE(exact.result.ok()) << exact.result.message;
  ASSERT_TRUE(differenced.result.ok()) << differenced.result.message;
  EXPECT_LT(exact.error, c.factor * c.rtol);
  EXPECT_LT(differenced.error, c.factor * c.rtol);
  EXPECT_GT(exact.result.stats.jacobians, 0u);
  EXPECT_LE(differenced.result.stats.steps, exact.result.stats.steps * 13 / 10 + 2);
  // Coloured differences: at most 12 evaluations of f per Jacobian (2,048 without colouring).
  const auto& s = differenced.result.stats;
  const auto& a = exact.result.stats;
  EXPECT_LE(s.evaluations, a.evaluations * s.steps / std::max<std::uint64_t>(a.steps, 1) * 13 / 10 +
                               12 * s.jacobians + 20);
  EXPECT_GE(s.evaluations, 6 * s.jacobians);
}

INSTANTIATE_TEST_SUITE_P(Methods, BrusselatorMethods,
                         testing::Values(Case{"bdf", 1e-6, 300}, Case{"radau5", 1e-5, 100},
                                         Case{"rodas4", 1e-5, 100}, Case{"rodas5p", 1e-5, 100}),
                         [](const auto& info) { return std::string(info.param.method); });

// Matrix-free Newton-Krylov: bdf with GMRES, with the Brusselator's block-diagonal
// preconditioner and without one. No Jacobian is evaluated; GMRES's iterations are counted.
TEST(Brusselator2D, BdfWithGmresReachesTheReference) {
  const double rtol = 1e-6;
  const BrusselatorRun direct = run("bdf", true, rtol);
  for (const char* preconditioner : {"system", "none"}) {
    const BrusselatorRun r =
        run("bdf", false, rtol,
            MethodOptions{}.set("linear_solver", "gmres").set("preconditioner", preconditioner));
    ASSERT_TRUE(r.result.ok()) << preconditioner << ": " << r.result.message;
    EXPECT_LT(r.error, 300 * rtol) << preconditioner;
    EXPECT_EQ(r.result.stats.jacobians, 0u) << preconditioner;
    EXPECT_GT(r.result.stats.linearIterations, r.result.stats.newtonIterations) << preconditioner;
    EXPECT_LE(r.result.stats.steps, direct.result.stats.steps * 13 / 10 + 2) << preconditioner;
    // One f per GMRES iteration (and per restart), beside Newton's own.
    EXPECT_GE(r.result.stats.evaluations, r.result.stats.linearIterations) << preconditioner;
  }
}

// The block-diagonal preconditioner barely changes GMRES on this problem (the reaction is not
// stiff: its blocks are nearly a multiple of I); a symmetric block Gauss-Seidel sweep, which also
// takes in the diffusion between cells, cuts the iterations. With HNW II's alpha = 0.1 (stiffer
// diffusion; no stored reference: the two runs are compared with each other).
TEST(Brusselator2D, GaussSeidelPreconditionerCutsGmresIterations) {
  const double rtol = 1e-6;
  std::uint64_t iterations[2] = {0, 0};
  std::vector<double> X[2];
  int k = 0;
  for (const auto kind : {test::BrusselatorPreconditioner::blockDiagonal,
                          test::BrusselatorPreconditioner::symmetricGaussSeidel}) {
    test::Brusselator2D system(32, false, 0.1, kind);
    auto stepper = makeStepper("bdf", MethodOptions{}.set("linear_solver", "gmres"));
    IntegrateOptions o;
    o.rtol = o.atol = rtol;
    const auto result = integrate(system, *stepper, 0.0, 1.5, o);
    ASSERT_TRUE(result.ok()) << result.message;
    X[k].resize(system.dimension());
    system.getState(X[k]);
    iterations[k] = result.stats.linearIterations;
    std::printf("alpha 0.1, preconditioner %d: steps %llu, Newton %llu, GMRES iterations %llu\n", k,
                static_cast<unsigned long long>(result.stats.steps),
                static_cast<unsigned long long>(result.stats.newtonIterations),
                static_cast<unsigned long long>(result.stats.linearIterations));
    ++k;
  }
  double difference = 0;
  for (std::size_t i = 0; i < X[0].size(); ++i)
    difference = std::max(difference, std::abs(X[0][i] - X[1][i]));
  EXPECT_LT(difference, 300 * rtol);
  EXPECT_LT(iterations[1], iterations[0] * 8 / 10);
}

TEST(Brusselator2D, GmresIsRefusedByMethodsWithoutMatrixFreeNewton) {
  for (const char* method : {"radau5", "rodas5p", "rodas4"}) {
    EXPECT_THROW((void)makeStepper(method, MethodOptions{}.set("linear_solver", "gmres")),
                 std::invalid_argument)
        << method;
  }
}

// The second method of the reference: phase's radau5 at 1e-12 agrees with SciPy's Radau (slow:
// run with --gtest_also_run_disabled_tests).
TEST(Brusselator2D, DISABLED_Radau5AtTightToleranceAgreesWithTheReference) {
  const BrusselatorRun r = run("radau5", true, 1e-12);
  ASSERT_TRUE(r.result.ok()) << r.result.message;
  EXPECT_LT(r.error, 1e-9);
}

}  // namespace
}  // namespace phase
