#include "offscreen_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <stdexcept>
#include <string>

#include "gl.hpp"

namespace phase::render {

struct OffscreenContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("no offscreen OpenGL context: " + what + " (EGL error 0x" + [] {
    char hex[16];
    std::snprintf(hex, sizeof hex, "%04x", eglGetError());
    return std::string(hex);
  }() + ")");
}

}  // namespace

OffscreenContext::OffscreenContext() : impl_(std::make_unique<Impl>()) {
  // Mesa's surfaceless platform needs neither a display server nor a GPU device.
  const auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (getPlatformDisplay == nullptr) fail("EGL has no eglGetPlatformDisplayEXT");
  impl_->display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (impl_->display == EGL_NO_DISPLAY) fail("no EGL surfaceless display (is Mesa installed?)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(impl_->display, &major, &minor)) fail("eglInitialize failed");
  if (!eglBindAPI(EGL_OPENGL_API)) fail("EGL cannot bind desktop OpenGL");
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               3,
                               EGL_CONTEXT_MINOR_VERSION,
                               3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  // EGL_KHR_no_config_context: rendering goes to a framebuffer object, so no config is needed.
  impl_->context = eglCreateContext(impl_->display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (impl_->context == EGL_NO_CONTEXT) fail("no OpenGL 3.3 core context");
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context)) {
    eglDestroyContext(impl_->display, impl_->context);
    fail("cannot make the context current without a surface");
  }
}

OffscreenContext::~OffscreenContext() {
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(impl_->display, impl_->context);
  eglReleaseThread();
  // No eglTerminate: it unloads Mesa's driver, whose allocations LeakSanitizer then reports
  // from an unknown (unloaded) module that no suppression can name. The display is released
  // when the process ends.
}

const char* OffscreenContext::rendererName() const {
  return reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

}  // namespace phase::render
