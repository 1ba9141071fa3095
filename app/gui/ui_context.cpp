#include "app/gui/ui_context.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <cfloat>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace sightline::gui {

namespace {

void apply_style() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0;
  s.WindowBorderSize = 0;
  s.FrameRounding = 3;
  s.GrabRounding = 3;
  s.WindowPadding = ImVec2(8, 6);
  s.ItemSpacing = ImVec2(6, 4);
  // Panels are transparent: their background is a glClear (llvmpipe fills a clear far faster
  // than ImGui's textured quads; see docs/gui.md, benchmarks).
  s.Colors[ImGuiCol_WindowBg] = ImVec4(0, 0, 0, 0);
  s.Colors[ImGuiCol_Header] = ImVec4(0.20f, 0.30f, 0.45f, 1.0f);
}

}  // namespace

UiContext::UiContext(GLFWwindow* window, float font_px, const char* font_path) : windowed_(window != nullptr) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // fixed layout; nothing to remember between runs
  io.LogFilename = nullptr;
  apply_style();
  // No silent fallback: another font would change every layout and every golden image.
  if (!std::filesystem::exists(font_path) || !io.Fonts->AddFontFromFileTTF(font_path, font_px)) {
    ImGui::DestroyContext();
    throw std::runtime_error(fmt::format("cannot load the GUI font {} (Debian package fonts-dejavu-core)", font_path));
  }
  if (window) ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

UiContext::~UiContext() {
  ImGui_ImplOpenGL3_Shutdown();
  if (windowed_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void UiContext::new_frame(int fb_w, int fb_h, double fixed_dt, bool park_mouse, const Pointer* pointer) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  if (windowed_) ImGui_ImplGlfw_NewFrame();
  io.DisplaySize = ImVec2(float(fb_w), float(fb_h));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  if (fixed_dt > 0) io.DeltaTime = float(fixed_dt);
  if (pointer) {  // pre-1.87 input API: the state is written straight into io
    io.MousePos = ImVec2(pointer->x, pointer->y);
    for (bool& b : io.MouseDown) b = false;
    io.MouseDown[0] = pointer->left;
    io.MouseDown[1] = pointer->right;
    io.MouseWheel = pointer->wheel;
  } else if (park_mouse || !windowed_) {
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
    for (bool& b : io.MouseDown) b = false;
  }
  ImGui::NewFrame();
}

}  // namespace sightline::gui
