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
  // Hairer keeps the error of an accepted step no smaller than 1e-4 for the PI history.
  beforePrevious_ = previous_;
  previous_ = std::max(err, 1e-4);
  return factor;
}

double StepSizeController::rejected(double err, int q) {
  justRejected_ = true;
  const double factor = limits_.safety * std::pow(err, -1.0 / (q + 1));
  return std::clamp(factor, limits_.minFactor, 1.0);
}

void StepSizeController::reset() {
  previous_ = beforePrevious_ = 1;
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

std::unique_ptr<StepSizeController> makeController(ControllerKind kind, ControllerLimits limits) {
  switch (kind) {
    case ControllerKind::i:
      return std::make_unique<IController>(limits);
    case ControllerKind::pid:
      return std::make_unique<PIDController>(0.25, 0.5, 0.25, limits);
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
