#include "phase/particles/colliders/sphere_collider.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace phase {

MotionPath MotionPath::fixed(const Vec3& center) {
  return {[center](double) { return center; }, [](double) -> Vec3 { return Vec3::Zero(); }};
}

MotionPath MotionPath::oscillate(const Vec3& center, const Vec3& amplitude, double period,
                                 double phase) {
  if (!(period > 0)) throw std::invalid_argument("oscillating path: period must be positive");
  const double w = 2 * std::numbers::pi / period;
  return {[=](double t) -> Vec3 { return center + amplitude * std::sin(w * t + phase); },
          [=](double t) -> Vec3 { return amplitude * (w * std::cos(w * t + phase)); }};
}

MotionPath MotionPath::swing(const Vec3& pivot, double length, double maxAngle, double period,
                             const Vec3& direction) {
  if (!(period > 0) || !(length > 0)) {
    throw std::invalid_argument("swinging path: period and length must be positive");
  }
  const Vec3 up(0, 1, 0);
  const Vec3 across = direction - direction.dot(up) * up;  // keep only the horizontal part
  if (!(across.norm() > 0)) {
    throw std::invalid_argument("swinging path: direction must have a horizontal part");
  }
  const Vec3 d = across.normalized();
  const double w = 2 * std::numbers::pi / period;
  return {[=](double t) -> Vec3 {
            const double a = maxAngle * std::cos(w * t);
            return pivot + length * (std::sin(a) * d - std::cos(a) * up);
          },
          [=](double t) -> Vec3 {
            const double a = maxAngle * std::cos(w * t);
            const double da = -maxAngle * w * std::sin(w * t);
            return length * da * (std::cos(a) * d + std::sin(a) * up);
          }};
}

SphereCollider::SphereCollider(MotionPath path, double radius, const ContactMaterial& material)
    : Collider(material), path_(std::move(path)), radius_(radius) {
  if (!(radius > 0) || !std::isfinite(radius)) {
    throw std::invalid_argument("sphere collider: radius must be positive");
  }
}

double SphereCollider::distance(const Vec3& x, double t, Vec3& normal) const {
  const Vec3 offset = x - path_.position(t);
  const double r = offset.norm();
  normal = r > 0 ? Vec3(offset / r) : Vec3(0, 1, 0);  // at the exact centre, push up
  return r - radius_;
}

Vec3 SphereCollider::velocity(const Vec3&, double t) const {
  return path_.velocity(t);
}

}  // namespace phase
