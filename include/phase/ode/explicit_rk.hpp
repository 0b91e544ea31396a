#pragma once
/// \file
/// The one explicit Runge–Kutta engine: every explicit method is a ButcherTableau run by it.
/// With an embedded pair (ButcherTableau::bEmbedded) it is also an ErrorControlledStepper.

#include <span>
#include <vector>

#include "phase/ode/algebra.hpp"
#include "phase/ode/error_controlled.hpp"
#include "phase/ode/tableau.hpp"

namespace phase {

class ExplicitRungeKutta final : public ErrorControlledStepper {
 public:
  /// The tableau must outlive the stepper (the built-in ones live for the whole program).
  explicit ExplicitRungeKutta(const ButcherTableau& tableau);

  /// A fixed step. An FSAL method reuses its last stage when the step starts where the
  /// previous one ended, from the same state.
  void step(OdeSystem& system, double t, double h) override;
  std::string_view name() const override { return tableau_.name; }
  int order() const override { return tableau_.order; }
  void reset() override;

  const ButcherTableau& tableau() const { return tableau_; }

  /// Stage derivative k_i of the last step (dimension() doubles).
  std::span<const double> stage(int i) const;

  // ErrorControlledStepper (the tableau must have bEmbedded; std::logic_error otherwise).
  bool hasErrorEstimate() const override { return !tableau_.bEmbedded.empty(); }
  int errorOrder() const override;
  /// The tableau's ButcherTableau::controller.
  ControllerSettings controllerDefaults() const override { return tableau_.controller; }
  void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
               std::span<double> xNew, std::span<double> error) override;
  /// dop853: Hairer's combined estimate err5^2 / sqrt(err5^2 + 0.01 err3^2) (weighted RMS).
  double errorNorm(std::span<const double> error, std::span<const double> scale) const override;
  void accept(const OdeSystem& system) override;
  void prepareInterpolation(const OdeSystem& system) override;
  void interpolate(double tau, std::span<double> out) const override;

 private:
  struct Coefficient {
    int stage;
    double value;
  };
  void resize(std::size_t n);
  std::span<double> stageBuffer(int i);
  /// Fills terms_ with h * coefficient * k_stage for the given coefficients.
  std::span<const Term> scaledTerms(const std::vector<Coefficient>& coefficients, double h);
  /// Stages first..last-1 of a step from x at t (stage 0 only when first == 0).
  void evaluateStages(const OdeSystem& system, std::span<const double> x, double t, double h,
                      int first, int last);

  const ButcherTableau& tableau_;
  std::vector<std::vector<Coefficient>> stageCoefficients_;  // nonzero a_ij of each row i
  std::vector<Coefficient> weights_;                         // nonzero b_i
  std::vector<Coefficient> errorWeights_;                    // nonzero b_i - bEmbedded_i
  std::vector<Coefficient> errorWeights2_;                   // nonzero b_i - bEmbedded2_i
  std::size_t n_ = 0;
  std::vector<double> x_;       // the state read from the system
  std::vector<double> y_;       // the argument of the current stage
  std::vector<double> k_;       // totalStages * n derivatives, stage after stage
  std::vector<double> zero_;    // n zeros: the base of the error combinations
  std::vector<double> x0_;      // the start of the last attempt (for interpolate)
  std::vector<double> error2_;  // dop853's third-order estimate of the last attempt
  std::vector<double> fsal_;    // f at the end of the last accepted step
  std::vector<double> xEnd_;    // the state that fsal_ belongs to (fixed steps only)
  std::vector<Term> terms_;     // scratch, capacity = stages, never reallocates
  mutable std::vector<Coefficient> denseCoefficients_;  // b_i(theta), capacity reserved
  mutable std::vector<Term> denseTerms_;

  double lastT_ = 0, lastH_ = 0;          // the last attempt
  double acceptedT_ = 0, acceptedH_ = 0;  // the last accepted step
  bool fsalValid_ = false;
  double fsalT_ = 0;
  bool k0Valid_ = false;  // stage 0 holds f(x, k0T_) of the last attempt's x
  double k0T_ = 0;
  bool denseReady_ = false;
};

}  // namespace phase
