// The Sightline GUI: the panels (controls, plots, status line, regularity banner; panels.cpp)
// around the 3D viewport, over any VehicleLink. UiContext (ui_context.hpp) owns the ImGui
// context and its backends; GuiApp lays out one frame and renders it (scene, then ImGui) into
// a Framebuffer (app.cpp). All of it runs on the GUI thread only.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/gui/camera.hpp"
#include "app/gui/controls.hpp"
#include "app/gui/framebuffer.hpp"
#include "app/gui/history.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/renderer.hpp"
#include "app/gui/sweep_map.hpp"
#include "app/gui/trail.hpp"
#include "app/gui/ui_context.hpp"
#include "app/gui/vehicle_link.hpp"

namespace sightline::gui {

struct AppConfig {
  Scenario scenario;             // what "Reset" restarts (the resolved command-line scenario)
  std::string scenario_label;    // the scenario's name (never a path: images must not depend on the checkout)
  bool deterministic = false;    // no wall-clock readings anywhere in the frame
  std::size_t history_capacity = 60000;  // 60 s at 1 kHz
  bool know_scenario = true;     // false for --connect: the scenario lives in the other process
  std::string sweep_csv;         // --sweep: a sightline-sweep runs.csv to map (empty: no map)
};

// What the panels' own widgets hold between frames (the live settings are the ControlSeam's).
struct PanelState {
  int scenario_choice = 0;        // 0: as started, 1..n: kBuiltinScenarios, n + 1: YAML file
  char yaml_path[512] = "scenarios/collision.yaml";  // relative: a remote sim resolves it in its directory
  double kick_vz = 0.3, kick_deg = 5.0;
  int kick_axis = 1;
  int step_count = 10;
  float window_s = 10.0f;         // plot time window
  bool log_scale = true;          // task errors and residuals as log10 |y| (round-off visible)
  bool plots_frozen = false;
  double plots_frozen_t = 0;
  bool show_ghost = true;         // draw the state the law sees when it is not the truth
};

// What the last frame showed, for tests and benchmarks.
struct FrameReport {
  Viewport viewport;
  std::array<PlotResult, 6> plots{};  // the last one only while there is a wind or an estimate
  bool banner = false;
  std::optional<Sample> latest;
  std::uint64_t missed = 0, others_missed = 0;  // samples never received (status line), followed / others
  std::uint32_t law_limits = 0;                 // LawLimitFlag bits the status line showed
  bool saturated = false;                       // the status line lit ROTORS SATURATED
  int sweep_cells = 0;                          // cells the sweep map drew (0: no map)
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
  // The sweep map: fly the run of that runs.csv row, as a click on its cell does.
  void fly_sweep_row(int row) { fly_sweep_run(row); }
  const std::string& sweep_error() const { return sweep_error_; }
  void set_plot_window(float seconds) { panel_.window_s = seconds; }

 private:
  void ingest(const std::vector<Sample>& fresh);
  // panels.cpp
  void controls_panel(float x, float y, float w, float h);
  void vehicle_section(LiveSettings& e);
  void vehicle_picker();
  void plots_panel(float x, float y, float w, float h);
  void status_bar(float x, float y, float w, float h);
  void banner(const Viewport& vp);
  void viewport_overlay(const Viewport& vp);
  void camera_input(const Viewport& vp);
  void keyboard_shortcuts();
  void reset_to(const Scenario& s);
  // sweep_panel.cpp
  void sweep_panel(const Viewport& vp);
  void fly_sweep_run(int row);
  void follow(const std::string& vehicle_id);  // --connect: plot and command another vehicle
  void track_fleet();                          // the other vehicles' poses and trails
  double arc_radius() const;
  double control_step_guess() const;

  VehicleLink& link_;
  AppConfig config_;
  std::unique_ptr<SceneRenderer> renderer_;
  OrbitCamera camera_;
  bool camera_framed_ = false;
  History history_;
  Trail trail_;
  std::vector<Sample> fresh_;
  std::optional<Sample> latest_;
  Scenario current_;               // the scenario last reset to (when known)
  ControlSeam seam_;
  LinkStatus status_;
  std::vector<FleetEntry> fleet_;               // every vehicle on the domain (remote links)
  SeqGaps gaps_;                                // holes in the followed vehicle's samples
  struct {
    bool active = false, seen = false;  // saturated now; at all since the last reset
    double from = 0, to = 0;            // sim time of the last saturation
  } saturation_;
  struct OtherTrail {
    Trail trail;
    SeqGaps gaps;
  };
  std::map<std::string, OtherTrail> other_trails_;  // by vehicle_id, the followed one excluded
  std::vector<OtherVehicle> others_;            // what the renderer draws of them (spans into other_trails_)
  std::optional<std::string> pending_follow_;   // picked in the panel; applied before the next frame's poll
  FrameReport report_;

  PanelState panel_;
  std::optional<SweepTable> sweep_;  // --sweep, once loaded
  std::string sweep_error_;          // why it was refused (shown in the map's window)
  struct {
    int x = 0, y = 1, metric = 0;
    std::vector<std::string> fixed;  // the value each other axis is held at
    int flying = -1;                 // the run last clicked
    std::optional<SweepMap> map;     // the map for these picks:
    int map_x = -1, map_y = -1;
    std::string map_metric;
    std::vector<std::string> map_fixed;
  } sweep_ui_;
};

}  // namespace sightline::gui
