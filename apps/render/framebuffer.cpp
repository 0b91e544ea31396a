#include "framebuffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace phase::render {

Framebuffer::Framebuffer(int width, int height, int samples, bool halfFloat)
    : width_(width), height_(height) {
  if (width < 1 || height < 1) throw std::invalid_argument("framebuffer size must be positive");
  GLint maxSamples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
  samples = std::clamp(samples, 1, std::max(1, static_cast<int>(maxSamples)));
  const GLenum format = halfFloat ? GL_RGBA16F : GL_RGBA8;

  glGenRenderbuffers(1, &colorRbo_);
  glBindRenderbuffer(GL_RENDERBUFFER, colorRbo_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
  glGenRenderbuffers(1, &depthRbo_);
  glBindRenderbuffer(GL_RENDERBUFFER, depthRbo_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
  glGenFramebuffers(1, &drawFbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, drawFbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colorRbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthRbo_);
  const GLenum drawStatus = glCheckFramebufferStatus(GL_FRAMEBUFFER);

  glGenRenderbuffers(1, &resolveRbo_);
  glBindRenderbuffer(GL_RENDERBUFFER, resolveRbo_);
  glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  glGenFramebuffers(1, &resolveFbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, resolveFbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolveRbo_);
  const GLenum resolveStatus = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (drawStatus != GL_FRAMEBUFFER_COMPLETE || resolveStatus != GL_FRAMEBUFFER_COMPLETE) {
    release();
    throw std::runtime_error("cannot create an offscreen framebuffer");
  }
  bind();
}

Framebuffer::~Framebuffer() {
  release();
}

void Framebuffer::release() {
  glDeleteFramebuffers(1, &drawFbo_);
  glDeleteFramebuffers(1, &resolveFbo_);
  glDeleteRenderbuffers(1, &colorRbo_);
  glDeleteRenderbuffers(1, &depthRbo_);
  glDeleteRenderbuffers(1, &resolveRbo_);
  drawFbo_ = resolveFbo_ = colorRbo_ = depthRbo_ = resolveRbo_ = 0;
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, drawFbo_);
}

Image Framebuffer::read() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolveFbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolveFbo_);
  Image image{width_, height_, {}};
  const auto row = static_cast<std::size_t>(width_) * 3;
  std::vector<std::uint8_t> bottomUp(row * static_cast<std::size_t>(height_));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, bottomUp.data());
  // OpenGL's rows start at the bottom; images and video start at the top.
  image.rgb.resize(bottomUp.size());
  for (int y = 0; y < height_; ++y) {
    std::memcpy(image.rgb.data() + static_cast<std::size_t>(y) * row,
                bottomUp.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  }
  bind();
  return image;
}

}  // namespace phase::render
