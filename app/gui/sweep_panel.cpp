// The sweep map (`sightline --sweep runs.csv`): a floating window over the 3D view. Pick two axes
// and a metric; a click on a cell flies that run, locally as the run's whole scenario, over
// --connect as a reset to the base and the run's settings as commands.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "app/gui/app.hpp"

namespace sightline::gui {

namespace {

// Viridis at five stops, linearly between them: the same reading as scripts/sweep_maps.sh.
ImU32 viridis(double f) {
  static constexpr float stops[5][3] = {
      {0.267f, 0.005f, 0.329f}, {0.231f, 0.322f, 0.545f}, {0.128f, 0.567f, 0.551f}, {0.369f, 0.789f, 0.383f},
      {0.993f, 0.906f, 0.144f}};
  const double x = std::clamp(f, 0.0, 1.0) * 4.0;
  const int i = std::min(int(x), 3);
  const float t = float(x - i);
  const auto mix = [&](int c) { return stops[i][c] + t * (stops[i + 1][c] - stops[i][c]); };
  return ImGui::ColorConvertFloat4ToU32(ImVec4(mix(0), mix(1), mix(2), 1.0f));
}

bool log_metric(const std::string& m) {
  return m == "max_e_pt" || m == "rms_e_pt" || m == "max_e_z" || m == "rms_e_z" || m == "peak_tau" ||
         m == "radius_max";
}

// The axes whose values a command can carry to a remote sim.
bool travels(const std::string& axis) {
  for (const char* p : {"gains.", "task.", "disturbance.", "actuators.", "estimate.", "law_model."})
    if (axis.starts_with(p)) return true;
  return axis == "law" || axis == "vehicle.preset";
}

const char* kMapMetrics[] = {"t_settle", "exit_time", "max_e_pt", "rms_e_pt", "max_e_z", "rms_e_z", "min_abs_s3",
                             "radius_min", "radius_max", "peak_f", "peak_tau", "saturated_time"};

}  // namespace

void GuiApp::fly_sweep_run(int row) {
  const SweepTable& t = *sweep_;
  Scenario s;
  try {
    s = row_scenario(t, row);
  } catch (const ConfigError& e) {
    seam_.set_notice({fmt::format("sweep run: {}", e.what()), true});
    return;
  }
  sweep_ui_.flying = row;
  if (config_.know_scenario) {
    reset_to(s);
    return;
  }
  // Over --connect a reset travels by name: the base, then the run's settings.
  std::vector<std::string> stays;
  for (const std::string& a : t.axes)
    if (!travels(a)) stays.push_back(a);
  seam_.send(link_, ResetNamed{t.spec.base});
  if (s.vehicle_preset != "paper") seam_.send(link_, SetVehiclePreset{s.vehicle_preset});
  for (const CommandBody& c : std::vector<CommandBody>{SetLaw{s.sim.law}, SetGains{s.gains}, SetTask{s.task},
                                                        SetDisturbance{s.disturbance}, SetActuators{s.actuators},
                                                        SetEstimate{s.estimate}, SetLawModel{s.law_model}})
    seam_.send(link_, c);
  if (!stays.empty()) {
    std::string list;
    for (const std::string& a : stays) list += (list.empty() ? "" : ", ") + a;
    seam_.set_notice({fmt::format("over --connect a reset travels by name: {} stay the base's ({})", list, t.spec.base),
                      false});
  }
}

void GuiApp::sweep_panel(const Viewport& vp) {
  if (!sweep_ && sweep_error_.empty()) return;
  const float font = ImGui::GetFontSize();
  ImGui::SetNextWindowPos(ImVec2(float(vp.x) + 8, float(vp.y + vp.height) - 8), ImGuiCond_FirstUseEver,
                          ImVec2(0, 1));
  ImGui::SetNextWindowSize(ImVec2(std::min(float(vp.width) - 16, font * 30), font * 22), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.92f);
  ImGui::Begin("Sweep map", nullptr, ImGuiWindowFlags_NoSavedSettings);
  if (!sweep_) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.40f, 1), "%s", sweep_error_.c_str());
    ImGui::PopTextWrapPos();
    ImGui::End();
    return;
  }
  const SweepTable& t = *sweep_;
  auto& ui = sweep_ui_;
  ImGui::TextDisabled("%s: %zu runs", t.path.c_str(), t.rows.size());
  const int n_axes = int(t.axes.size());
  std::string axis_items;
  for (const std::string& a : t.axes) axis_items += a + '\0';
  if (n_axes < 2) {
    ImGui::TextDisabled("a map needs two axes; this sweep has one (%s)", t.axes[0].c_str());
    ImGui::End();
    return;
  }
  ImGui::PushItemWidth(font * 11);
  ImGui::Combo("x", &ui.x, axis_items.c_str());
  ImGui::SameLine();
  ImGui::Combo("y", &ui.y, axis_items.c_str());
  std::string metric_items;
  for (const char* m : kMapMetrics) metric_items += std::string(m) + '\0';
  ImGui::Combo("metric", &ui.metric, metric_items.c_str());
  ui.fixed.resize(std::size_t(n_axes));
  const int y_axis = ui.y;
  for (int a = 0; a < n_axes; ++a) {
    if (a == ui.x || a == y_axis) continue;
    const std::vector<std::string>& values = t.values[std::size_t(a)];
    if (ui.fixed[std::size_t(a)].empty() ||
        std::find(values.begin(), values.end(), ui.fixed[std::size_t(a)]) == values.end())
      ui.fixed[std::size_t(a)] = values.front();
    int pick = int(std::find(values.begin(), values.end(), ui.fixed[std::size_t(a)]) - values.begin());
    std::string items;
    for (const std::string& v : values) items += v + '\0';
    if (ImGui::Combo(t.axes[std::size_t(a)].c_str(), &pick, items.c_str())) ui.fixed[std::size_t(a)] = values[std::size_t(pick)];
  }
  ImGui::PopItemWidth();
  if (ui.x == ui.y) {
    ImGui::TextDisabled("pick two different axes");
    ImGui::End();
    return;
  }

  const std::string metric = kMapMetrics[std::clamp(ui.metric, 0, int(std::size(kMapMetrics)) - 1)];
  // The map changes only with the picks: rebuilt then, not every frame (a sweep may hold 10^5 rows).
  if (!ui.map || ui.map_x != ui.x || ui.map_y != y_axis || ui.map_metric != metric || ui.map_fixed != ui.fixed) {
    ui.map = sweep_map(t, ui.x, y_axis, metric, ui.fixed);
    ui.map_x = ui.x, ui.map_y = y_axis, ui.map_metric = metric, ui.map_fixed = ui.fixed;
  }
  const SweepMap& m = *ui.map;
  const bool log = log_metric(metric) && m.lo > 0;
  const auto scale = [&](double v) {
    return log ? (std::log(v) - std::log(m.lo)) / std::max(std::log(m.hi) - std::log(m.lo), 1e-300)
               : (v - m.lo) / (m.hi - m.lo);
  };
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float label_w = font * 4.5f, label_h = font * 1.3f, legend_h = font * 2.8f;
  const float cw = std::max(4.0f, (avail.x - label_w) / float(std::max<std::size_t>(1, m.xs.size())));
  const float ch = std::max(4.0f, (avail.y - label_h - legend_h) / float(std::max<std::size_t>(1, m.ys.size())));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text), grid = IM_COL32(90, 90, 100, 255);
  for (std::size_t i = 0; i < m.xs.size(); ++i)
    for (std::size_t j = 0; j < m.ys.size(); ++j) {
      const MapCell& c = m.cells[i][j];
      // y grows upwards, as on the printed maps.
      const ImVec2 a(origin.x + label_w + float(i) * cw, origin.y + float(m.ys.size() - 1 - j) * ch);
      const ImVec2 b(a.x + cw - 1, a.y + ch - 1);
      const ImVec2 mid((a.x + b.x) / 2 - font * 0.3f, (a.y + b.y) / 2 - font * 0.5f);
      switch (c.state) {
        case CellState::Value: dl->AddRectFilled(a, b, viridis(scale(c.value))); break;
        case CellState::LeftRegularSet:
          dl->AddRectFilled(a, b, metric == "exit_time" ? viridis(scale(c.value)) : IM_COL32(10, 10, 10, 255));
          dl->AddText(mid, IM_COL32(255, 255, 255, 255), "x");
          break;
        case CellState::NoValue:
          if (metric == "exit_time" && c.regular) {
            dl->AddRect(a, b, grid);
            dl->AddText(ImVec2(mid.x - font * 0.2f, mid.y), IM_COL32(90, 200, 110, 255), "ok");
          } else {
            dl->AddRectFilled(a, b, IM_COL32(150, 150, 150, 255));
            dl->AddText(mid, IM_COL32(40, 40, 40, 255), "-");
          }
          break;
        case CellState::Empty: break;
      }
      if (int(c.row) == ui.flying && c.row >= 0) dl->AddRect(a, b, IM_COL32(255, 90, 60, 255), 0, 0, 2.0f);
      if (c.row < 0) continue;
      ImGui::SetCursorScreenPos(a);
      ImGui::PushID(int(i * m.ys.size() + j));
      if (ImGui::InvisibleButton("cell", ImVec2(cw - 1, ch - 1))) fly_sweep_run(c.row);
      if (ImGui::IsItemHovered()) {
        const auto& row = t.rows[std::size_t(c.row)];
        std::string tip;
        for (std::size_t k = 0; k < t.axes.size(); ++k) tip += fmt::format("{} = {}\n", t.axes[k], row[k]);
        const int mc = t.column(metric), ec = t.column("exit_time");
        tip += fmt::format("{} = {}\n", metric, row[std::size_t(mc)].empty() ? "(none)" : row[std::size_t(mc)]);
        tip += row[std::size_t(t.column("regular"))] == "1" ? "regular to the end"
                                                            : fmt::format("left the regular set at {} s ({})",
                                                                          row[std::size_t(ec)],
                                                                          row[std::size_t(t.column("exit_monitor"))]);
        ImGui::SetTooltip("%s\nclick: fly this run", tip.c_str());
      }
      ImGui::PopID();
    }
  // Axis labels: every value that fits its cell; else the first, middle and last.
  const auto shown = [](std::size_t i, std::size_t n, bool all) { return all || i == 0 || i == n / 2 || i + 1 == n; };
  float widest_x = 0;
  for (const std::string& v : m.xs) widest_x = std::max(widest_x, ImGui::CalcTextSize(v.c_str()).x);
  for (std::size_t i = 0; i < m.xs.size(); ++i)
    if (shown(i, m.xs.size(), widest_x < cw - 2))
      dl->AddText(ImVec2(origin.x + label_w + float(i) * cw, origin.y + float(m.ys.size()) * ch + 2), text,
                  m.xs[i].c_str());
  for (std::size_t j = 0; j < m.ys.size(); ++j)
    if (shown(j, m.ys.size(), ch >= font))
      dl->AddText(ImVec2(origin.x, origin.y + float(m.ys.size() - 1 - j) * ch + ch / 2 - font / 2), text,
                  m.ys[j].c_str());
  ImGui::SetCursorScreenPos(ImVec2(origin.x, origin.y + float(m.ys.size()) * ch + label_h));
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("x: %s, y: %s; %s %.3g (dark) .. %.3g (light)%s; x = left the set, - = no value%s; click a cell "
                      "to fly its run",
                      t.axes[std::size_t(ui.x)].c_str(), t.axes[std::size_t(y_axis)].c_str(), metric.c_str(), m.lo,
                      m.hi, log ? ", log" : "", metric == "exit_time" ? ", ok = regular" : "");
  ImGui::PopTextWrapPos();
  report_.sweep_cells = int(m.xs.size() * m.ys.size());
  ImGui::End();
}

}  // namespace sightline::gui
