// The Sightline GUI: the panels (controls, plots, status line, regularity banner) around the
// 3D viewport, over any VehicleLink. UiContext owns the ImGui context and its backends;
// GuiApp lays out one frame and renders it (scene, then ImGui) into a Framebuffer. Both run
// on the GUI thread only.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "app/gui/camera.hpp"
#include "app/gui/controls.hpp"
#include "app/gui/framebuffer.hpp"
#include "app/gui/history.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/renderer.hpp"
#include "app/gui/vehicle_link.hpp"

struct GLFWwindow;

namespace sightline::gui {

// ImGui context, DejaVu Sans font, OpenGL3 renderer backend and, when windowed, the GLFW
// platform backend. Headless frames get a fixed time step and no mouse.
class UiContext {
 public:
  UiContext(GLFWwindow* window, float font_px);  // window == nullptr: headless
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

struct AppConfig {
  Scenario scenario;             // what "Reset" restarts (the resolved command-line scenario)
  std::string scenario_label;    // the scenario's name (never a path: images must not depend on the checkout)
  bool deterministic = false;    // no wall-clock readings anywhere in the frame
  std::size_t history_capacity = 60000;  // 60 s at 1 kHz
  bool know_scenario = true;     // false for --connect: the scenario lives in the other process
};

// What the last frame showed, for tests and benchmarks.
struct FrameReport {
  Viewport viewport;
  std::array<PlotResult, 5> plots{};
  bool banner = false;
  std::optional<Sample> latest;
};

class GuiApp {
 public:
  GuiApp(VehicleLink& link, AppConfig config);  // needs the GL context and a UiContext
  ~GuiApp();

  // One frame: advance/poll the link, lay out the UI (after UiContext::new_frame), send what
  // changed as commands, render scene + ImGui into fb. advance = false keeps the sim still.
  void frame(Framebuffer& fb, bool advance = true);

  const SceneRenderer& renderer() const { return *renderer_; }
  OrbitCamera& camera() { return camera_; }
  const FrameReport& report() const { return report_; }
  History& history() { return history_; }
  ControlSeam& controls() { return seam_; }
  void set_plot_window(float seconds) { window_s_ = seconds; }

 private:
  void ingest(const std::vector<Sample>& fresh);
  void controls_panel(float x, float y, float w, float h);
  void plots_panel(float x, float y, float w, float h);
  void status_bar(float x, float y, float w, float h);
  void banner(const Viewport& vp);
  void viewport_overlay(const Viewport& vp);
  void camera_input(const Viewport& vp);
  void keyboard_shortcuts();
  void reset_to(const Scenario& s);
  double arc_radius() const;
  double control_step_guess() const;

  VehicleLink& link_;
  AppConfig config_;
  std::unique_ptr<SceneRenderer> renderer_;
  OrbitCamera camera_;
  bool camera_framed_ = false;
  History history_;
  std::vector<Vec3f> trail_;       // ring of positions, every kTrailEvery s of sim time
  std::size_t trail_head_ = 0;
  double trail_last_t_ = -1;
  std::vector<Vec3f> trail_ordered_;
  std::vector<Sample> fresh_;
  std::optional<Sample> latest_;
  Scenario current_;               // the scenario last reset to (when known)
  ControlSeam seam_;
  LinkStatus status_;
  FrameReport report_;

  // Widget state.
  int scenario_choice_ = 0;        // 0: as started, 1: orbit, 2: vertical-kick, 3: YAML file
  char yaml_path_[512] = "scenarios/collision.yaml";
  double kick_vz_ = 0.3, kick_deg_ = 5.0;
  int kick_axis_ = 1;
  int step_count_ = 10;
  float window_s_ = 10.0f;
  bool log_mu_ = false;
  bool plots_paused_ = false;
  double plots_paused_t_ = 0;
};

}  // namespace sightline::gui
