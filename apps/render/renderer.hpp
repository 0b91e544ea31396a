#pragma once
// Draws a Scene with OpenGL 3.3 core into whatever framebuffer is bound: particles as
// instanced shaded spheres, springs as lines, triangles as a lit two-sided mesh, colliders.
// Needs a current OpenGL 3.3 core context for its whole life.
#include <memory>

#include "camera.hpp"
#include "scene.hpp"

namespace phase::render {

class Renderer {
 public:
  /// Compiles the shaders and creates the buffers; throws std::runtime_error on failure.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Clears the bound framebuffer's width x height viewport and draws the scene.
  void draw(const Scene& scene, const OrbitCamera& camera, int width, int height);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phase::render
