#pragma once
/// \file
/// The lecture's contract between a physical system and an ODE solver.
///
/// A system says how many numbers describe it (its phase-space dimension N), copies its state
/// out to and back in from an N-vector, and evaluates dX/dt = f(X, t) for *any* X, not just its
/// current state. A solver needs nothing else, so one solver serves every system.

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace phase {

class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  /// Phase-space dimension N. It may change between steps (particles born or removed); a
  /// solver re-reads it at every step.
  virtual std::size_t dimension() const = 0;

  /// Writes the current state into X (X.size() == dimension(), else std::invalid_argument).
  virtual void getState(std::span<double> X) const = 0;

  /// Replaces the current state by X (X.size() == dimension(), else std::invalid_argument).
  virtual void setState(std::span<const double> X) = 0;

  /// dXdt = f(X, t) for any X of the right size. Never changes the system. Both spans must have
  /// dimension() elements, else std::invalid_argument.
  virtual void evaluateDerivatives(std::span<const double> X, double t,
                                   std::span<double> dXdt) const = 0;
};

/// Throws std::invalid_argument naming `what` unless size == expected. Systems call it at the
/// top of each OdeSystem member so that a wrong-sized span is an error, never a stray write.
void requireSize(std::size_t size, std::size_t expected, const char* what);

/// An OdeSystem made from a plain callable `f(std::span<const double> X, double t,
/// std::span<double> dXdt)` and an initial state: a quick ODE needs no class of its own.
template <class F>
class CallableSystem final : public OdeSystem {
 public:
  CallableSystem(F f, std::vector<double> initialState)
      : f_(std::move(f)), state_(std::move(initialState)) {}

  std::size_t dimension() const override { return state_.size(); }

  void getState(std::span<double> X) const override {
    requireSize(X.size(), state_.size(), "getState");
    for (std::size_t i = 0; i < state_.size(); ++i)
      X[i] = state_[i];
  }

  void setState(std::span<const double> X) override {
    requireSize(X.size(), state_.size(), "setState");
    for (std::size_t i = 0; i < state_.size(); ++i)
      state_[i] = X[i];
  }

  void evaluateDerivatives(std::span<const double> X, double t,
                           std::span<double> dXdt) const override {
    requireSize(X.size(), state_.size(), "evaluateDerivatives (X)");
    requireSize(dXdt.size(), state_.size(), "evaluateDerivatives (dXdt)");
    f_(X, t, dXdt);
  }

  /// The current state, for reading without a copy.
  std::span<const double> state() const { return state_; }

 private:
  F f_;
  std::vector<double> state_;
};

/// `auto sys = phase::makeOdeSystem([](auto X, double t, auto dXdt) { ... }, {1.0, 0.0});`
template <class F>
CallableSystem<F> makeOdeSystem(F f, std::vector<double> initialState) {
  return CallableSystem<F>(std::move(f), std::move(initialState));
}

}  // namespace phase
