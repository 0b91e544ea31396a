#pragma once
// Smoke as soft camera-facing sprites: how a smoke particle looks at each age, and the order
// in which the sprites are blended. Plain data, no OpenGL, so that it is tested directly.
#include <Eigen/Core>
#include <vector>

#include "scene.hpp"

namespace phase::render {

/// A smoke particle's sprite at `age` (fraction of its life lived, clamped to [0, 1]): it
/// fades in over the first 20% of its life, then out as 1 - age, grows to 2.5 times
/// `radius` and turns from a darker to a lighter grey, as a plume thins out.
Sprite smokeSprite(const Vec3f& center, float age, float radius);

/// The sprites of the scene's smoke particles (those with smokeAge >= 0), then its own.
std::vector<Sprite> smokeSprites(const Scene& scene);

/// Sorts the sprites back to front along the view direction of `view` (a world-to-camera
/// matrix looking down -z), so that "over" blending composes them in the right order.
void sortBackToFront(std::vector<Sprite>& sprites, const Eigen::Matrix4f& view);

}  // namespace phase::render
