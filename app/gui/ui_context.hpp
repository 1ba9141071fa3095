// The ImGui side of the platform: context, style, font, and the backends (OpenGL3 always, GLFW
// when windowed). Nothing else in the GUI calls a backend, so headless and windowed frames
// share every line but this glue. GUI thread only.
#pragma once

struct GLFWwindow;

namespace sightline::gui {

// ImGui context, DejaVu Sans font, OpenGL3 renderer backend and, when windowed, the GLFW
// platform backend. Headless frames get a fixed time step and no mouse.
class UiContext {
 public:
  // The GUI's font (Debian package fonts-dejavu-core).
  static constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  // window == nullptr: headless. Throws std::runtime_error if the font cannot be loaded (no
  // silent fallback: another font changes every layout and every golden image).
  UiContext(GLFWwindow* window, float font_px, const char* font_path = kFontPath);
  ~UiContext();
  UiContext(const UiContext&) = delete;
  UiContext& operator=(const UiContext&) = delete;

  // Synthetic pointer input for headless tests.
  struct Pointer {
    float x = 0, y = 0;
    bool left = false, right = false;
    float wheel = 0;
  };

  // Starts a frame of fb_w x fb_h pixels. fixed_dt > 0: use it as the frame time (headless);
  // park_mouse: keep the pointer off-screen (tests under Xvfb, screenshots), unless `pointer`
  // gives one.
  void new_frame(int fb_w, int fb_h, double fixed_dt, bool park_mouse, const Pointer* pointer = nullptr);

 private:
  bool windowed_;
};

}  // namespace sightline::gui
