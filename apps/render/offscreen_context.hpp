#pragma once
// An OpenGL 3.3 core context with no window and no display: EGL on Mesa's surfaceless
// platform (llvmpipe, the software rasteriser, when there is no GPU). Rendering goes into a
// Framebuffer.
#include <memory>

namespace phase::render {

class OffscreenContext {
 public:
  /// Creates the context and makes it current on this thread; throws std::runtime_error
  /// saying why when EGL or an OpenGL 3.3 core context is not available.
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const char* rendererName() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phase::render
