#pragma once
// The contact shadow of one plane as a texture: the blobs of contact_shadow.hpp summed into a
// square one-channel texture over the plane, read by the ground shader. Needs a current
// OpenGL 3.3 core context for its whole life.
#include <vector>

#include "contact_shadow.hpp"
#include "gl.hpp"
#include "shader_program.hpp"

namespace phase::render {

class ShadowMap {
 public:
  /// Throws std::runtime_error when the texture cannot be a render target.
  explicit ShadowMap(int size = 256);
  ~ShadowMap();
  ShadowMap(const ShadowMap&) = delete;
  ShadowMap& operator=(const ShadowMap&) = delete;

  /// Clears the texture and sums `blobs` into it. Leaves the framebuffer binding, the
  /// viewport and the depth test as they were, and blending off.
  void render(const std::vector<ShadowBlob>& blobs);
  /// Binds the texture to texture unit 0.
  void bindTexture() const;

 private:
  int size_;
  GLuint texture_ = 0, fbo_ = 0, vao_ = 0, corners_ = 0, instances_ = 0;
  ShaderProgram program_;
  std::vector<float> data_;
};

}  // namespace phase::render
