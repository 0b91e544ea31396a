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

}  // namespace phase
