#pragma once
// The adapter between the library and the renderer: what a system's state looks like as plain
// drawable data. A ParticleSystem gives its particles, its springs as lines, and its anchor
// springs as lines to their anchors; any other system is drawn as points, three coordinates
// each (the circle's one point).
#include <span>

#include "phase/particles/physical_system.hpp"
#include "phase/scene/scene.hpp"
#include "scene.hpp"

namespace phase::render {

/// The scene of `system` at state X (X.size() == system.dimension()), its particles drawn with
/// `radius`, or with suitableRadius() when radius <= 0. Pass the first frame's radius on, so
/// that the spheres keep their size while the system moves.
Scene sceneOf(const PhysicalSystem& system, std::span<const double> X, float radius = 0);

/// Adds the scene's colliders, where they are at time t (a sphere may move).
void addColliders(const phase::Scene& scene, double t, Scene& drawn);

/// Marks the scene's smoke: the particles its emitters made, those from index `firstEmitted`
/// on (the particles present at the start, which never expire, keep the first indices; an
/// emitter appends its particles in birth order and expiry keeps the order). Each gets the
/// fraction of its life lived, from its place in that order: births come evenly at the
/// emitters' summed rate, so the k-th newest was born k / rate ago, out of the longest
/// lifetime of the emitters. Sets the sprites' size from the emitters' radius.
void addSmoke(const phase::Scene& scene, std::size_t firstEmitted, Scene& drawn);

/// A particle radius that suits the scene's size: a small fraction of the extent of its
/// points and anchors.
float suitableRadius(const Scene& scene);

/// The box around the points and anchors of a scene, grown by its point radius.
void growBounds(const Scene& scene, Vec3f& lo, Vec3f& hi);

}  // namespace phase::render
