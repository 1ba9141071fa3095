#include "app/gui/app.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "app/gui/gl.hpp"

namespace sightline::gui {

namespace {

constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  // fonts-dejavu-core
constexpr double kTrailEvery = 0.02;    // s of sim time between trail points
constexpr std::size_t kTrailPoints = 600;  // 12 s of trail

ImU32 col(const float c[3], float a = 1.0f) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], a)); }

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

constexpr float kPanelBg[3] = {0.115f, 0.125f, 0.155f};
constexpr float kStatusBg[3] = {0.07f, 0.075f, 0.09f};

constexpr ImGuiWindowFlags kPanel = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                    ImGuiWindowFlags_NoBringToFrontOnFocus;

}  // namespace

// ----------------------------------------------------------------------------- UiContext

UiContext::UiContext(GLFWwindow* window, float font_px) : windowed_(window != nullptr) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // fixed layout; nothing to remember between runs
  io.LogFilename = nullptr;
  apply_style();
  // No silent fallback: another font would change every layout and every golden image.
  if (!std::filesystem::exists(kFontPath) || !io.Fonts->AddFontFromFileTTF(kFontPath, font_px)) {
    ImGui::DestroyContext();
    throw std::runtime_error(fmt::format("cannot load the GUI font {} (Debian package fonts-dejavu-core)", kFontPath));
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

// ----------------------------------------------------------------------------- GuiApp

GuiApp::GuiApp(VehicleLink& link, AppConfig config)
    : link_(link),
      config_(std::move(config)),
      renderer_(std::make_unique<SceneRenderer>()),
      history_(config_.history_capacity),
      trail_(kTrailPoints),
      current_(config_.scenario),
      seam_(LiveSettings{config_.scenario.gains, config_.scenario.task, config_.scenario.sim.law, 1.0, false}) {}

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
      trail_head_ = 0;
      trail_last_t_ = -1;
    }
    history_.push(s);
    if (trail_last_t_ < 0 || s.t - trail_last_t_ >= kTrailEvery - 1e-9) {
      trail_[trail_head_ % kTrailPoints] = s.x.p.cast<float>();
      ++trail_head_;
      trail_last_t_ = s.t;
    }
  }
}

void GuiApp::reset_to(const Scenario& s) {
  seam_.send(link_, ResetScenario{s});
  current_ = s;
  camera_framed_ = false;
}

void GuiApp::frame(Framebuffer& fb, bool advance) {
  if (advance) link_.advance_frame();
  fresh_.clear();
  if (auto s = link_.poll(fresh_)) latest_ = *s;
  ingest(fresh_);
  status_ = link_.status();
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
    trail_ordered_.clear();
    const std::size_t n = std::min(trail_head_, kTrailPoints);
    for (std::size_t i = trail_head_ - n; i < trail_head_; ++i) trail_ordered_.push_back(trail_[i % kTrailPoints]);
    SceneInput scene;
    scene.vehicle = latest_->x;
    scene.target = latest_->task.target;
    scene.altitude = latest_->task.altitude;
    scene.arc_radius = arc_radius();
    scene.pointing_error = latest_->m.e_pt;
    scene.trail = trail_ordered_;
    scene.regular = latest_->regular();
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
    seam_.send(link_, StepOnce{std::uint32_t(std::max(step_count_, 1))});
  if (ImGui::IsKeyPressed(GLFW_KEY_K, false)) seam_.send(link_, ApplyKick{make_kick(kick_vz_, kick_deg_, kick_axis_)});
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false) && config_.know_scenario) reset_to(current_);
  if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) camera_.follow = !camera_.follow;
}

