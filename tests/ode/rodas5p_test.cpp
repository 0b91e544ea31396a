// rodas5p (Steinebach 2023): its coefficients satisfy the Rosenbrock order conditions (order 5,
// embedded order 4), measured orders, dense output, events, and the stiff reference problems.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/rosenbrock.hpp"
#include "stiff_runs.hpp"
#include "support/reference.hpp"

namespace phase {
namespace {

/// A Rosenbrock method in its original variables (HNW II, (VI.7.4)): k_i with stage
/// arguments x + sum alpha_ij k_j and the matrix Gamma = (gamma_ij), lower triangular with
/// gamma on the diagonal. From the transformed tableau: Gamma^-1 = I/gamma - C,
/// alpha = a Gamma, b = m Gamma (m the transformed weights).
struct Original {
  Eigen::MatrixXd alpha, gamma;
  Eigen::VectorXd b, bEmbedded;
};

Original original(const RodasTableau& t) {
  const int s = t.stages;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(s, s), gammaInverse = Eigen::MatrixXd::Zero(s, s);
  for (int i = 0; i < s; ++i) {
    gammaInverse(i, i) = 1 / t.gamma;
    for (int j = 0; j < i; ++j) {
      a(i, j) = t.a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      gammaInverse(i, j) = -t.c[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
  }
  // Stiffly accurate: the solution is the last stage's argument plus u_s, the embedded one
  // that argument alone.
  Eigen::VectorXd m = a.row(s - 1).transpose(), mEmbedded = m;
  m(s - 1) = 1;
  Original o;
  o.gamma = gammaInverse.inverse();
  o.alpha = a * o.gamma;
  o.b = o.gamma.transpose() * m;
  o.bEmbedded = o.gamma.transpose() * mEmbedded;
  return o;
}

/// Rosenbrock order conditions, one per rooted tree (HNW II, section VI.7): b . Phi(t) =
/// 1 / density(t), where a vertex with a single child enters through beta = alpha + Gamma
/// (the Jacobian's share included) and a vertex with several children through alpha alone.
struct Condition {
  int order;
  double density;
  Eigen::VectorXd phi;
};

std::vector<Condition> orderConditions(const Original& o, int maxOrder) {
  const auto s = o.alpha.rows();
  const Eigen::MatrixXd beta = o.alpha + o.gamma;
  std::vector<Condition> trees{{1, 1.0, Eigen::VectorXd::Ones(s)}};
  for (int order = 2; order <= maxOrder; ++order) {
    const std::size_t known = trees.size();
    std::vector<std::size_t> children;
    const std::function<void(std::size_t, int)> extend = [&](std::size_t from, int left) {
      if (left == 0) {
        Condition t{order, static_cast<double>(order), Eigen::VectorXd::Ones(s)};
        if (children.size() == 1) {
          t.phi = beta * trees[children[0]].phi;
        } else {
          for (std::size_t c : children)
            t.phi = t.phi.cwiseProduct(o.alpha * trees[c].phi);
        }
        for (std::size_t c : children)
          t.density *= trees[c].density;
        trees.push_back(t);
        return;
      }
      for (std::size_t c = from; c < known; ++c) {
        if (trees[c].order > left) continue;
        children.push_back(c);
        extend(c, left - trees[c].order);
        children.pop_back();
      }
    };
    extend(0, order - 1);
  }
  return trees;
}

// The worst |b . Phi(t) - 1/density(t)| over the trees of exactly `order`.
double worstResidual(const std::vector<Condition>& trees, const Eigen::VectorXd& b, int order) {
  double worst = 0;
  for (const auto& t : trees)
    if (t.order == order) worst = std::max(worst, std::abs(b.dot(t.phi) - 1 / t.density));
  return worst;
}

TEST(Rodas5p, SatisfiesTheRosenbrockOrderConditions) {
  for (const auto& [name, order] :
       std::vector<std::pair<std::string, int>>{{"rodas5p", 5}, {"rodas4", 4}}) {
    const RodasTableau& t = rodasTableau(name);
    const Original o = original(t);
    // The nodes are the row sums of alpha, gammaSum those of Gamma.
    for (int i = 0; i < t.stages; ++i) {
      EXPECT_NEAR(o.alpha.row(i).sum(), t.alpha[static_cast<std::size_t>(i)], 1e-12) << name;
      EXPECT_NEAR(o.gamma.row(i).sum(), t.gammaSum[static_cast<std::size_t>(i)], 1e-12) << name;
    }
    const auto trees = orderConditions(o, order + 1);
    EXPECT_EQ(trees.size(), order == 5 ? 37u : 17u);  // 1 + 1 + 2 + 4 + 9 (+ 20)
    for (int q = 1; q <= order; ++q)
      EXPECT_LT(worstResidual(trees, o.b, q), 1e-10) << name << " order " << q;
    for (int q = 1; q < order; ++q)
      EXPECT_LT(worstResidual(trees, o.bEmbedded, q), 1e-10) << name << " embedded order " << q;
    // And no more: some condition of the next order fails (the orders are the true ones).
    EXPECT_GT(worstResidual(trees, o.b, order + 1), 1e-4) << name;
    EXPECT_GT(worstResidual(trees, o.bEmbedded, order), 1e-4) << name;
  }
}

// The Brusselator against problems.json, fixed steps: order 5.
double brusselatorError(double h) {
  static const std::vector<double> reference = test::referenceArray({"brusselator", "y_end"});
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) {
        f[0] = 1 + y[0] * y[0] * y[1] - 4 * y[0];
        f[1] = 3 * y[0] - y[0] * y[0] * y[1];
      },
      {1.5, 3.0});
  IntegrateOptions options;
  options.method = "rodas5p";
  options.dt = h;
  options.adaptive = false;
  EXPECT_TRUE(integrate(system, 0.0, 20.0, options).ok());
  return std::hypot(system.state()[0] - reference[0], system.state()[1] - reference[1]);
}

TEST(Rodas5p, MeasuredOrderFiveOnTheBrusselator) {
  const double e1 = brusselatorError(0.02), e2 = brusselatorError(0.01);
  std::printf("rodas5p Brusselator: h 0.02 error %.3g, h 0.01 error %.3g\n", e1, e2);
  EXPECT_NEAR(std::log2(e1 / e2), 5, 0.3);
}

// y' = -y + sin t ... a closed form: y = (sin t - cos t)/2 + (y0 + 1/2) e^-t.
auto forced() {
  return makeOdeSystem(
      [](std::span<const double> y, double t, std::span<double> f) { f[0] = -y[0] + std::sin(t); },
      {1.0});
}
double forcedSolution(double t) {
  return (std::sin(t) - std::cos(t)) / 2 + 1.5 * std::exp(-t);
}

TEST(Rodas5p, DenseOutputAndEventsFollowTheClosedForm) {
  auto system = forced();
  IntegrateOptions options;
  options.method = "rodas5p";
  options.rtol = 1e-8;
  options.atol = 1e-10;
  for (int i = 1; i <= 40; ++i)
    options.outputTimes.push_back(0.1 * i);
  // The solution falls through 0.3 once on the way down (t about 1.7).
  Event e;
  e.g = [](double, std::span<const double> y) { return y[0] - 0.3; };
  e.direction = EventDirection::falling;
  e.tolerance = 1e-12;
  options.events.push_back(e);
  std::vector<double> times, values;
  options.observer = [&](double t, std::span<const double> y) {
    times.push_back(t);
    values.push_back(y[0]);
  };
  const auto r = integrate(system, 0.0, 4.0, options);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(times.size(), 40u);
  double worst = 0;
  for (std::size_t i = 0; i < times.size(); ++i)
    worst = std::max(worst, std::abs(values[i] - forcedSolution(times[i])));
  EXPECT_LT(worst, 1e-7);
  // The output times come from the dense output: they do not shorten a step.
  auto plain = forced();
  IntegrateOptions noOutput = options;
  noOutput.outputTimes.clear();
  noOutput.observer = nullptr;
  noOutput.events.clear();
  EXPECT_EQ(integrate(plain, 0.0, 4.0, noOutput).stats.steps, r.stats.steps);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(forcedSolution(r.events[0].t), 0.3, 1e-7);
}

TEST(Rodas5p, StiffReferenceProblemsWithAnalyticAndDifferenceJacobians) {
  test::expectReferenceProblemsWithBothJacobians("rodas5p");
}

}  // namespace
}  // namespace phase
