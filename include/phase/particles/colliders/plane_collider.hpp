#pragma once
#include "phase/particles/collider.hpp"

namespace phase {

/// The half-space behind a plane through `point` with outward `normal` (the ground: point at
/// the origin, normal +y).
class PlaneCollider final : public Collider {
 public:
  /// normal need not be unit length but must not be zero.
  PlaneCollider(const Vec3& point, const Vec3& normal, const ContactMaterial& material = {});
  double distance(const Vec3& x, double t, Vec3& normal) const override;
  std::string_view name() const override { return "plane"; }
  const Vec3& point() const { return point_; }
  const Vec3& normal() const { return normal_; }

 private:
  Vec3 point_;
  Vec3 normal_;
};

}  // namespace phase