void GuiApp::controls_panel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Controls", nullptr, kPanel | ImGuiWindowFlags_NoTitleBar);
  ImGui::PushItemWidth(-std::floor(ImGui::GetFontSize() * 5.6f));
  LiveSettings& e = seam_.edited;

  ImGui::TextColored(ImVec4(0.55f, 0.80f, 1.0f, 1), "SIGHTLINE");
  ImGui::SameLine();
  ImGui::TextDisabled("%s", status_.source.c_str());

  ImGui::Separator();
  ImGui::TextUnformatted("Gains (residual damping, 1/s)");
  // The range validation accepts: k * step <= kMaxGainTimesDt.
  const double kmin = 0.0, kmax = kMaxGainTimesDt / control_step_guess();
  const ImGuiSliderFlags log = ImGuiSliderFlags_Logarithmic;
  ImGui::SliderScalar("k_z", ImGuiDataType_Double, &e.gains.k_z, &kmin, &kmax, "%.2f", log);
  ImGui::SliderScalar("k_yaw", ImGuiDataType_Double, &e.gains.k_yaw, &kmin, &kmax, "%.2f", log);
  ImGui::SliderScalar("k_pitch", ImGuiDataType_Double, &e.gains.k_pitch, &kmin, &kmax, "%.2f", log);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Ctrl+click a slider to type any value");

  ImGui::Separator();
  ImGui::TextUnformatted("Task");
  const double zmin = -1.0, zmax = 3.0;
  ImGui::SliderScalar("z0 [m]", ImGuiDataType_Double, &e.task.altitude, &zmin, &zmax, "%.3f");
  float target[3] = {float(e.task.target.x()), float(e.task.target.y()), float(e.task.target.z())};
  if (ImGui::DragFloat3("target", target, 0.01f, -10.0f, 10.0f, "%.2f"))
    e.task.target = Vec3(target[0], target[1], target[2]);

  ImGui::Separator();
  ImGui::TextUnformatted("Law");
  int law = int(std::find(std::begin(kAllLaws), std::end(kAllLaws), e.law) - std::begin(kAllLaws));
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##law", &law, "vnhc (closed form)\0vnhc-generic (solver)\0"))
    e.law = kAllLaws[std::clamp(law, 0, int(std::size(kAllLaws)) - 1)];

  ImGui::Separator();
  ImGui::TextUnformatted("Scenario");
  if (config_.know_scenario) {
    char first[96];
    std::snprintf(first, sizeof first, "as started (%s)", config_.scenario_label.c_str());
    const char* items[] = {first, "orbit", "vertical-kick", "YAML file"};
    ImGui::SetNextItemWidth(-1);
    ImGui::Combo("##scenario", &scenario_choice_, items, 4);
    if (scenario_choice_ == 3) ImGui::InputText("path", yaml_path_, sizeof yaml_path_);
  } else {
    const char* items[] = {"orbit", "vertical-kick", "YAML file (remote path)"};
    int c = std::clamp(scenario_choice_ - 1, 0, 2);
    if (ImGui::Combo("##scenario", &c, items, 3)) scenario_choice_ = c + 1;
    if (scenario_choice_ == 3) ImGui::InputText("path", yaml_path_, sizeof yaml_path_);
  }
  if (ImGui::Button("Reset scenario")) {
    try {
      if (scenario_choice_ == 0)
        reset_to(config_.scenario);
      else if (config_.know_scenario)
        reset_to(load_scenario(scenario_choice_ == 1 ? "orbit" : scenario_choice_ == 2 ? "vertical-kick" : yaml_path_));
      else  // the remote sim resolves the name (a built-in, or a file relative to its directory)
        seam_.send(link_, ResetNamed{scenario_choice_ == 1 ? "orbit" : scenario_choice_ == 2 ? "vertical-kick" : yaml_path_});
    } catch (const ConfigError& err) {
      seam_.set_notice(Notice{std::string("Scenario refused: ") + err.what(), true});
    }
  }

  ImGui::Separator();
  ImGui::TextUnformatted("Kick (watch the recovery)");
  const double vmin = -2.0, vmax = 2.0, amin = -30.0, amax = 30.0;
  ImGui::SliderScalar("dv_z [m/s]", ImGuiDataType_Double, &kick_vz_, &vmin, &vmax, "%.2f");
  ImGui::SliderScalar("nudge [deg]", ImGuiDataType_Double, &kick_deg_, &amin, &amax, "%.1f");
  ImGui::Combo("about", &kick_axis_, "b1 (roll)\0b2 (pitch)\0b3 (yaw)\0");
  if (ImGui::Button("Kick")) seam_.send(link_, ApplyKick{make_kick(kick_vz_, kick_deg_, kick_axis_)});

  ImGui::Separator();
  ImGui::TextUnformatted("Simulation");
  if (ImGui::Button(e.paused ? "Resume" : "Pause")) e.paused = !e.paused;
  ImGui::SameLine();
  ImGui::BeginDisabled(!e.paused);
  if (ImGui::Button("Step")) seam_.send(link_, StepOnce{std::uint32_t(std::max(step_count_, 1))});
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  ImGui::SliderInt("##steps", &step_count_, 1, 1000, "%d steps");
  const double smin = kMinSpeed, smax = kMaxSpeed;  // the range validation accepts
  ImGui::SliderScalar("speed", ImGuiDataType_Double, &e.speed, &smin, &smax, "%.2fx", ImGuiSliderFlags_Logarithmic);

  ImGui::Separator();
  ImGui::TextUnformatted("View");
  ImGui::Checkbox("follow vehicle", &camera_.follow);
  ImGui::SameLine();
  if (ImGui::Button("frame arc")) {
    camera_framed_ = false;
    camera_.follow = false;
  }
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("drag: rotate, right-drag: pan, wheel: zoom; keys: space pause, S step, K kick, R reset, F follow");
  ImGui::PopTextWrapPos();

  if (const auto& n = seam_.notice()) {
    ImGui::Separator();
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(n->error ? ImVec4(1.0f, 0.45f, 0.40f, 1) : ImVec4(0.7f, 0.9f, 0.7f, 1), "%s", n->text.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::SmallButton("dismiss")) seam_.clear_notice();
  }
  ImGui::PopItemWidth();
  ImGui::End();
}

