#include "app/gui/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "app/gui/pin_libraries.hpp"

namespace sightline::gui {

namespace {

std::runtime_error egl_error(const char* what) {
  char buf[32];
  std::snprintf(buf, sizeof buf, " (EGL error 0x%04x)", unsigned(eglGetError()));
  return std::runtime_error(std::string("headless rendering: ") + what + buf);
}

}  // namespace

EglContext::EglContext() {
  EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw egl_error("eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) throw egl_error("eglInitialize");
  display_ = display;
#ifdef SIGHTLINE_SANITIZER_BUILD
  pin_loaded_libraries("_dri.so");
#endif
  if (!eglBindAPI(EGL_OPENGL_API)) throw egl_error("eglBindAPI(EGL_OPENGL_API)");
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
  EGLContext ctx = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (ctx == EGL_NO_CONTEXT) throw egl_error("eglCreateContext(3.3 core, EGL_NO_CONFIG_KHR)");
  context_ = ctx;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) throw egl_error("eglMakeCurrent");
}

EglContext::~EglContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    eglTerminate(display_);
    eglReleaseThread();
  }
}

}  // namespace sightline::gui
