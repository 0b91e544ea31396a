#include "phase/particles/systems/circle.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include "phase/ode/number_format.hpp"

namespace phase {

CircleSystem::CircleSystem(double radius) : radius_(radius), state_{radius, 0, 0} {
  if (!(radius > 0) || !std::isfinite(radius)) {
    throw std::invalid_argument("circle: radius must be positive, got " + formatNumber(radius));
  }
}

void CircleSystem::getState(std::span<double> X) const {
  requireSize(X.size(), 3, "CircleSystem::getState");
  X[0] = state_[0];
  X[1] = state_[1];
  X[2] = state_[2];
}

void CircleSystem::setState(std::span<const double> X) {
  requireSize(X.size(), 3, "CircleSystem::setState");
  state_[0] = X[0];
  state_[1] = X[1];
  state_[2] = X[2];
}

void CircleSystem::evaluateDerivatives(std::span<const double> X, double,
                                       std::span<double> dXdt) const {
  requireSize(X.size(), 3, "CircleSystem::evaluateDerivatives (X)");
  requireSize(dXdt.size(), 3, "CircleSystem::evaluateDerivatives (dXdt)");
  const double x = X[0];
  const double y = X[1];
  dXdt[0] = -y;
  dXdt[1] = x;
  dXdt[2] = 0;
}

Energy CircleSystem::energy(std::span<const double> X) const {
  requireSize(X.size(), 3, "CircleSystem::energy");
  return {0.5 * X[1] * X[1], 0.5 * X[0] * X[0]};
}

bool CircleSystem::exactState(double t, std::span<double> X) const {
  requireSize(X.size(), 3, "CircleSystem::exactState");
  X[0] = radius_ * std::cos(t);
  X[1] = radius_ * std::sin(t);
  X[2] = 0;
  return true;
}

}  // namespace phase