void GuiApp::plots_panel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Plots", nullptr, kPanel | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  ImGui::SetNextItemWidth(std::floor(ImGui::GetFontSize() * 6));
  ImGui::SliderFloat("window [s]", &window_s_, 1.0f, 60.0f, "%.0f");
  ImGui::SameLine();
  ImGui::Checkbox("log |mu|", &log_mu_);
  ImGui::SameLine();
  if (ImGui::Button(plots_paused_ ? "Live" : "Freeze")) {
    plots_paused_ = !plots_paused_;
    plots_paused_t_ = history_.last_time();
  }
  ImGui::SameLine();
  if (ImGui::Button("Clear")) history_.clear();

  const double t_end = plots_paused_ ? plots_paused_t_ : history_.last_time();
  const float avail = ImGui::GetContentRegionAvail().y;
  const float spacing = ImGui::GetStyle().ItemSpacing.y;
  const float ph = std::floor(std::max(50.0f, (avail - 4 * spacing) / 5.0f));
  PlotOptions o;
  o.t_end = t_end;
  o.window = window_s_;
  o.height = ph;

  const PlotSeries errors[] = {{"e_pt (-)", kEpt, IM_COL32(255, 200, 60, 255)},
                               {"e_z [m]", kEz, IM_COL32(90, 200, 255, 255)}};
  const PlotSeries residuals[] = {{"mu_z m/s", kMuZ, IM_COL32(90, 200, 255, 255)},
                                  {"mu_yaw rad/s", kMuYaw, IM_COL32(255, 120, 200, 255)},
                                  {"mu_pitch rad/s", kMuPitch, IM_COL32(140, 255, 140, 255)}};
  const PlotSeries thrust[] = {{"f", kThrust, IM_COL32(255, 170, 80, 255)}};
  const PlotSeries torques[] = {{"tau2", kTau2, col(colors::b2)}, {"tau3", kTau3, col(colors::b3)}};
  const PlotSeries regularity[] = {{"|e3'b3|", kS3, IM_COL32(200, 160, 255, 255)},
                                   {"rho [m]", kRho, IM_COL32(255, 210, 90, 255)}};
  const RegularityLimits lim = latest_ ? latest_->limits : RegularityLimits{};
  const PlotThreshold limits[] = {{lim.min_abs_s3, IM_COL32(200, 160, 255, 200), "min |e3'b3|"},
                                  {lim.min_rho, IM_COL32(255, 210, 90, 200), "min rho"}};
  o.title = "Task errors";
  o.unit = "";
  o.min_span = 1e-3;
  report_.plots[0] = plot_widget("errors", history_, errors, {}, o);
  o.title = "Residuals";
  o.unit = "";
  o.log_abs = log_mu_;
  report_.plots[1] = plot_widget("residuals", history_, residuals, {}, o);
  o.log_abs = false;
  o.title = "Thrust";
  o.unit = "N";
  o.min_span = 0.5;
  report_.plots[2] = plot_widget("thrust", history_, thrust, {}, o);
  o.title = "Torques";
  o.unit = "N m";
  o.min_span = 1e-3;
  report_.plots[3] = plot_widget("torques", history_, torques, {}, o);
  o.title = "Regularity";
  o.unit = "";
  o.min_span = 0.5;
  report_.plots[4] = plot_widget("regularity", history_, regularity, limits, o);
  ImGui::End();
}

