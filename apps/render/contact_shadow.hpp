#pragma once
// A soft contact shadow on a ground plane: every solid thing above it (particles, the cloth's
// vertices, sphere colliders) leaves a blurred blob straight below it, wider and fainter the
// higher it hovers. The blobs are summed into a small texture over the plane (saturating, so
// a cloth's overlapping blobs make one even shadow, not a darker patch per vertex) and the
// plane is darkened by it. Plain data here, no OpenGL.
#include <Eigen/Core>
#include <vector>

#include "scene.hpp"

namespace phase::render {

/// The square a plane collider is drawn as: centre, unit normal, and two unit axes in it.
struct PlaneFrame {
  Vec3f center, normal, u, v;
  float half = 1;  ///< half the side, m

  explicit PlaneFrame(const PlaneCollider& plane);
  /// `p` in the square's coordinates: (-1, -1) to (1, 1) across it.
  Eigen::Vector2f local(const Vec3f& p) const;
};

/// One blob in a plane's coordinates: its centre and radius (in units of half the square's
/// side) and its occlusion at the centre (summed with the others, 1 is full shadow).
struct ShadowBlob {
  Eigen::Vector2f center = Eigen::Vector2f::Zero();
  float radius = 0;
  float strength = 0;
};

/// The blobs the scene's solid things cast on `plane`; things below it cast none, nor does
/// smoke. Each blob's integral is the object's area seen from below (a sphere's disc, a
/// cloth vertex's share of the cloth), so the blobs of a cloth sum to about 1 under it at any
/// height, and a height attenuation 1 / (1 + h / 1 m) makes a high object's shadow lighter.
std::vector<ShadowBlob> shadowBlobs(const Scene& scene, const PlaneCollider& plane);

/// The blobs' summed occlusion at `at` (plane coordinates), as the texture holds it.
float occlusionAt(const std::vector<ShadowBlob>& blobs, const Eigen::Vector2f& at);

}  // namespace phase::render
