#pragma once
// Draws a Scene with OpenGL 3.3 core into whatever framebuffer is bound: particles as
// instanced shaded spheres, springs as lines, triangles as a lit two-sided mesh, colliders.
// Needs a current OpenGL 3.3 core context for its whole life.
#include <memory>

#include "camera.hpp"
#include "scene.hpp"

namespace phase::render {

/// A rectangle of the framebuffer in pixels, from its lower-left corner (OpenGL's convention).
struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;
};

class Renderer {
 public:
  /// Compiles the shaders and creates the buffers; throws std::runtime_error on failure.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Clears the bound framebuffer's width x height viewport and draws the scene.
  void draw(const Scene& scene, const OrbitCamera& camera, int width, int height) {
    draw(scene, camera, Viewport{0, 0, width, height});
  }
  /// Draws into `viewport` only, after clearing the whole framebuffer (the viewer keeps the
  /// strip beside it for its panel).
  void draw(const Scene& scene, const OrbitCamera& camera, const Viewport& viewport);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phase::render
