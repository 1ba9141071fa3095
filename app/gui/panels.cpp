// GuiApp's panels (controls, plots, status line, regularity banner, viewport legend): what the
// user sees and edits, laid out with plain ImGui calls. Edits go to the ControlSeam's shadow
// copy; GuiApp::frame() sends them. GUI thread only.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "app/gui/app.hpp"
#include "app/gui/gui_style.hpp"

namespace sightline::gui {

namespace {

// "name\0name\0...\0": the law combo's items, in kAllLaws order.
const char* law_combo_items() {
  static const std::string items = [] {
    std::string out;
    for (LawKind k : kAllLaws) out += std::string(law_name(k)) + '\0';
    return out + '\0';
  }();
  return items.c_str();
}

}  // namespace

// --connect: every vehicle on the domain; the picked one is plotted and commanded, the others
// are drawn in the 3D view.
void GuiApp::vehicle_picker() {
  if (fleet_.empty()) return;
  const std::string followed = link_.followed();
  ImGui::Text("Vehicle (%zu on the domain)", fleet_.size());
  ImGui::SetNextItemWidth(-1);
  const bool known = std::any_of(fleet_.begin(), fleet_.end(), [&](const FleetEntry& f) { return f.vehicle_id == followed; });
  const std::string preview = known ? followed : followed + " (not heard)";
  if (ImGui::BeginCombo("##vehicle", preview.c_str())) {
    for (const FleetEntry& f : fleet_) {
      const bool selected = f.vehicle_id == followed;
      const std::string label = f.vehicle_id + "   " + std::string(law_name(f.latest.law)) +
                                (f.latest.regular() ? "" : "   (left the regular set)");
      if (ImGui::Selectable(label.c_str(), selected) && !selected) pending_follow_ = f.vehicle_id;
      if (selected) ImGui::SetItemDefaultFocus();
    }
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("The panels plot and command this vehicle; the others are drawn muted, with green trails");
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
  vehicle_picker();

  ImGui::Separator();
  ImGui::TextUnformatted("Law");
  int law = int(std::find(std::begin(kAllLaws), std::end(kAllLaws), e.law) - std::begin(kAllLaws));
  ImGui::SetNextItemWidth(-1);
  if (ImGui::Combo("##law", &law, law_combo_items())) {
    const LawKind picked = kAllLaws[std::clamp(law, 0, int(std::size(kAllLaws)) - 1)];
    if (picked != e.law) e.gains = gains_for_switch(picked, control_step_guess());
    e.law = picked;
  }
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("%s", std::string(law_summary(e.law)).c_str());
  // A law with a state of its own shows it, as the newest sample carries it.
  if (latest_ && law_has_state(latest_->law))
    ImGui::TextColored(ImVec4(0.85f, 0.75f, 0.55f, 1), "state: %s",
                       describe_law_state(latest_->law, latest_->law_state).c_str());
  ImGui::PopTextWrapPos();

  // Only the gains the law in the combo uses; each slider ends where validation does.
  ImGui::TextUnformatted("Gains");
  const ImGuiSliderFlags log = ImGuiSliderFlags_Logarithmic;
  for (const GainSpec& g : kGainSpecs) {
    if (!law_uses(e.law, g)) continue;
    const SliderRange k = gain_slider_range(g, control_step_guess());
    const double kmin = k.min, kmax = k.max;
    ImGui::SliderScalar(g.key.data(), ImGuiDataType_Double, &(e.gains.*g.field), &kmin, &kmax, "%.2f", log);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s [%s]; Ctrl+click to type a value", g.meaning.data(), unit_text(g.unit).data());
  }

  ImGui::Separator();
  ImGui::TextUnformatted("Task");
  const double zmin = -1.0, zmax = 3.0;
  ImGui::SliderScalar("z0 [m]", ImGuiDataType_Double, &e.task.altitude, &zmin, &zmax, "%.3f");
  float target[3] = {float(e.task.target.x()), float(e.task.target.y()), float(e.task.target.z())};
  if (ImGui::DragFloat3("target", target, 0.01f, -10.0f, 10.0f, "%.2f"))
    e.task.target = Vec3(target[0], target[1], target[2]);

  vehicle_section(e);

  ImGui::Separator();
  ImGui::TextUnformatted("Scenario");
  // Choices: 0 "as started" (local only), 1..n the built-ins, n+1 a YAML file.
  constexpr int n_builtin = int(std::size(kBuiltinScenarios));
  const int yaml_choice = n_builtin + 1;
  {
    char first[96];
    std::snprintf(first, sizeof first, "as started (%s)", config_.scenario_label.c_str());
    std::vector<const char*> items;
    if (config_.know_scenario) items.push_back(first);
    for (std::string_view b : kBuiltinScenarios) items.push_back(b.data());
    items.push_back(config_.know_scenario ? "YAML file" : "YAML file (remote path)");
    const int offset = config_.know_scenario ? 0 : 1;
    int c = std::clamp(panel_.scenario_choice - offset, 0, int(items.size()) - 1);
    ImGui::SetNextItemWidth(-1);
    if (ImGui::Combo("##scenario", &c, items.data(), int(items.size()))) panel_.scenario_choice = c + offset;
    if (panel_.scenario_choice == yaml_choice) ImGui::InputText("path", panel_.yaml_path, sizeof panel_.yaml_path);
  }
  if (ImGui::Button("Reset scenario")) {
    const int choice = std::max(panel_.scenario_choice, config_.know_scenario ? 0 : 1);
    const std::string name =
        choice == yaml_choice ? std::string(panel_.yaml_path)
                              : choice > 0 ? std::string(kBuiltinScenarios[choice - 1]) : std::string();
    try {
      if (choice == 0)
        reset_to(config_.scenario);
      else if (config_.know_scenario)
        reset_to(keep_tuning(load_scenario(name), seam_.edited));
      else {
        // The remote sim resolves the name (a built-in, or a file relative to its directory);
        // then, as locally, the panel's gains and law (applied in this order, after the reset).
        const LiveSettings tuning = seam_.edited;
        seam_.send(link_, ResetNamed{name});
        seam_.send(link_, SetGains{tuning.gains});
        seam_.send(link_, SetLaw{tuning.law});
      }
    } catch (const ConfigError& err) {
      seam_.set_notice(Notice{std::string("Scenario refused: ") + err.what(), true});
    }
  }

  ImGui::Separator();
  ImGui::TextUnformatted("Wind (the law does not see it)");
  float wind[2] = {float(e.wind.wind.x()), float(e.wind.wind.y())};
  if (ImGui::SliderFloat2("wind [N]", wind, -1.0f, 1.0f, "%.2f"))
    e.wind.wind = Vec3(wind[0], wind[1], e.wind.wind.z());
  float gust = float(e.wind.gust_amplitude.norm());
  if (ImGui::SliderFloat("gust [N]", &gust, 0.0f, 1.0f, "%.2f")) {
    // The gust blows across the wind (or along y in calm air).
    const Vec3 across = e.wind.wind.norm() > 1e-9 ? Vec3(-e.wind.wind.y(), e.wind.wind.x(), 0).normalized()
                                                  : Vec3::UnitY().eval();
    e.wind.gust_amplitude = double(gust) * across;
  }
  const double pmin = std::max(0.1, 10 * control_step_guess()), pmax = 20.0;
  ImGui::SliderScalar("period [s]", ImGuiDataType_Double, &e.wind.gust_period, &pmin, &pmax, "%.1f",
                      ImGuiSliderFlags_Logarithmic);
  if (ImGui::SmallButton("calm")) e.wind = Disturbance{};

  ImGui::Separator();
  ImGui::TextUnformatted("Kick (watch the recovery)");
  const double vmin = -2.0, vmax = 2.0, amin = -30.0, amax = 30.0;
  ImGui::SliderScalar("dv_z [m/s]", ImGuiDataType_Double, &panel_.kick_vz, &vmin, &vmax, "%.2f");
  ImGui::SliderScalar("nudge [deg]", ImGuiDataType_Double, &panel_.kick_deg, &amin, &amax, "%.1f");
  ImGui::Combo("about", &panel_.kick_axis, "b1 (roll)\0b2 (pitch)\0b3 (yaw)\0");
  if (ImGui::Button("Kick")) seam_.send(link_, ApplyKick{make_kick(panel_.kick_vz, panel_.kick_deg, panel_.kick_axis)});

  ImGui::Separator();
  ImGui::TextUnformatted("Simulation");
  if (ImGui::Button(e.paused ? "Resume" : "Pause")) e.paused = !e.paused;
  ImGui::SameLine();
  ImGui::BeginDisabled(!e.paused);
  if (ImGui::Button("Step")) seam_.send(link_, StepOnce{std::uint32_t(std::max(panel_.step_count, 1))});
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  ImGui::SliderInt("##steps", &panel_.step_count, 1, 1000, "%d steps");
  const SliderRange sp = speed_slider_range();
  const double smin = sp.min, smax = sp.max;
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

// The airframe, its rotors (bars against their limits, the saturation light), what the law
// sees and what it believes.
void GuiApp::vehicle_section(LiveSettings& e) {
  ImGui::Separator();
  ImGui::TextUnformatted("Vehicle");
  int preset = 0;
  for (int i = 0; i < int(std::size(kVehiclePresets)); ++i)
    if (kVehiclePresets[i] == e.preset) preset = i;
  std::string items;
  for (std::string_view p : kVehiclePresets) items += std::string(p) + '\0';
  items += '\0';
  if (ImGui::Combo("airframe", &preset, items.c_str())) e.preset = kVehiclePresets[std::size_t(preset)];
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("paper: 1 kg, J = diag(2, 2, 6), ideal actuators (the paper's)\n"
                      "crazyflie: 30 g Crazyflie 2.0 with its rotors and a 72 ms motor lag\n"
                      "(restarts the run on the new airframe; law and gains kept)");
  bool rotors = e.actuators.model == ActuatorModel::Rotors;
  if (ImGui::Checkbox("rotors (off: ideal)", &rotors))
    e.actuators.model = rotors ? ActuatorModel::Rotors : ActuatorModel::Ideal;
  if (rotors) {
    const double tmin = 0.0, tmax = 0.2;
    ImGui::SliderScalar("motor lag [s]", ImGuiDataType_Double, &e.actuators.time_constant, &tmin, &tmax, "%.3f");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("first-order motor time constant; 0: none, else at least 2 dt");
  }
  // The rotors as the newest sample has them: thrust against the per-rotor limit.
  if (latest_) {
    const Sample& s = *latest_;
    const bool ideal = s.actuators.model == ActuatorModel::Ideal;
    const double top = ideal ? std::max(1e-12, s.rotor_thrust.cwiseAbs().maxCoeff()) : max_rotor_thrust(s.actuators);
    for (int i = 0; i < 4; ++i) {
      char label[48];
      std::snprintf(label, sizeof label, "T%d %.4g N", i + 1, s.rotor_thrust(i));
      const float fraction = float(std::clamp(s.rotor_thrust(i) / top, 0.0, 1.0));
      const bool at_limit = !ideal && (fraction > 0.999f || s.rotor_thrust(i) <= min_rotor_thrust(s.actuators) * 1.001);
      ImGui::PushStyleColor(ImGuiCol_PlotHistogram, at_limit ? ImVec4(0.95f, 0.35f, 0.30f, 1) : ImVec4(0.35f, 0.70f, 0.95f, 1));
      ImGui::ProgressBar(fraction, ImVec2(-1, 0), label);
      ImGui::PopStyleColor();
    }
    if (ideal)
      ImGui::TextDisabled("ideal actuators: what rotors would need (no limit)");
    else if (s.saturated)
      ImGui::TextColored(ImVec4(1.0f, 0.40f, 0.35f, 1), "ROTORS SATURATED");
    else if (saturation_.seen)
      ImGui::TextColored(ImVec4(1.0f, 0.70f, 0.35f, 1), "within limits; saturated t = %.2f-%.2f s", saturation_.from,
                         saturation_.to);
    else
      ImGui::TextDisabled("rotors within limits (max %.3g N each)", max_rotor_thrust(s.actuators));
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("beyond the rotors the allocation keeps roll and pitch first, then yaw, then thrust");
    // What the law believes: a mass error in per cent of the truth.
    float error = s.vehicle.mass > 0 && e.law_model.mass > 0 ? float((e.law_model.mass / s.vehicle.mass - 1) * 100) : 0.0f;
    if (ImGui::SliderFloat("mass error [%]", &error, -30.0f, 30.0f, "%+.0f"))
      e.law_model.mass = std::abs(error) < 0.5f ? 0.0 : s.vehicle.mass * (1 + double(error) / 100);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the mass the law computes with, against the vehicle's own");
  }
  ImGui::TextUnformatted("What the law sees");
  const ImGuiSliderFlags log = ImGuiSliderFlags_Logarithmic;
  const double zero = 0.0, pmax = 0.05, amax = 0.1, rmax = 0.5;
  ImGui::SliderScalar("pos noise [m]", ImGuiDataType_Double, &e.estimate.position_noise, &zero, &pmax, "%.4f", log);
  ImGui::SliderScalar("vel noise [m/s]", ImGuiDataType_Double, &e.estimate.velocity_noise, &zero, &pmax, "%.4f", log);
  ImGui::SliderScalar("att noise [rad]", ImGuiDataType_Double, &e.estimate.attitude_noise, &zero, &amax, "%.4f", log);
  ImGui::SliderScalar("rate noise [rad/s]", ImGuiDataType_Double, &e.estimate.rate_noise, &zero, &rmax, "%.4f", log);
  const double dt = config_.know_scenario ? current_.sim.dt : 1e-3;  // (a remote sim's dt: its validation says)
  int delay = int(std::lround(e.estimate.delay / dt));
  if (ImGui::SliderInt("delay [steps]", &delay, 0, 100)) e.estimate.delay = double(delay) * dt;
  ImGui::Checkbox("show what the law sees (ghost)", &panel_.show_ghost);
  if (ImGui::SmallButton("truth")) e.estimate = EstimateModel{.seed = e.estimate.seed};
}

void GuiApp::plots_panel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Plots", nullptr, kPanel | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  ImGui::SetNextItemWidth(std::floor(ImGui::GetFontSize() * 6));
  ImGui::SliderFloat("window [s]", &panel_.window_s, 1.0f, 60.0f, "%.0f");
  ImGui::SameLine();
  ImGui::Checkbox("log", &panel_.log_scale);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("task errors and residuals as log10 |y|: round-off shows as 1e-12");
  ImGui::SameLine();
  if (ImGui::Button(panel_.plots_frozen ? "Live" : "Freeze")) {
    panel_.plots_frozen = !panel_.plots_frozen;
    panel_.plots_frozen_t = history_.last_time();
  }
  ImGui::SameLine();
  if (ImGui::Button("Clear")) history_.clear();

  const double t_end = panel_.plots_frozen ? panel_.plots_frozen_t : history_.last_time();
  const float avail = ImGui::GetContentRegionAvail().y;
  const float spacing = ImGui::GetStyle().ItemSpacing.y;
  // The wind plot joins the others while there is something to show: a wind, or a law that
  // estimates one.
  const bool windy = latest_ && (!latest_->disturbance.none() || law_has_state(latest_->law) ||
                                 !latest_->wind_estimate.isZero(0));
  const int n_plots = windy ? 6 : 5;
  const float ph = std::floor(std::max(50.0f, (avail - float(n_plots - 1) * spacing) / float(n_plots)));
  PlotOptions o;
  o.t_end = t_end;
  o.window = panel_.window_s;
  o.height = ph;

  const PlotSeries errors[] = {{"e_pt (-)", kEpt, IM_COL32(255, 200, 60, 255)},
                               {"e_z [m]", kEz, IM_COL32(90, 200, 255, 255)}};
  const PlotSeries residuals[] = {{"mu_z m/s", kMuZ, IM_COL32(90, 200, 255, 255)},
                                  {"mu_yaw rad/s", kMuYaw, IM_COL32(255, 120, 200, 255)},
                                  {"mu_pitch rad/s", kMuPitch, IM_COL32(140, 255, 140, 255)}};
  const PlotSeries thrust[] = {{"f", kThrust, IM_COL32(255, 170, 80, 255)}};
  const PlotSeries torques[] = {
      {"tau1", kTau1, col(colors::b1)}, {"tau2", kTau2, col(colors::b2)}, {"tau3", kTau3, col(colors::b3)}};
  const PlotSeries regularity[] = {{"|e3'b3|", kS3, IM_COL32(200, 160, 255, 255)},
                                   {"rho [m]", kRho, IM_COL32(255, 210, 90, 255)}};
  const RegularityLimits lim = latest_ ? latest_->limits : RegularityLimits{};
  const PlotThreshold limits[] = {{lim.min_abs_s3, IM_COL32(200, 160, 255, 200), "min |e3'b3|"},
                                  {lim.min_rho, IM_COL32(255, 210, 90, 200), "min rho"}};
  o.title = "Task errors";
  o.unit = "";
  o.min_span = 1e-3;
  o.log_abs = panel_.log_scale;
  report_.plots[0] = plot_widget("errors", history_, errors, {}, o);
  o.title = "Residuals";
  o.unit = "";
  report_.plots[1] = plot_widget("residuals", history_, residuals, {}, o);
  o.log_abs = false;
  if (latest_ && latest_->actuators.model == ActuatorModel::Rotors) {
    // Real rotors: each one's thrust against its limits (a saturation touches a line).
    const PlotSeries rotor[] = {{"T1", kRotor1, IM_COL32(255, 170, 80, 255)}, {"T2", kRotor2, IM_COL32(120, 200, 255, 255)},
                                {"T3", kRotor3, IM_COL32(255, 120, 200, 255)}, {"T4", kRotor4, IM_COL32(150, 255, 150, 255)}};
    const PlotThreshold rotor_limits[] = {{max_rotor_thrust(latest_->actuators), IM_COL32(255, 90, 80, 220), "max"},
                                          {min_rotor_thrust(latest_->actuators), IM_COL32(255, 90, 80, 220), "min"}};
    o.title = "Rotor thrusts";
    o.unit = "N";
    o.min_span = 1.2 * max_rotor_thrust(latest_->actuators);
    report_.plots[2] = plot_widget("thrust", history_, rotor, rotor_limits, o);
  } else {
    o.title = "Thrust";
    o.unit = "N";
    o.min_span = 0.5;
    report_.plots[2] = plot_widget("thrust", history_, thrust, {}, o);
  }
  o.title = "Torques";
  o.unit = "N m";
  o.min_span = 1e-3;
  report_.plots[3] = plot_widget("torques", history_, torques, {}, o);
  o.title = "Regularity";
  o.unit = "";
  o.min_span = 0.5;
  report_.plots[4] = plot_widget("regularity", history_, regularity, limits, o);
  report_.plots[5] = PlotResult{};
  if (windy) {
    // True wind (light) beside the estimate (full colour), per axis; z only when it has a value.
    const PlotSeries wind[] = {{"wind x", kWindX, IM_COL32(255, 150, 150, 150)},
                               {"est x", kWindEstX, IM_COL32(255, 70, 70, 255)},
                               {"wind y", kWindY, IM_COL32(150, 255, 150, 150)},
                               {"est y", kWindEstY, IM_COL32(60, 220, 60, 255)},
                               {"wind z", kWindZ, IM_COL32(150, 170, 255, 150)},
                               {"est z", kWindEstZ, IM_COL32(80, 120, 255, 255)}};
    const bool with_z = latest_->disturbance.at(latest_->t).z() != 0 || latest_->disturbance.wind.z() != 0 ||
                        latest_->disturbance.gust_amplitude.z() != 0 || latest_->wind_estimate.z() != 0;
    o.title = "Wind: true and estimated";
    o.unit = "N";
    o.min_span = 0.1;
    report_.plots[5] = plot_widget("wind", history_, std::span(wind, with_z ? 6 : 4), {}, o);
  }
  ImGui::End();
}

void GuiApp::status_bar(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Status", nullptr, kPanel | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  if (!status_.secured_as.empty()) {
    ImGui::TextColored(ImVec4(0.45f, 0.9f, 0.5f, 1), "secured as %s", status_.secured_as.c_str());
    ImGui::SameLine(0, 18);
  }
  if (status_.sim_lost) {
    ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "SIM LOST: %s (waiting for it to come back)",
                       status_.lost_reason.c_str());
    ImGui::SameLine(0, 18);
  }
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
    ImGui::SameLine(0, 8);
    if (stabilizes_zero_dynamics(s.law))
      ImGui::TextColored(ImVec4(0.45f, 0.9f, 0.5f, 1), "(zero dynamics: roll stabilized)");
    else
      ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "(zero dynamics: roll about b1 free, unstable)");
    if (!s.disturbance.none()) {
      ImGui::SameLine(0, 18);
      ImGui::Text("wind %.2f N", s.disturbance.at(s.t).norm());
    }
    if (law_has_state(s.law)) {
      ImGui::SameLine(0, 18);
      ImGui::Text("estimate %.2f N", s.wind_estimate.norm());
    }
    report_.law_limits = s.law_limits;
    if (s.law_limits != kLawWithinLimits) {
      // Short here, the whole reason on hover: the run goes on, but the law cannot do all it is asked.
      ImGui::SameLine(0, 18);
      ImGui::TextColored(ImVec4(1, 0.45f, 0.35f, 1), "%s",
                         s.law_limits & (kRollSaturated | kMomentumFloor) ? "WIND TOO STRONG TO HOLD" : "ESTIMATE CLIPPED");
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", describe_law_limits(s.law_limits).c_str());
    }
    report_.saturated = s.saturated;
    if (s.saturated) {
      ImGui::SameLine(0, 18);
      ImGui::TextColored(ImVec4(1, 0.45f, 0.35f, 1), "ROTORS SATURATED");
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the law asks for more than the rotors give: roll and pitch kept first, then yaw, then thrust");
    }
    if (status_.undecodable > 0) {
      ImGui::SameLine(0, 18);
      ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "%llu states not decoded (%s)",
                         static_cast<unsigned long long>(status_.undecodable), status_.problem.c_str());
    }
    // What this viewer never received (a gap in seq: the network, a writer that overwrote them,
    // or our own ring): drawn as holes in the trail and the plots, and counted here.
    const std::uint64_t missed = std::max(gaps_.missed(), status_.lost);
    std::uint64_t others_missed = 0;
    for (const auto& [id, o] : other_trails_) others_missed += o.gaps.missed();
    report_.missed = missed;
    report_.others_missed = others_missed;
    if (missed > 0 || others_missed > 0) {
      char others[64] = "";
      if (others_missed > 0)
        std::snprintf(others, sizeof others, " (other vehicles: %llu)", static_cast<unsigned long long>(others_missed));
      ImGui::SameLine(0, 18);
      ImGui::TextColored(ImVec4(1, 0.7f, 0.3f, 1), "missed %llu samples%s", static_cast<unsigned long long>(missed),
                         others);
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
      reset_to(keep_tuning(current_, seam_.edited));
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
  if (!others_.empty()) {
    dl->AddRectFilled(ImVec2(x, y + 0.3f * font), ImVec2(x + 0.8f * font, y + 0.7f * font), col(colors::other_trail));
    dl->AddText(ImVec2(x + font, y), IM_COL32(200, 205, 215, 255), "other vehicles");
  }
  // Each vehicle's id next to it (last frame's camera: the scene is drawn after the panels).
  const Mat4f& m = renderer_->view_projection();
  for (const FleetEntry& f : fleet_) {
    const Eigen::Vector4f c = m * Eigen::Vector4f(float(f.latest.x.p.x()), float(f.latest.x.p.y()), float(f.latest.x.p.z()), 1);
    if (c.w() <= 1e-6f) continue;  // behind the camera
    const float sx = float(vp.x) + (0.5f * c.x() / c.w() + 0.5f) * float(vp.width);
    const float sy = float(vp.y) + (0.5f - 0.5f * c.y() / c.w()) * float(vp.height);
    if (sx < float(vp.x) || sx > float(vp.x + vp.width) || sy < float(vp.y) || sy > float(vp.y + vp.height)) continue;
    dl->AddText(ImVec2(sx + 10, sy - font - 4), IM_COL32(220, 225, 235, 220), f.vehicle_id.c_str());
  }
  if (latest_) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "line of sight: e_pt = %.2e", latest_->m.e_pt);
    dl->AddText(ImVec2(float(vp.x) + 8, float(vp.y) + 6), IM_COL32(200, 205, 215, 255), buf);
  }
}

}  // namespace sightline::gui
