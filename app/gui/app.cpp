#include "app/gui/app.hpp"

// The frame loop: poll the link, lay out the panels (panels.cpp), send the edits, render.
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <utility>

#include "app/gui/gl.hpp"
#include "app/gui/gui_style.hpp"

namespace sightline::gui {

// ----------------------------------------------------------------------------- GuiApp

namespace {
// The kVehiclePresets entry of a scenario's preset name (static storage, as LiveSettings holds).
std::string_view preset_entry(const std::string& name) {
  for (std::string_view p : kVehiclePresets)
    if (p == name) return p;
  return "";
}
}  // namespace

GuiApp::GuiApp(VehicleLink& link, AppConfig config)
    : link_(link),
      config_(std::move(config)),
      renderer_(std::make_unique<SceneRenderer>()),
      history_(config_.history_capacity),
      current_(config_.scenario),
      seam_(LiveSettings{config_.scenario.gains, config_.scenario.task, config_.scenario.sim.law, 1.0, false,
                         config_.scenario.disturbance, preset_entry(config_.scenario.vehicle_preset),
                         config_.scenario.actuators, config_.scenario.estimate, config_.scenario.law_model}) {
  if (!config_.sweep_csv.empty()) {
    SweepLoad l = load_sweep_table(config_.sweep_csv);
    if (l.table) sweep_ = std::move(*l.table);
    else sweep_error_ = "sweep map: " + l.error;
  }
}

double GuiApp::control_step_guess() const {
  // A remote sim does not tell its dt; validation there still has the last word.
  return config_.know_scenario ? control_step(current_.sim) : 1e-3;
}

GuiApp::~GuiApp() = default;

double GuiApp::arc_radius() const {
  if (config_.know_scenario)
    if (const auto* o = std::get_if<OrbitPlacement>(&current_.initial)) return o->radius;
  if (latest_) return (latest_->x.p - latest_->task.target).head<2>().norm();
  return 0.9;
}

void GuiApp::ingest(const std::vector<Sample>& fresh) {
  for (const Sample& s : fresh) {
    if (!s.logged()) continue;  // a status update: no new point
    if (s.kind == SampleKind::Start || s.t < history_.last_time()) {  // a reset: start over
      history_.clear();
      trail_.clear();
      saturation_ = {};
    }
    if (s.saturated) {  // a saturation lasts a few hundred ms: the panel keeps when it was
      if (!saturation_.active) saturation_.from = s.t;
      saturation_.to = s.t;
      saturation_.active = saturation_.seen = true;
    } else {
      saturation_.active = false;
    }
    const bool gap = gaps_(s.kind, s.seq);
    history_.push(s, gap);
    trail_.push(s, gap);
  }
}

void GuiApp::follow(const std::string& vehicle_id) {
  link_.follow(vehicle_id);
  saturation_ = {};
  history_.clear();
  trail_.clear();
  gaps_.reset();
  other_trails_.erase(vehicle_id);
  latest_.reset();
  fresh_.clear();
  if (auto s = link_.poll(fresh_)) latest_ = *s;
  // The panel now edits this vehicle: start from its settings, forget the other's pending edits.
  seam_ = latest_ ? ControlSeam(settings_of(*latest_)) : ControlSeam(seam_.edited);
  camera_framed_ = false;
}

void GuiApp::track_fleet() {
  fleet_ = link_.fleet();
  others_.clear();
  const std::string followed = link_.followed();
  for (const FleetEntry& f : fleet_) {
    if (f.vehicle_id == followed) continue;
    // std::map never moves its elements, so each span stays valid while others are added.
    OtherTrail& o = other_trails_.try_emplace(f.vehicle_id).first->second;
    // From every sample heard (not one point per frame), with its holes.
    for (const TrailPoint& p : f.recent) {
      if (p.kind == SampleKind::Update) continue;
      if (p.kind == SampleKind::Start) o.trail.clear();
      o.trail.push(p.t, p.p, o.gaps(p.kind, p.seq));
    }
    const std::span<const Vec3f> points = o.trail.ordered();
    others_.push_back(OtherVehicle{f.latest.x, points, o.trail.breaks()});
  }
}

void GuiApp::reset_to(const Scenario& s) {
  seam_.send(link_, ResetScenario{s});
  current_ = s;
  camera_framed_ = false;
}

void GuiApp::frame(Framebuffer& fb, bool advance) {
  // A vehicle picked last frame: switched here, before anything reads the fleet or the trails
  // (others_ holds spans into other_trails_ for the whole frame).
  if (pending_follow_) follow(*std::exchange(pending_follow_, std::nullopt));
  if (advance) link_.advance_frame();
  fresh_.clear();
  if (auto s = link_.poll(fresh_)) latest_ = *s;
  ingest(fresh_);
  track_fleet();
  const bool was_lost = status_.sim_lost;
  status_ = link_.status();
  if (status_.sim_lost != was_lost)  // on stdout too: a headless or scripted viewer can tell
    std::cout << (status_.sim_lost ? fmt::format("sightline: {} lost: {}\n", link_.followed(), status_.lost_reason)
                                   : fmt::format("sightline: {} is back: following it again\n", link_.followed()))
              << std::flush;
  if (latest_) seam_.observe(*latest_);

  const ImGuiIO& io = ImGui::GetIO();
  const float W = io.DisplaySize.x, H = io.DisplaySize.y, font = ImGui::GetFontSize();
  const float status_h = std::floor(font + 10);
  const float left_w = std::floor(std::clamp(W * 0.22f, 210.0f, 330.0f));
  const float right_w = std::floor(std::clamp(W * 0.36f, 230.0f, 620.0f));
  const Viewport vp{int(left_w), 0, std::max(1, int(W - left_w - right_w)), std::max(1, int(H - status_h))};
  report_ = FrameReport{};
  report_.viewport = vp;
  report_.latest = latest_;

  if (!camera_framed_ && latest_) {
    camera_.frame(latest_->task.target, latest_->task.altitude, arc_radius(), vp.aspect());
    camera_framed_ = true;
  }
  if (camera_.follow && latest_) camera_.center = latest_->x.p.cast<float>();

  controls_panel(0, 0, left_w, H - status_h);
  plots_panel(W - right_w, 0, right_w, H - status_h);
  status_bar(0, H - status_h, W, status_h);
  viewport_overlay(vp);
  sweep_panel(vp);
  if (latest_ && !latest_->regular()) banner(vp);
  camera_input(vp);
  keyboard_shortcuts();
  seam_.sync(link_);

  // Render: the scene into the viewport, then the panels over the whole frame.
  fb.bind();
  glDisable(GL_SCISSOR_TEST);
  glClearColor(kPanelBg[0], kPanelBg[1], kPanelBg[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, fb.width(), int(status_h));
  glClearColor(kStatusBg[0], kStatusBg[1], kStatusBg[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  if (latest_) {
    SceneInput scene;
    scene.vehicle = latest_->x;
    scene.target = latest_->task.target;
    scene.altitude = latest_->task.altitude;
    scene.arc_radius = arc_radius();
    scene.pointing_error = latest_->m.e_pt;
    scene.trail = trail_.ordered();
    scene.trail_breaks = trail_.breaks();
    scene.regular = latest_->regular();
    scene.others = others_;
    if (panel_.show_ghost && latest_->estimate.active()) scene.ghost = latest_->seen;
    renderer_->draw(scene, camera_, vp, fb.height());
  }
  fb.bind();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  glFlush();  // headless has no swap: without a flush llvmpipe queues frame after frame
}

void GuiApp::camera_input(const Viewport& vp) {
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 m = io.MousePos;
  const bool inside = m.x >= float(vp.x) && m.x < float(vp.x + vp.width) && m.y >= float(vp.y) &&
                      m.y < float(vp.y + vp.height);
  if (io.WantCaptureMouse || !inside) return;
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f)) camera_.rotate(io.MouseDelta.x, io.MouseDelta.y);
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.0f)) {
    camera_.follow = false;
    camera_.pan(io.MouseDelta.x, io.MouseDelta.y, float(vp.height));
  }
  if (io.MouseWheel != 0) camera_.zoom(io.MouseWheel);
}

void GuiApp::keyboard_shortcuts() {
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  // Pre-1.87 input API: letters are the platform's key codes (GLFW's are ASCII capitals).
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false)) seam_.edited.paused = !seam_.edited.paused;
  if (ImGui::IsKeyPressed(GLFW_KEY_S) && seam_.edited.paused)
    seam_.send(link_, StepOnce{std::uint32_t(std::max(panel_.step_count, 1))});
  if (ImGui::IsKeyPressed(GLFW_KEY_K, false)) seam_.send(link_, ApplyKick{make_kick(panel_.kick_vz, panel_.kick_deg, panel_.kick_axis)});
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false) && config_.know_scenario) reset_to(keep_tuning(current_, seam_.edited));
  if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) camera_.follow = !camera_.follow;
}

}  // namespace sightline::gui
