#include "phase/particles/wind_field.hpp"

#include <cmath>
#include <numbers>

namespace phase {

Vec3 WindField::at(const Vec3& x, double t) const {
  const double speed = velocity.norm();
  if (speed == 0 || gustAmplitude == 0) return velocity;
  const double along = x.dot(velocity) / speed;
  const double phase = 2 * std::numbers::pi * (t / gustPeriod - along / gustWavelength);
  return velocity * (1 + gustAmplitude * std::sin(phase));
}

Eigen::Matrix3d WindField::gradient(const Vec3& x, double t) const {
  const double speed = velocity.norm();
  if (speed == 0 || gustAmplitude == 0) return Eigen::Matrix3d::Zero();
  const Vec3 direction = velocity / speed;
  const double phase = 2 * std::numbers::pi * (t / gustPeriod - x.dot(direction) / gustWavelength);
  // d(phase)/dx = -2 pi / wavelength * direction.
  const double rate = -2 * std::numbers::pi / gustWavelength * gustAmplitude * std::cos(phase);
  return rate * velocity * direction.transpose();
}

}  // namespace phase
