// The direct solvers of implicit and Rosenbrock methods solve alpha I - beta J of a
// second-order system through its velocity half (LinearSolverOptions::reduceSecondOrder): the
// same steps as with the full matrix, to rounding, wherever J's position rows hold dq'/dv
// alone, and the full matrix wherever they do not.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "phase/ode/implicit.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/method_options.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/second_order_system.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {
namespace {

/// Five particles in the plane (w = 2) on stiff springs of rest length 1, with drag, under
/// gravity, particle 0 fixed: X = [x, y, vx, vy] per particle. Its Jacobian is analytic, so
/// that both runs solve with the very same J (a differenced J turns rounding-level differences
/// of the state into differences of 1e-7 in J, which a Rosenbrock method carries into its
/// solution). With `leak`, the position slots of particle 2 hold v + leak q, so that J's
/// position rows are no longer dq'/dv alone.
class PlanarChain : public OdeSystem, public SecondOrderSystem, public JacobianProvider {
 public:
  explicit PlanarChain(double leak = 0) : leak_(leak) {
    for (std::size_t i = 0; i < kParticles; ++i) {
      // A bent chain, a little stretched, so that every spring pulls in both directions.
      X_[4 * i] = 1.02 * static_cast<double>(i);
      X_[4 * i + 1] = 0.2 * static_cast<double>(i % 2);
    }
  }
  std::size_t dimension() const override { return X_.size(); }
  void getState(std::span<double> X) const override { std::copy(X_.begin(), X_.end(), X.begin()); }
  void setState(std::span<const double> X) override { std::copy(X.begin(), X.end(), X_.begin()); }
  void evaluateDerivatives(std::span<const double> X, double, std::span<double> f) const override {
    std::fill(f.begin(), f.end(), 0.0);
    for (std::size_t i = 1; i < kParticles; ++i) {
      f[4 * i] = X[4 * i + 2];
      f[4 * i + 1] = X[4 * i + 3];
      f[4 * i + 2] = -kDrag * X[4 * i + 2] / mass(i);
      f[4 * i + 3] = -9.81 - kDrag * X[4 * i + 3] / mass(i);
    }
    for (std::size_t i = 0; i + 1 < kParticles; ++i) {
      const std::size_t a = 4 * i, b = 4 * (i + 1);
      const double dx = X[b] - X[a], dy = X[b + 1] - X[a + 1];
      const double length = std::hypot(dx, dy);
      const double pull = kStiffness * (length - 1);
      const double fx = pull * dx / length, fy = pull * dy / length;
      if (i > 0) {
        f[a + 2] += fx / mass(i);
        f[a + 3] += fy / mass(i);
      }
      f[b + 2] -= fx / mass(i + 1);
      f[b + 3] -= fy / mass(i + 1);
    }
    if (leak_ != 0) {
      f[8] += leak_ * X[8];
      f[9] += leak_ * X[9];
    }
  }
  std::size_t blockWidth() const override { return 2; }
  /// Dense: the position rows hold structural zeros, which the reduction must see through.
  Eigen::SparseMatrix<double> jacobianPattern() const override {
    const auto n = static_cast<Eigen::Index>(X_.size());
    Eigen::MatrixXd ones = Eigen::MatrixXd::Ones(n, n);
    return ones.sparseView();
  }
  void jacobian(std::span<const double> X, double, Eigen::SparseMatrix<double>& J) const override {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(J.rows(), J.cols());
    for (std::size_t i = 1; i < kParticles; ++i) {
      for (std::size_t c = 0; c < 2; ++c) {
        const auto q = static_cast<Eigen::Index>(4 * i + c), v = q + 2;
        D(q, v) = 1;
        D(v, v) = -kDrag / mass(i);
      }
    }
    for (std::size_t i = 0; i + 1 < kParticles; ++i) {
      const std::size_t a = 4 * i, b = 4 * (i + 1);
      const double d[2] = {X[b] - X[a], X[b + 1] - X[a + 1]};
      const double length = std::hypot(d[0], d[1]);
      // dF_b/dx_b = -H, H = k (u u^T + (1 - 1/L) (I - u u^T)), u = d / L; F_a = -F_b.
      for (std::size_t r = 0; r < 2; ++r) {
        for (std::size_t c = 0; c < 2; ++c) {
          const double uu = d[r] * d[c] / (length * length);
          const double H = kStiffness * (uu + (1 - 1 / length) * ((r == c ? 1.0 : 0.0) - uu));
          const auto row = [&](std::size_t p) { return static_cast<Eigen::Index>(p + 2 + r); };
          const auto col = [&](std::size_t p) { return static_cast<Eigen::Index>(p + c); };
          if (i > 0) {
            D(row(a), col(a)) -= H / mass(i);
            D(row(a), col(b)) += H / mass(i);
          }
          D(row(b), col(b)) -= H / mass(i + 1);
          D(row(b), col(a)) += H / mass(i + 1);
        }
      }
    }
    if (leak_ != 0) {
      D(8, 8) += leak_;
      D(9, 9) += leak_;
    }
    for (Eigen::Index c = 0; c < J.outerSize(); ++c) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(J, c); it; ++it)
        it.valueRef() = D(it.row(), c);
    }
  }
  std::span<const double> state() const { return X_; }

 private:
  static constexpr std::size_t kParticles = 5;
  static constexpr double kStiffness = 2e4, kDrag = 0.5;
  static double mass(std::size_t i) { return 0.5 + 0.25 * static_cast<double>(i); }
  double leak_;
  std::vector<double> X_ = std::vector<double>(4 * kParticles, 0.0);
};

