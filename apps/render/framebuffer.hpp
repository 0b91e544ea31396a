#pragma once
// An offscreen render target: a multisampled colour + depth framebuffer object that is
// resolved into a plain one for reading the pixels back as bytes.
#include <cstdint>
#include <vector>

#include "gl.hpp"

namespace phase::render {

/// Pixels in rows from the top, 3 bytes (RGB) each.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

class Framebuffer {
 public:
  /// width, height >= 1; samples 1 (none) or more for antialiasing (clamped to the maximum).
  /// halfFloat: colour in 16-bit floats instead of bytes, for smoke: hundreds of faint
  /// sprites blended in 8 bits lose a part of a level each (llvmpipe does not round them).
  Framebuffer(int width, int height, int samples = 4, bool halfFloat = false);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  /// Makes it the target of drawing.
  void bind() const;
  /// Resolves the samples and reads the pixels, top row first.
  Image read() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void release();
  int width_, height_;
  GLuint drawFbo_ = 0, resolveFbo_ = 0;
  GLuint colorRbo_ = 0, depthRbo_ = 0, resolveRbo_ = 0;
};

}  // namespace phase::render
