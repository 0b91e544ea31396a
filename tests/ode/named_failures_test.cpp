// Each way a step can fail ends a run with its own IntegrateFailure: a fixed step at once, an
// adaptive one after kMaxConsecutiveStepFailures failed attempts in a row (each with a smaller
// step), while fewer failures are only rejected steps.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "phase/ode/error_controlled.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"

namespace phase {
namespace {

/// Explicit Euler with the Heun difference as its error estimate, which throws a StepFailure of
/// a chosen kind for every attempt that starts at or after tFail, and for the first
/// `failFirst` attempts of the run.
class FailingStepper final : public ErrorControlledStepper {
 public:
  FailingStepper(StepFailureKind kind, double tFail, int failFirst)
      : kind_(kind), tFail_(tFail), failFirst_(failFirst) {}

  std::string_view name() const override { return "failing"; }
  int order() const override { return 1; }
  int errorOrder() const override { return 1; }
  void step(OdeSystem&, double, double) override {}

  void attempt(const OdeSystem& system, double t, std::span<const double> x, double h,
               std::span<double> xNew, std::span<double> error) override {
    ++attempts;
    if (t >= tFail_ || attempts <= failFirst_) {
      ++failed;
      throw StepFailure("failing: made to fail at t = " + std::to_string(t), kind_);
    }
    double f0 = 0, f1 = 0;
    system.evaluateDerivatives(x, t, {&f0, 1});
    xNew[0] = x[0] + h * f0;
    system.evaluateDerivatives(xNew, t + h, {&f1, 1});
    error[0] = 0.5 * h * (f1 - f0);
    last_ = xNew[0];
  }
  void accept(const OdeSystem&) override {}
  void interpolate(double, std::span<double> out) const override { out[0] = last_; }

  int attempts = 0;
  int failed = 0;

 private:
  StepFailureKind kind_;
  double tFail_;
  int failFirst_;
  double last_ = 0;
};

OdeSystem& decay() {
  static auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> f) { f[0] = -y[0]; }, {1.0});
  return system;
}

TEST(NamedFailures, EachKindOfStepFailureHasItsOwnIntegrateFailure) {
  EXPECT_EQ(integrateFailureOf(StepFailureKind::newton), IntegrateFailure::newtonFailed);
  EXPECT_EQ(integrateFailureOf(StepFailureKind::singularMatrix), IntegrateFailure::singularMatrix);
  EXPECT_EQ(integrateFailureOf(StepFailureKind::linearSolver), IntegrateFailure::solverFailed);
  EXPECT_EQ(integrateFailureOf(StepFailureKind::other), IntegrateFailure::solverFailed);
  EXPECT_EQ(toString(IntegrateFailure::newtonFailed), "newton_failed");
  EXPECT_EQ(toString(IntegrateFailure::singularMatrix), "singular_matrix");
  EXPECT_EQ(toString(IntegrateFailure::stepTooSmall), "step_too_small");
}

TEST(NamedFailures, AnAdaptiveRunGivesUpAfterTenFailuresInARowAndSaysWhereAndWithWhatStep) {
  for (const auto& [kind, expected] :
       {std::pair{StepFailureKind::newton, IntegrateFailure::newtonFailed},
        std::pair{StepFailureKind::singularMatrix, IntegrateFailure::singularMatrix},
        std::pair{StepFailureKind::linearSolver, IntegrateFailure::solverFailed}}) {
    OdeSystem& system = decay();
    const double start[] = {1.0};
    system.setState(start);
    FailingStepper stepper(kind, 0.5, 0);
    IntegrateOptions options;
    options.dt = 0.01;
    options.rtol = 1e-3;
    options.atol = 1e-6;
    const IntegrateResult r = integrate(system, stepper, 0.0, 1.0, options);
    EXPECT_EQ(r.status, IntegrateStatus::failed);
    EXPECT_EQ(r.failure, expected) << r.message;
    // It stopped at the last accepted step, the first at or after 0.5, and the state is that
    // step's: explicit Euler's error is small at rtol 1e-3, so within 1e-2 of exp(-t).
    EXPECT_GE(r.t, 0.5);
    EXPECT_LT(r.t, 0.6);
    double x = 0;
    system.getState({&x, 1});
    EXPECT_NEAR(x, std::exp(-r.t), 1e-2);
    for (const std::string word : {"made to fail", "10 failed attempts in a row at t = ", "h = "})
      EXPECT_NE(r.message.find(word), std::string::npos) << r.message;
    // Ten attempts failed; the first nine were rejected steps, the tenth ended the run.
    EXPECT_EQ(stepper.failed, kMaxConsecutiveStepFailures);
    EXPECT_EQ(r.stats.rejected, static_cast<std::uint64_t>(kMaxConsecutiveStepFailures - 1));
  }
}

TEST(NamedFailures, FewerFailuresInARowAreRejectedStepsAndTheRunFinishes) {
  OdeSystem& system = decay();
  const double start[] = {1.0};
  system.setState(start);
  FailingStepper stepper(StepFailureKind::newton, 10.0, kMaxConsecutiveStepFailures - 1);
  IntegrateOptions options;
  options.dt = 0.01;
  const IntegrateResult r = integrate(system, stepper, 0.0, 1.0, options);
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.failure, IntegrateFailure::none);
  EXPECT_EQ(stepper.failed, kMaxConsecutiveStepFailures - 1);
  EXPECT_EQ(r.stats.rejected, static_cast<std::uint64_t>(kMaxConsecutiveStepFailures - 1));
}

}  // namespace
}  // namespace phase
