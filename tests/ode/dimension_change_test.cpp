// The adaptive driver follows a system whose dimension changes: a particle born by an event's
// action in the middle of a run, and one added between two integrate() calls that share their
// options. Checked against the closed form of the system below.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/tableau.hpp"
#include "support/methods.hpp"

namespace phase {
namespace {

/// x0' = -x0, so x0 = e^-t from x0(0) = 1; every later component obeys x_i' = x0, so one born
/// at time s with value v is v + e^-s - e^-t.
class GrowingSystem final : public OdeSystem {
 public:
  std::size_t dimension() const override { return state_.size(); }
  void getState(std::span<double> X) const override {
    requireSize(X.size(), state_.size(), "getState");
    std::copy(state_.begin(), state_.end(), X.begin());
  }
  void setState(std::span<const double> X) override {
    requireSize(X.size(), state_.size(), "setState");
    std::copy(X.begin(), X.end(), state_.begin());
  }
  void evaluateDerivatives(std::span<const double> X, double, std::span<double> dX) const override {
    requireSize(X.size(), state_.size(), "evaluateDerivatives (X)");
    requireSize(dX.size(), state_.size(), "evaluateDerivatives (dX)");
    dX[0] = -X[0];
    for (std::size_t i = 1; i < X.size(); ++i)
      dX[i] = X[0];
  }
  void addParticle(double value) { state_.push_back(value); }
  const std::vector<double>& state() const { return state_; }

 private:
  std::vector<double> state_ = {1.0};
};

double born(double value, double s, double t) {
  return value + std::exp(-s) - std::exp(-t);
}

/// Each embedded pair of the tableau registry (test::embeddedPairNames()).
class DimensionChangePerPair : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Registry, DimensionChangePerPair,
                         testing::ValuesIn(test::embeddedPairNames()), test::MethodName());

TEST_P(DimensionChangePerPair, ParticleBornByAnEventIsIntegratedFromItsBirth) {
  const double birth = std::log(2.0);  // x0 = 1/2
  const std::string& method = GetParam();
  GrowingSystem system;
  IntegrateOptions o;
  o.method = method;
  o.rtol = o.atol = 1e-11;
  Event e;
  e.g = [](double, std::span<const double> X) { return X[0] - 0.5; };
  e.direction = EventDirection::falling;
  e.action = [&system](double, std::span<double>) { system.addParticle(1.0); };
  o.events = {e};
  for (int k = 0; k <= 30; ++k)
    o.outputTimes.push_back(0.1 * k);
  double worst = 0;
  std::size_t wrongSize = 0;
  o.observer = [&](double t, std::span<const double> X) {
    if (X.size() != (t < birth ? 1u : 2u)) {
      ++wrongSize;
      return;
    }
    worst = std::max(worst, std::abs(X[0] - std::exp(-t)));
    if (X.size() == 2) worst = std::max(worst, std::abs(X[1] - born(1.0, birth, t)));
  };
  const auto r = integrate(system, 0.0, 3.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, birth, 1e-10);
  EXPECT_EQ(r.t, 3.0);
  ASSERT_EQ(system.dimension(), 2u);
  EXPECT_NEAR(system.state()[0], std::exp(-3.0), 1e-10);
  EXPECT_NEAR(system.state()[1], born(1.0, birth, 3.0), 1e-9);
  EXPECT_EQ(wrongSize, 0u);
  // Output comes from the dense output before and after the birth (a third-order one, bs3's
  // cubic Hermite, to 1e-8).
  EXPECT_LT(worst, findTableau(method)->denseOrder <= 3 ? 1e-8 : 1e-9);
}

TEST(DimensionChange, PerComponentTolerancesThatNoLongerFitFailTheRun) {
  GrowingSystem system;
  IntegrateOptions o;
  o.atolPerComponent = {1e-10};
  Event e;
  e.g = [](double, std::span<const double> X) { return X[0] - 0.5; };
  e.action = [&system](double, std::span<double>) { system.addParticle(1.0); };
  o.events = {e};
  const auto r = integrate(system, 0.0, 3.0, o);
  EXPECT_EQ(r.status, IntegrateStatus::failed);
  EXPECT_NE(r.message.find("dimension changed to 2"), std::string::npos) << r.message;
  EXPECT_NEAR(r.t, std::log(2.0), 1e-8);
  ASSERT_EQ(system.dimension(), 2u);  // the system keeps the state its action left
  EXPECT_EQ(system.state()[1], 1.0);
}

TEST_P(DimensionChangePerPair, SameOptionsAcrossIntegrateCallsFollowTheNewDimension) {
  const std::string& method = GetParam();
  GrowingSystem system;
  IntegrateOptions o;
  o.method = method;
  o.rtol = o.atol = 1e-11;
  // The observer is called at every step, and must see the dimension of each run.
  std::size_t calls = 0, wrongSize = 0;
  std::size_t expectedSize = 1;
  o.observer = [&](double t, std::span<const double> X) {
    ++calls;
    if (X.size() != expectedSize) {
      ++wrongSize;
      return;
    }
    EXPECT_NEAR(X[0], std::exp(-t), 1e-10) << t;
    if (X.size() == 2) {
      EXPECT_NEAR(X[1], born(2.0, 1.0, t), 1e-9) << t;
    }
  };
  ASSERT_TRUE(integrate(system, 0.0, 1.0, o).ok());
  const std::size_t firstCalls = calls;
  system.addParticle(2.0);
  expectedSize = 2;
  const auto r = integrate(system, 1.0, 2.0, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(firstCalls, 2u);
  EXPECT_GT(calls, firstCalls + 2);
  EXPECT_EQ(wrongSize, 0u);
  EXPECT_NEAR(system.state()[0], std::exp(-2.0), 1e-10);
  EXPECT_NEAR(system.state()[1], born(2.0, 1.0, 2.0), 1e-9);
}

}  // namespace
}  // namespace phase
