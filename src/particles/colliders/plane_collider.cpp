#include "phase/particles/colliders/plane_collider.hpp"

#include <stdexcept>

namespace phase {

PlaneCollider::PlaneCollider(const Vec3& point, const Vec3& normal, const ContactMaterial& material)
    : Collider(material), point_(point), normal_(normal) {
  if (!(normal.norm() > 0) || !normal.allFinite() || !point.allFinite()) {
    throw std::invalid_argument("plane collider: normal must be finite and non-zero");
  }
  normal_.normalize();
}

double PlaneCollider::distance(const Vec3& x, double, Vec3& normal) const {
  normal = normal_;
  return (x - point_).dot(normal_);
}

}  // namespace phase
