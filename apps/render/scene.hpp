#pragma once
// What the renderer draws: plain data, no simulation types. An adapter (system_scene.hpp)
// extracts it from a system's state, so the renderer never sees the library.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace phase::render {

using Vec3f = Eigen::Vector3f;

struct SphereCollider {
  Vec3f center = Vec3f::Zero();
  float radius = 1;
};

/// The plane through `point` with normal `normal`; drawn as a square of side `extent`.
struct PlaneCollider {
  Vec3f point = Vec3f::Zero();
  Vec3f normal = Vec3f::UnitY();
  float extent = 10;
};

/// A soft camera-facing disc: a smoke particle as drawn, or any other translucent blob.
struct Sprite {
  Vec3f center = Vec3f::Zero();
  float radius = 0;  ///< m, half the side of the square it is drawn on
  Vec3f color = Vec3f::Zero();
  float opacity = 0;  ///< the alpha at its centre, falling smoothly to 0 at `radius`
};

struct Scene {
  /// Particles: drawn as spheres of radius pointRadius.
  std::vector<Vec3f> points;
  /// One flag per point (or empty): pinned points are drawn in another colour.
  std::vector<std::uint8_t> pinned;
  /// The point drawn highlighted (the one being dragged), or -1.
  int highlighted = -1;
  float pointRadius = 0.05f;
  /// Per point (or empty): for a smoke particle (one an emitter made), the fraction of its
  /// life lived, in [0, 1]; negative for a solid particle. Smoke is drawn as soft sprites.
  std::vector<float> smokeAge;
  /// Radius (m) of a newborn smoke sprite; it grows as the particle ages.
  float smokeRadius = 0.1f;
  /// Whether the particles of a mesh (cloth) get a dot each; without, only the pinned ones
  /// get a small marker, so that the shading of the surface shows.
  bool showMeshParticles = false;
  /// Sprites besides the smoke's, sorted and blended with them.
  std::vector<Sprite> sprites;
  /// Vertices that are not particles but end lines: spring anchors, the mouse cursor.
  std::vector<Vec3f> anchors;
  /// Segments between vertices, indexed over points followed by anchors.
  std::vector<std::array<std::uint32_t, 2>> lines;
  /// Triangles over points (cloth), drawn as a lit two-sided mesh.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<SphereCollider> spheres;
  std::vector<PlaneCollider> planes;
};

}  // namespace phase::render
