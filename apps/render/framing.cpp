#include "framing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "system_scene.hpp"

namespace phase::render {
namespace {

constexpr float kDegree = 3.14159265358979f / 180;

}  // namespace

OrbitCamera lookAt(const Vec3f& position, const Vec3f& target, float fov) {
  const Vec3f d = position - target;
  OrbitCamera camera;
  camera.target = target;
  camera.distance = d.norm();
  camera.elevation = std::clamp(std::asin(d.y() / camera.distance) / kDegree, -89.0f, 89.0f);
  camera.azimuth = std::atan2(d.x(), d.z()) / kDegree;
  camera.fovY = fov;
  return camera;
}

void startBounds(const phase::Scene& scene, const Scene& first, Vec3f& lo, Vec3f& hi) {
  lo = Vec3f::Constant(std::numeric_limits<float>::infinity());
  hi = -lo;
  growBounds(first, lo, hi);
  for (const auto& sphere : first.spheres) {
    lo = lo.cwiseMin(sphere.center - Vec3f::Constant(sphere.radius));
    hi = hi.cwiseMax(sphere.center + Vec3f::Constant(sphere.radius));
  }
  for (const auto& plane : first.planes) {
    lo = lo.cwiseMin(plane.point);
    hi = hi.cwiseMax(plane.point);
  }
  if (scene.particles == nullptr) {
    // Not a particle system: the circle, which turns about the origin.
    for (const auto& p : first.points) {
      lo = lo.cwiseMin(Vec3f::Constant(-p.norm()));
      hi = hi.cwiseMax(Vec3f::Constant(p.norm()));
    }
  }
  for (const Emitter& e : scene.emitters) {
    const EmitterOptions& o = e.options();
    const Vec3f p = o.position.cast<float>(), r = Vec3f::Constant(static_cast<float>(o.radius));
    const Vec3f reach = p + (o.velocity * o.lifetime).cast<float>();
    lo = lo.cwiseMin(p - r).cwiseMin(reach);
    hi = hi.cwiseMax(p + r).cwiseMax(reach);
  }
  if (!(lo.x() <= hi.x())) {
    lo = Vec3f(-1, 0, -1);
    hi = Vec3f(1, 2, 1);
  } else if (scene.particles && scene.colliders.empty() && scene.emitters.empty() &&
             first.triangles.empty()) {
    const float size = (hi - lo).maxCoeff();
    lo.y() -= size;
    hi.y() += 0.25f * size;  // room above its pins too, for a chain that swings up
  }
}

OrbitCamera startCamera(const phase::Scene& scene, const Scene& first, float azimuth,
                        float elevation) {
  if (scene.camera) {
    return lookAt(scene.camera->position.cast<float>(), scene.camera->target.cast<float>(),
                  static_cast<float>(scene.camera->fov));
  }
  Vec3f lo, hi;
  startBounds(scene, first, lo, hi);
  return frameBox(lo, hi, azimuth, elevation);
}

}  // namespace phase::render
