#include "system_scene.hpp"

#include <algorithm>
#include <limits>

#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/particle_system.hpp"

namespace phase::render {
namespace {

Vec3f toFloat(const Vec3& v) {
  return v.cast<float>();
}

// AnchorSpring does not say which particle it holds (and the library gets no accessor for the
// sake of drawing), so its line joins the anchor to the nearest particle.
std::uint32_t nearestParticle(const std::vector<Vec3f>& points, const Vec3f& anchor) {
  std::uint32_t best = 0;
  float bestDistance = std::numeric_limits<float>::infinity();
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const float d = (points[i] - anchor).squaredNorm();
    if (d < bestDistance) bestDistance = d, best = i;
  }
  return best;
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
  for (const auto& force : particles->forces()) {
    if (const auto* springs = dynamic_cast<const Springs*>(force.get())) {
      for (const Spring& s : springs->springs())
        scene.lines.push_back({s.i, s.j});
    } else if (const auto* anchor = dynamic_cast<const AnchorSpring*>(force.get())) {
      if (scene.points.empty()) continue;
      const auto index = static_cast<std::uint32_t>(scene.points.size() + scene.anchors.size());
      scene.anchors.push_back(toFloat(anchor->anchor()));
      scene.lines.push_back({nearestParticle(scene.points, scene.anchors.back()), index});
    }
  }
  scene.pointRadius = radius > 0 ? radius : suitableRadius(scene);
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

}  // namespace phase::render
