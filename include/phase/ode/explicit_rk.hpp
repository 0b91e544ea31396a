#pragma once
/// \file
/// The one explicit Runge–Kutta engine: every explicit method is a ButcherTableau run by it.

#include <span>
#include <vector>

#include "phase/ode/algebra.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/tableau.hpp"

namespace phase {

class ExplicitRungeKutta final : public Stepper {
 public:
  /// The tableau must outlive the stepper (the built-in ones live for the whole program).
  explicit ExplicitRungeKutta(const ButcherTableau& tableau);

  void step(OdeSystem& system, double t, double h) override;
  std::string_view name() const override { return tableau_.name; }
  int order() const override { return tableau_.order; }

  /// Evaluates the stages of one step of size h from state x at time t into the stage
  /// buffers, then writes the new state into xOut (which may be x). `system` is only
  /// evaluated, never changed. For drivers that keep the state themselves.
  void advance(const OdeSystem& system, std::span<const double> x, double t, double h,
               std::span<double> xOut);

  const ButcherTableau& tableau() const { return tableau_; }

  /// Stage derivative k_i of the last step (dimension() doubles).
  std::span<const double> stage(int i) const;

 private:
  struct Coefficient {
    int stage;
    double value;
  };
  void resize(std::size_t n);
  std::span<double> stageBuffer(int i);
  /// Fills terms_ with h * coefficient * k_stage for the given coefficients.
  std::span<const Term> scaledTerms(const std::vector<Coefficient>& coefficients, double h);

  const ButcherTableau& tableau_;
  std::vector<std::vector<Coefficient>> stageCoefficients_;  // nonzero a_ij of each row i
  std::vector<Coefficient> weights_;                         // nonzero b_i
  std::size_t n_ = 0;
  std::vector<double> x_;    // the state read from the system
  std::vector<double> y_;    // the argument of the current stage
  std::vector<double> k_;    // stages * n derivatives, stage after stage
  std::vector<Term> terms_;  // scratch, capacity = stages, never reallocates
};

}  // namespace phase
