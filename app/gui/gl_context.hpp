// The two ways Sightline gets an OpenGL 3.3 core context. Each is only a context: rendering
// (renderer.hpp, framebuffer.hpp, the ImGui OpenGL3 backend) is identical in both, and always
// goes into an offscreen Framebuffer, so windowed and headless frames are the same bytes.
#pragma once

#include <memory>
#include <string>

struct GLFWwindow;

namespace sightline::gui {

// Headless: EGL on Mesa's surfaceless platform (no X server, no window), no config, no surface.
class EglContext {
 public:
  EglContext();  // creates and makes current; throws std::runtime_error naming the failing call
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

// Windowed: a GLFW window with its own 3.3 core context, current on the calling thread.
class GlfwWindow {
 public:
  GlfwWindow(int width, int height, const std::string& title);  // throws std::runtime_error
  ~GlfwWindow();
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  GLFWwindow* handle() const { return window_; }
  bool should_close() const;
  void framebuffer_size(int& w, int& h) const;
  void swap();

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace sightline::gui
