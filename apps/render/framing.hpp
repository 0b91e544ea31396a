#pragma once
// Where a render's camera starts: the scene file's [camera] when it has one, else a camera
// that frames what the scene holds at the start (its particles, colliders and emitters), not
// the path every particle will take.
#include "camera.hpp"
#include "phase/scene/scene.hpp"
#include "scene.hpp"

namespace phase::render {

/// The orbit camera at `position` looking at `target` with a vertical field of view of `fov`
/// degrees. A position straight above or below the target is tilted to 89 degrees.
OrbitCamera lookAt(const Vec3f& position, const Vec3f& target, float fov);

/// The box around the scene's objects at the start: `first` (its drawable data at t = 0:
/// particles, anchors, colliders; a plane by its point only, its square being much larger),
/// and each emitter's birth ball with where its particles head, velocity * lifetime away. A
/// scene without colliders, emitters or a cloth (a string, a pendulum) swings below its pins:
/// the box is extended down by its size, and up by a quarter of it. A system that is not made of
/// particles (the circle) turns about the origin: its box is the cube around the origin that holds
/// its start. An empty box is a 2 m box above the origin.
void startBounds(const phase::Scene& scene, const Scene& first, Vec3f& lo, Vec3f& hi);

/// The scene's [camera], or one that frames startBounds from the given angles (degrees).
OrbitCamera startCamera(const phase::Scene& scene, const Scene& first, float azimuth,
                        float elevation);

}  // namespace phase::render
