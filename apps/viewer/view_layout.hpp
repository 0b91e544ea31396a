#pragma once
// Where things are in the viewer's window: the control panel down the left, the 3-D view right
// of it, and the camera the view starts with. Shared by the window and the tests that drive it
// with a mouse, so both place a particle on the same pixel.
#include <Eigen/Core>
#include <span>

#include "camera.hpp"
#include "phase/scene/scene.hpp"

namespace phase::viewer {

/// The panel's width in window coordinates: 340, or half of a narrower window.
float panelWidth(int windowWidth);

/// The camera the view starts with: the scene's [camera], else one that frames `scene` in
/// state X at the start (render::startCamera).
render::OrbitCamera initialCamera(const Scene& scene, std::span<const double> X);

/// Where world point p is drawn in a window of windowWidth x windowHeight, in window coordinates
/// (x right, y down from the top-left corner, as GLFW's cursor and X's pointer are).
Eigen::Vector2f windowPosition(const render::OrbitCamera& camera, const render::Vec3f& p,
                               int windowWidth, int windowHeight);

}  // namespace phase::viewer