void GuiApp::status_bar(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Status", nullptr, kPanel | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  if (!latest_) {
    ImGui::TextDisabled(status_.connected ? "waiting for samples..." : "waiting for the remote sim...");
  } else {
    const Sample& s = *latest_;
    ImGui::Text("t = %.3f s", s.t);
    ImGui::SameLine(0, 18);
    if (status_.stepped)
      ImGui::TextDisabled("stepped (fixed sim time per frame)");
    else if (config_.deterministic || !(s.real_time_factor > 0))
      ImGui::TextDisabled(status_.connected ? "real time" : "real time, no publisher matched");
    else
      ImGui::Text("RTF %.2f  |  step lateness p99 %.3f ms", s.real_time_factor, s.lateness_p99 * 1e3);
    ImGui::SameLine(0, 18);
    ImGui::Text("%s  x%.2f", s.paused ? "PAUSED" : "running", s.speed);
    ImGui::SameLine(0, 18);
    ImGui::Text("%s", std::string(law_name(s.law)).c_str());
    if (status_.undecodable > 0) {
      ImGui::SameLine(0, 18);
      ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "%llu states not decoded (%s)",
                         static_cast<unsigned long long>(status_.undecodable), status_.problem.c_str());
    }
    if (status_.lost > 0) {
      ImGui::SameLine(0, 18);
      ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "lost %llu samples", static_cast<unsigned long long>(status_.lost));
    }
    ImGui::SameLine(0, 18);
    if (s.regular())
      ImGui::TextColored(ImVec4(0.45f, 0.9f, 0.5f, 1), "regular  (|e3'b3| %.3f, rho %.3f m)", std::abs(s.m.s3), s.m.rho);
    else
      ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1), "OUTSIDE THE REGULAR SET");
  }
  ImGui::End();
}

void GuiApp::banner(const Viewport& vp) {
  report_.banner = true;
  const float margin = 10;
  ImGui::SetNextWindowPos(ImVec2(float(vp.x) + margin, float(vp.y) + margin));
  ImGui::SetNextWindowSize(ImVec2(float(vp.width) - 2 * margin, 0));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.55f, 0.08f, 0.08f, 0.92f));
  ImGui::Begin("Regularity", nullptr, kPanel | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::PushTextWrapPos(0);
  ImGui::TextUnformatted("The run left the regular set; the law is not defined here and the simulation has stopped.");
  const std::string why = describe_regularity(latest_->regularity, latest_->m, latest_->limits);
  ImGui::TextColored(ImVec4(1, 0.85f, 0.8f, 1), "%s", why.c_str());
  ImGui::PopTextWrapPos();
  if (ImGui::Button("Reset scenario")) {
    if (config_.know_scenario) {
      reset_to(current_);
    } else {
      seam_.send(link_, ResetNamed{"orbit"});
    }
  }
  ImGui::End();
  ImGui::PopStyleColor();
}

void GuiApp::viewport_overlay(const Viewport& vp) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const float font = ImGui::GetFontSize();
  float x = float(vp.x) + 8, y = float(vp.y + vp.height) - font - 6;
  struct Item {
    const char* label;
    ImU32 color;
  };
  const Item items[] = {{"b1", col(colors::b1)},  {"b2", col(colors::b2)},      {"b3", col(colors::b3)},
                        {"arc", col(colors::arc)}, {"trail", col(colors::trail)}, {"target", col(colors::target)}};
  for (const Item& it : items) {
    dl->AddRectFilled(ImVec2(x, y + 0.3f * font), ImVec2(x + 0.8f * font, y + 0.7f * font), it.color);
    x += font;
    dl->AddText(ImVec2(x, y), IM_COL32(200, 205, 215, 255), it.label);
    x += ImGui::CalcTextSize(it.label).x + 0.7f * font;
  }
  if (latest_) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "line of sight: e_pt = %.2e", latest_->m.e_pt);
    dl->AddText(ImVec2(float(vp.x) + 8, float(vp.y) + 6), IM_COL32(200, 205, 215, 255), buf);
  }
}

}  // namespace sightline::gui
