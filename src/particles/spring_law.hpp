#pragma once
// The damped Hookean law shared by Springs and AnchorSpring.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "phase/ode/number_format.hpp"
#include "phase/particles/particle_state.hpp"

namespace phase::detail {

/// Force on the end at +l, for separation l = x_i - x_j and relative velocity w = v_i - v_j.
inline Vec3 springForce(const Vec3& l, const Vec3& w, double ks, double kd, double rest) {
  const double length = l.norm();
  if (length == 0.0) return Vec3::Zero();  // direction undefined; the force's limit is 0 here
  const Vec3 direction = l / length;
  return -(ks * (length - rest) + kd * w.dot(direction)) * direction;
}

/// Derivatives of springForce with respect to l (dFdl, N/m) and to w (dFdw, N s/m). With
/// d = l/|l|, P = I - d d^T and s = k_s (|l| - r) + k_d w.d:
///   dF/dl = -[k_s d d^T + k_d d w^T P / |l| + s P / |l|],   dF/dw = -k_d d d^T.
/// `definite` drops the non-symmetric and sign-changing damping term k_d d w^T P / |l| and
/// the damping part of s, and clamps the elastic part of s at 0 (a compressed spring adds no
/// transverse stiffness): a symmetric negative semi-definite dF/dl, as Baraff & Witkin's
/// conjugate gradients need (their section 5.2; Choi & Ko 2002 for the clamp).
inline void springJacobian(const Vec3& l, const Vec3& w, double ks, double kd, double rest,
                           bool definite, Eigen::Matrix3d& dFdl, Eigen::Matrix3d& dFdw) {
  const double length = l.norm();
  if (length == 0.0) {  // the force is 0 in a neighbourhood's limit; so is its linearisation
    dFdl.setZero();
    dFdw.setZero();
    return;
  }
  const double inverseLength = 1.0 / length;  // one division instead of four
  const Vec3 d = l * inverseLength;
  const Eigen::Matrix3d ddT = d * d.transpose();
  dFdw = -kd * ddT;
  if (definite) {
    // -(k_s d d^T + c P) = -((k_s - c) d d^T + c I), without forming P (the Baraff–Witkin
    // step evaluates this for every spring and step).
    const double c = std::max(ks * (length - rest), 0.0) * inverseLength;
    dFdl = -(ks - c) * ddT;
    dFdl.diagonal().array() -= c;
  } else {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - ddT;
    const double s = ks * (length - rest) + kd * w.dot(d);
    dFdl = -(ks * ddT + (kd / length) * d * (P * w).transpose() + (s / length) * P);
  }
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
                                formatNumber(rest));
  }
}

}  // namespace phase::detail
