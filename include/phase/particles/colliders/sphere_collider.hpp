#pragma once
#include <functional>

#include "phase/particles/collider.hpp"

namespace phase {

/// A prescribed path for a moving collider: where its centre is, and how fast it moves, at t.
struct MotionPath {
  std::function<Vec3(double t)> position;
  std::function<Vec3(double t)> velocity;

  /// At rest at `center`.
  static MotionPath fixed(const Vec3& center);
  /// center + amplitude * sin(2 pi t / period + phase): back and forth along a line.
  static MotionPath oscillate(const Vec3& center, const Vec3& amplitude, double period,
                              double phase = 0);
  /// A pendulum-like swing about `pivot` at distance `length`, in the vertical plane that holds
  /// the horizontal unit `direction`: angle(t) = maxAngle cos(2 pi t / period) from the downward
  /// vertical, so it starts at the far end of its arc (the course's swinging ball). Radians.
  static MotionPath swing(const Vec3& pivot, double length, double maxAngle, double period,
                          const Vec3& direction = Vec3(1, 0, 0));
};

/// A solid ball of radius r whose centre follows a MotionPath.
class SphereCollider final : public Collider {
 public:
  SphereCollider(MotionPath path, double radius, const ContactMaterial& material = {});
  double distance(const Vec3& x, double t, Vec3& normal) const override;
  Vec3 velocity(const Vec3& x, double t) const override;
  std::string_view name() const override { return "sphere"; }
  Vec3 center(double t) const { return path_.position(t); }
  double radius() const { return radius_; }

 private:
  MotionPath path_;
  double radius_;
};

}  // namespace phase
