#pragma once
// The damped Hookean law shared by Springs and AnchorSpring.
#include <cmath>
#include <stdexcept>
#include <string>

#include "phase/particles/particle_state.hpp"

namespace phase::detail {

/// Force on the end at +l, for separation l = x_i - x_j and relative velocity w = v_i - v_j.
inline Vec3 springForce(const Vec3& l, const Vec3& w, double ks, double kd, double rest) {
  const double length = l.norm();
  if (length == 0.0) return Vec3::Zero();  // direction undefined; the force's limit is 0 here
  const Vec3 direction = l / length;
  return -(ks * (length - rest) + kd * w.dot(direction)) * direction;
}

inline double springEnergy(const Vec3& l, double ks, double rest) {
  const double stretch = l.norm() - rest;
  return 0.5 * ks * stretch * stretch;
}

inline void checkSpringConstants(double ks, double kd, double rest, const char* what) {
  if (!(ks > 0) || !std::isfinite(ks)) {
    throw std::invalid_argument(std::string(what) + ": stiffness must be positive, got " +
                                std::to_string(ks));
  }
  if (!(kd >= 0) || !std::isfinite(kd)) {
    throw std::invalid_argument(std::string(what) + ": damping must be >= 0, got " +
                                std::to_string(kd));
  }
  if (!(rest >= 0) || !std::isfinite(rest)) {
    throw std::invalid_argument(std::string(what) + ": rest length must be >= 0, got " +
                                std::to_string(rest));
  }
}

}  // namespace phase::detail