struct Outcome {
  std::vector<double> state;
  SolverCounters counters;
};

Outcome run(const std::string& method, bool reduce, const std::string& linear, double leak = 0) {
  MethodOptions options;
  options.values["reduce_second_order"] = reduce ? "true" : "false";
  options.values["linear_solver"] = linear;
  auto stepper = makeStepper(method, options);
  PlanarChain chain(leak);
  for (int k = 0; k < 40; ++k)
    stepper->step(chain, 0.005 * k, 0.005);
  const auto& counting = dynamic_cast<const CountsSolverWork&>(*stepper);
  return {std::vector<double>(chain.state().begin(), chain.state().end()),
          counting.solverCounters()};
}

double largestDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(b[i])));
  return worst;
}

const char* const kMethods[] = {
    "backward_euler", "implicit_midpoint", "bdf2", "rosenbrock23", "rodas5p", "bdf", "radau5"};

TEST(SecondOrderReduction, SolvesAsTheFullMatrixDoes) {
  for (const char* method : kMethods) {
    for (const char* linear : {"dense_lu", "sparse_lu"}) {
      const Outcome reduced = run(method, true, linear);
      const Outcome full = run(method, false, linear);
      EXPECT_GT(reduced.counters.reducedFactorizations, 0u) << method << " " << linear;
      EXPECT_EQ(full.counters.reducedFactorizations, 0u) << method << " " << linear;
      // 0.2 s of the chain falling and swinging at a stiff step: the two agree to rounding
      // (Newton's tolerance, for the Newton methods).
      EXPECT_LT(largestDifference(reduced.state, full.state), 1e-9) << method << " " << linear;
      EXPECT_GT(std::abs(reduced.state[17]), 0.05) << method;  // the chain's end fell
    }
  }
}

TEST(SecondOrderReduction, TheFullMatrixWhereThePositionRowsHoldMore) {
  // q' = v + 0.3 q for particle 2: the position rows have more than dq'/dv.
  for (const char* method : kMethods) {
    const Outcome leaky = run(method, true, "sparse_lu", 0.3);
    const Outcome full = run(method, false, "sparse_lu", 0.3);
    EXPECT_EQ(leaky.counters.reducedFactorizations, 0u) << method;
    EXPECT_EQ(leaky.state, full.state) << method;  // the very same path
  }
}

}  // namespace
}  // namespace phase
