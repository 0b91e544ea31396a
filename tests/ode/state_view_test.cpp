// StateView (state_view.hpp) is optional: a stepper advances a system that offers it in place,
// and one that does not through getState/setState, with the same numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "phase/ode/ode_system.hpp"
#include "phase/ode/state_view.hpp"
#include "phase/ode/stepper.hpp"

namespace phase {
namespace {

// A damped nonlinear oscillator chain: f couples neighbours, so a stage that read a half-written
// state would show.
void chain(std::span<const double> X, double t, std::span<double> dXdt) {
  const std::size_t n = X.size() / 2;
  for (std::size_t i = 0; i < n; ++i) {
    const double left = i > 0 ? X[2 * (i - 1)] : 0.0;
    const double right = i + 1 < n ? X[2 * (i + 1)] : 0.0;
    dXdt[2 * i] = X[2 * i + 1];
    dXdt[2 * i + 1] =
        left + right - 2 * X[2 * i] - 0.1 * X[2 * i + 1] - std::sin(X[2 * i]) * std::cos(t);
  }
}

/// The same system, plain (through getState/setState only) or with a view of its state.
class ChainSystem : public OdeSystem {
 public:
  explicit ChainSystem(std::size_t n) : state_(2 * n) {
    for (std::size_t i = 0; i < state_.size(); ++i)
      state_[i] = std::sin(0.37 * static_cast<double>(i));
  }
  std::size_t dimension() const override { return state_.size(); }
  void getState(std::span<double> X) const override {
    requireSize(X.size(), state_.size(), "getState");
    ++gets;
    std::copy(state_.begin(), state_.end(), X.begin());
  }
  void setState(std::span<const double> X) override {
    requireSize(X.size(), state_.size(), "setState");
    ++sets;
    std::copy(X.begin(), X.end(), state_.begin());
  }
  void evaluateDerivatives(std::span<const double> X, double t,
                           std::span<double> dXdt) const override {
    requireSize(X.size(), state_.size(), "X");
    requireSize(dXdt.size(), state_.size(), "dXdt");
    chain(X, t, dXdt);
  }
  const std::vector<double>& state() const { return state_; }
  mutable int gets = 0;
  int sets = 0;

 protected:
  std::vector<double> state_;
};

class ViewedChainSystem final : public ChainSystem, public StateView {
 public:
  using ChainSystem::ChainSystem;
  std::span<double> stateData() override { return state_; }
  void stateChanged() override { ++changes; }
  int changes = 0;
};

TEST(StateView, ExplicitMethodsGiveTheSameStateWithAndWithoutIt) {
  for (const char* method : {"rk4", "euler", "dopri5", "dop853", "heun3"}) {
    ChainSystem plain(50);
    ViewedChainSystem viewed(50);
    auto a = makeStepper(method), b = makeStepper(method);
    double t = 0;
    for (int k = 0; k < 20; ++k, t += 0.01) {
      a->step(plain, t, 0.01);
      b->step(viewed, t, 0.01);
    }
    EXPECT_EQ(plain.state(), viewed.state()) << method;
    EXPECT_EQ(plain.gets, 20) << method;
    EXPECT_EQ(plain.sets, 20) << method;
    // With the view: no copies, and each step says it changed the state.
    EXPECT_EQ(viewed.gets, 0) << method;
    EXPECT_EQ(viewed.sets, 0) << method;
    EXPECT_EQ(viewed.changes, 20) << method;
    // And it moved: the test is not of a state that stands still.
    EXPECT_NE(viewed.state(), ChainSystem(50).state()) << method;
  }
}

}  // namespace
}  // namespace phase
