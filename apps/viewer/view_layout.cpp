#include "view_layout.hpp"

#include <algorithm>
#include <limits>

#include "system_scene.hpp"

namespace phase::viewer {
namespace {

constexpr float kPanelWidth = 340;

/// The box the camera first frames: the particles, anchors and colliders (a plane counts by
/// its point only: its drawn square is much larger than the scene).
void initialBounds(const render::Scene& s, bool hasColliders, render::Vec3f& lo,
                   render::Vec3f& hi) {
  render::growBounds(s, lo, hi);
  for (const auto& sphere : s.spheres) {
    lo = lo.cwiseMin(sphere.center - render::Vec3f::Constant(sphere.radius));
    hi = hi.cwiseMax(sphere.center + render::Vec3f::Constant(sphere.radius));
  }
  for (const auto& plane : s.planes) {
    lo = lo.cwiseMin(plane.point);
    hi = hi.cwiseMax(plane.point);
  }
  if (!(lo.x() <= hi.x())) {  // nothing yet (smoke starts empty): a 2 m box above the origin
    lo = render::Vec3f(-1, 0, -1);
    hi = render::Vec3f(1, 2, 1);
  } else if (!hasColliders) {
    // A free system (the String demo) swings below its pins: leave room for the motion.
    lo.y() -= (hi - lo).maxCoeff();
  }
}

}  // namespace

float panelWidth(int windowWidth) {
  return std::min(kPanelWidth, 0.5f * static_cast<float>(windowWidth));
}

render::OrbitCamera initialCamera(const Scene& scene, std::span<const double> X) {
  render::Scene first = render::sceneOf(*scene.system, X);
  render::addColliders(scene, 0, first);
  render::Vec3f lo = render::Vec3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
  initialBounds(first, !scene.colliders.empty(), lo, hi);
  return render::frameBox(lo, hi, 20, 15);
}

Eigen::Vector2f windowPosition(const render::OrbitCamera& camera, const render::Vec3f& p,
                               int windowWidth, int windowHeight) {
  const float panel = panelWidth(windowWidth);
  const Eigen::Vector3f s = camera.toScreen(p, windowWidth - static_cast<int>(panel), windowHeight);
  return {s.x() + panel, s.y()};
}

}  // namespace phase::viewer
