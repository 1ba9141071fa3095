#include <GLFW/glfw3.h>

#include <stdexcept>

#include "app/gui/gl_context.hpp"
#include "app/gui/pin_libraries.hpp"

namespace sightline::gui {

namespace {
const char* last_glfw_error() {
  const char* text = nullptr;
  glfwGetError(&text);
  return text ? text : "unknown error";
}
}  // namespace

GlfwWindow::GlfwWindow(int width, int height, const std::string& title) {
  if (!glfwInit()) throw std::runtime_error(std::string("cannot open a window (") + last_glfw_error() + "); use --headless to render without one");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string err = last_glfw_error();
    glfwTerminate();
    throw std::runtime_error("glfwCreateWindow (OpenGL 3.3 core) failed: " + err);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
#ifdef SIGHTLINE_SANITIZER_BUILD
  pin_loaded_libraries("");  // GLX's DRI driver and GLFW's X11 helpers, loaded by now
#endif
}

GlfwWindow::~GlfwWindow() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool GlfwWindow::should_close() const { return glfwWindowShouldClose(window_); }
void GlfwWindow::framebuffer_size(int& w, int& h) const { glfwGetFramebufferSize(window_, &w, &h); }
void GlfwWindow::swap() { glfwSwapBuffers(window_); }

}  // namespace sightline::gui
