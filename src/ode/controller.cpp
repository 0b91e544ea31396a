#include "phase/ode/controller.hpp"

#include <algorithm>
#include <cmath>

namespace phase {
namespace {

// An error of exactly zero (a polynomial solution) would ask for an infinite step.
constexpr double kTinyError = 1e-10;

}  // namespace

double StepSizeController::accepted(double err, int q) {
  err = std::max(err, kTinyError);
  double factor = limits_.safety * rawFactor(err, previous_, beforePrevious_, q);
  factor = std::clamp(factor, limits_.minFactor, limits_.maxFactor);
  if (justRejected_) factor = std::min(factor, 1.0);  // no growth right after a rejection
  justRejected_ = false;
  factor = finalFactor(factor);
  stepRatio_ = factor;
  // Hairer keeps the error of an accepted step no smaller than 1e-4 for the PI history.
  beforePrevious_ = previous_;
  previous_ = std::max(err, 1e-4);
  return factor;
}

double StepSizeController::rejected(double err, int q) {
  justRejected_ = true;
  const double factor =
      std::clamp(limits_.safety * std::pow(err, -1.0 / (q + 1)), limits_.minFactor, 1.0);
  stepRatio_ *= factor;
  return factor;
}

void StepSizeController::reset() {
  previous_ = beforePrevious_ = 1;
  stepRatio_ = 0;
  justRejected_ = false;
}

double IController::rawFactor(double err, double, double, int q) const {
  return std::pow(err, -1.0 / (q + 1));
}

double PIController::rawFactor(double err, double previous, double, int q) const {
  const double alpha = 1.0 / (q + 1) - 0.75 * beta_;
  return std::pow(err, -alpha) * std::pow(previous, beta_);
}

double PIDController::rawFactor(double err, double previous, double beforePrevious, int q) const {
  const double k = q + 1;
  return std::pow(err, -b1_ / k) * std::pow(previous, -b2_ / k) *
         std::pow(beforePrevious, -b3_ / k);
}

double GustafssonController::rawFactor(double err, double previous, double, int q) const {
  const double k = q + 1;
  const double elementary = std::pow(err, -1.0 / k);
  if (stepRatio() == 0) return elementary;  // no accepted step yet
  // previous is the last accepted error floored at 1e-4; RADAU5 floors it at 1e-2.
  const double predictive =
      elementary * stepRatio() * std::pow(std::max(previous, 1e-2) / err, 1.0 / k);
  return std::min(elementary, predictive);
}

double GustafssonController::finalFactor(double factor) const {
  return factor >= 1 && factor <= 1.2 ? 1.0 : factor;
}

std::unique_ptr<StepSizeController> makeController(ControllerKind kind, ControllerLimits limits) {
  switch (kind) {
    case ControllerKind::i:
      return std::make_unique<IController>(limits);
    case ControllerKind::pid:
      return std::make_unique<PIDController>(0.25, 0.5, 0.25, limits);
    case ControllerKind::gustafsson:
      return std::make_unique<GustafssonController>(limits);
    case ControllerKind::pi:
    default:
      return std::make_unique<PIController>(0.04, limits);
  }
}

std::unique_ptr<StepSizeController> makeController(const ControllerSettings& settings) {
  if (settings.kind == ControllerKind::pi) {
    return std::make_unique<PIController>(settings.beta, settings.limits);
  }
  return makeController(settings.kind, settings.limits);
}

}  // namespace phase
