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

/// Marks the scene's smoke: the particles its emitters made (Particle::bornAt is a time), each
/// with the fraction of its life lived at time t, (t - bornAt) / (expiresAt - bornAt), in
/// [0, 1]; -1 for the others. Sets the sprites' size from the emitters' radius. Call it while
/// the system holds the frame's particles (smoke changes their number as it runs).
void addSmoke(const phase::Scene& scene, double t, Scene& drawn);

/// A particle radius that suits the scene's size: a small fraction of the extent of its
/// points and anchors.
float suitableRadius(const Scene& scene);

/// The box around the points and anchors of a scene, grown by its point radius.
void growBounds(const Scene& scene, Vec3f& lo, Vec3f& hi);

}  // namespace phase::render
