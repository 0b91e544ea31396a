#include "system_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "phase/particles/colliders/plane_collider.hpp"
#include "phase/particles/colliders/sphere_collider.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/particle_system.hpp"

namespace phase::render {
namespace {

Vec3f toFloat(const Vec3& v) {
  return v.cast<float>();
}

}  // namespace

Scene sceneOf(const PhysicalSystem& system, std::span<const double> X, float radius) {
  Scene scene;
  const auto* particles = dynamic_cast<const ParticleSystem*>(&system);
  if (particles == nullptr) {
    for (std::size_t i = 0; i + 3 <= X.size(); i += 3)
      scene.points.emplace_back(static_cast<float>(X[i]), static_cast<float>(X[i + 1]),
                                static_cast<float>(X[i + 2]));
    scene.pointRadius = radius > 0 ? radius : suitableRadius(scene);
    return scene;
  }
  const ParticleState state(X, particles->masses());
  for (std::size_t i = 0; i < particles->particleCount(); ++i) {
    scene.points.push_back(toFloat(state.position(i)));
    scene.pinned.push_back(particles->pinned(i) ? 1 : 0);
  }
  // A cloth is drawn as its mesh; its thousands of springs as lines would only hide it.
  for (const Triangle& t : particles->triangles())
    scene.triangles.push_back({t[0], t[1], t[2]});
  const bool mesh = !scene.triangles.empty();
  for (const auto& force : particles->forces()) {
    if (const auto* springs = dynamic_cast<const Springs*>(force.get())) {
      if (mesh) continue;
      for (const Spring& s : springs->springs())
        scene.lines.push_back({s.i, s.j});
    } else if (const auto* anchor = dynamic_cast<const AnchorSpring*>(force.get())) {
      if (!anchor->attached()) continue;
      const auto index = static_cast<std::uint32_t>(scene.points.size() + scene.anchors.size());
      scene.anchors.push_back(toFloat(anchor->anchor()));
      scene.lines.push_back({static_cast<std::uint32_t>(anchor->particle()), index});
    }
  }
  scene.pointRadius = radius > 0 ? radius : suitableRadius(scene) * (mesh ? 0.25f : 1.0f);
  return scene;
}

float suitableRadius(const Scene& scene) {
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
  for (const auto* list : {&scene.points, &scene.anchors}) {
    for (const auto& p : *list) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const float extent = lo.x() <= hi.x() ? (hi - lo).norm() : 0;
  return 0.03f * std::max(extent, 1.0f);
}

void growBounds(const Scene& scene, Vec3f& lo, Vec3f& hi) {
  const Vec3f r = Vec3f::Constant(scene.pointRadius);
  for (const auto* list : {&scene.points, &scene.anchors}) {
    for (const auto& p : *list) {
      lo = lo.cwiseMin(p - r);
      hi = hi.cwiseMax(p + r);
    }
  }
}

void addColliders(const phase::Scene& scene, double t, Scene& drawn) {
  for (const auto& collider : scene.colliders.all()) {
    if (const auto* sphere = dynamic_cast<const phase::SphereCollider*>(collider.get())) {
      drawn.spheres.push_back({toFloat(sphere->center(t)), static_cast<float>(sphere->radius())});
    } else if (const auto* plane = dynamic_cast<const phase::PlaneCollider*>(collider.get())) {
      drawn.planes.push_back({toFloat(plane->point()), toFloat(plane->normal()), 4.0f});
    }
  }
}

void addSmoke(const phase::Scene& scene, double t, Scene& drawn) {
  const ParticleSystem* particles = scene.particles;
  if (scene.emitters.empty() || particles == nullptr) return;
  const std::size_t n = std::min(particles->particleCount(), drawn.points.size());
  double radius = 0;
  for (const Emitter& e : scene.emitters)
    radius = std::max(radius, e.options().radius);
  drawn.smokeRadius = static_cast<float>(std::max(2 * radius, 0.05));
  drawn.smokeAge.assign(drawn.points.size(), -1);
  for (std::size_t i = 0; i < n; ++i) {
    const Particle p = particles->particle(i);
    if (std::isnan(p.bornAt)) continue;  // not emitted: drawn as a particle
    const double life = p.expiresAt - p.bornAt;
    const double age = life > 0 && std::isfinite(life) ? (t - p.bornAt) / life : 0;
    drawn.smokeAge[i] = static_cast<float>(std::clamp(age, 0.0, 1.0));
  }
}

}  // namespace phase::render
