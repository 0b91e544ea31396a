#include "smoke.hpp"

#include <algorithm>
#include <cmath>

namespace phase::render {
namespace {

// One sprite alone is faint; a plume's hundreds overlap into a dense column near the source.
constexpr float kPeakOpacity = 0.14f;
constexpr float kFadeIn = 0.2f;  // of the life: the thick source would be one dark blob
const Vec3f kYoungSmoke(0.42f, 0.44f, 0.48f);
const Vec3f kOldSmoke(0.66f, 0.68f, 0.72f);

}  // namespace

Sprite smokeSprite(const Vec3f& center, float age, float radius) {
  const float a = std::clamp(age, 0.0f, 1.0f);
  const float fadeIn = std::min(a / kFadeIn, 1.0f);
  Sprite s;
  s.center = center;
  s.radius = radius * (1 + 1.5f * a);
  s.color = kYoungSmoke + a * (kOldSmoke - kYoungSmoke);
  s.opacity = kPeakOpacity * fadeIn * (1 - a);
  return s;
}

std::vector<Sprite> smokeSprites(const Scene& scene) {
  std::vector<Sprite> sprites;
  const std::size_t n = std::min(scene.points.size(), scene.smokeAge.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (scene.smokeAge[i] >= 0)
      sprites.push_back(smokeSprite(scene.points[i], scene.smokeAge[i], scene.smokeRadius));
  }
  sprites.insert(sprites.end(), scene.sprites.begin(), scene.sprites.end());
  return sprites;
}

void sortBackToFront(std::vector<Sprite>& sprites, const Eigen::Matrix4f& view) {
  // The camera looks down -z: the most negative view-space z is the farthest.
  const Eigen::RowVector3f depthRow = view.block<1, 3>(2, 0);
  std::stable_sort(sprites.begin(), sprites.end(), [&](const Sprite& a, const Sprite& b) {
    return depthRow.dot(a.center) < depthRow.dot(b.center);
  });
}

}  // namespace phase::render
