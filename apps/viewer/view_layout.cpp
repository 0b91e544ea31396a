#include "view_layout.hpp"

#include <algorithm>
#include <limits>

#include "framing.hpp"
#include "system_scene.hpp"

namespace phase::viewer {
namespace {

constexpr float kPanelWidth = 340;

}  // namespace

float panelWidth(int windowWidth) {
  return std::min(kPanelWidth, 0.5f * static_cast<float>(windowWidth));
}

render::OrbitCamera initialCamera(const Scene& scene, std::span<const double> X) {
  // The same start as `phase render`'s: the scene file's [camera], else its objects framed.
  render::Scene first = render::sceneOf(*scene.system, X);
  render::addColliders(scene, 0, first);
  return render::startCamera(scene, first, 20, 15);
}

Eigen::Vector2f windowPosition(const render::OrbitCamera& camera, const render::Vec3f& p,
                               int windowWidth, int windowHeight) {
  const float panel = panelWidth(windowWidth);
  const Eigen::Vector3f s = camera.toScreen(p, windowWidth - static_cast<int>(panel), windowHeight);
  return {s.x() + panel, s.y()};
}

}  // namespace phase::viewer
