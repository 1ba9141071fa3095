#include "app/gui/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace sightline::gui {

namespace {

double transform(float v, bool log_abs) {
  if (!log_abs) return double(v);
  return std::log10(std::max(std::abs(double(v)), 1e-16));
}

// 1, 2 or 5 times a power of ten, near `raw`.
double nice_step(double raw) {
  if (!(raw > 0) || !std::isfinite(raw)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * p;
}

void format_tick(char* buf, std::size_t n, double v, double step, bool log_abs) {
  if (log_abs) {
    std::snprintf(buf, n, "1e%d", int(std::lround(v)));
    return;
  }
  if (std::abs(v) < step * 1e-6) {
    std::snprintf(buf, n, "0");
    return;
  }
  const double a = std::abs(v);
  if (a >= 1e-3 && a < 1e5) {
    // Fixed point with as many decimals as the step needs.
    const int decimals = std::clamp(int(-std::floor(std::log10(step) + 1e-9)), 0, 6);
    std::snprintf(buf, n, "%.*f", decimals, v);
  } else {
    const int digits = std::clamp(int(std::floor(std::log10(a))) - int(std::floor(std::log10(step) + 1e-9)) + 1, 1, 6);
    std::snprintf(buf, n, "%.*e", digits - 1, v);
  }
}

void dashed_hline(ImDrawList* dl, float x0, float x1, float y, ImU32 col) {
  for (float x = x0; x < x1; x += 9.0f) dl->AddLine(ImVec2(x, y), ImVec2(std::min(x + 5.0f, x1), y), col, 1.5f);
}

}  // namespace

PlotResult plot_widget(const char* id, const History& history, std::span<const PlotSeries> series,
                       std::span<const PlotThreshold> thresholds, const PlotOptions& o) {
  PlotResult res;
  ImGui::PushID(id);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 pos = ImGui::GetCursorScreenPos();
  const float width = std::max(ImGui::GetContentRegionAvail().x, 60.0f);
  const float font = ImGui::GetFontSize();
  ImGui::InvisibleButton("##plot", ImVec2(width, o.height));
  res.hovered = ImGui::IsItemHovered();

  const float left = std::floor(font * 4.0f);
  const ImVec2 fmin(std::floor(pos.x + left), std::floor(pos.y + font + 4));
  const ImVec2 fmax(std::floor(pos.x + width - 2), std::floor(pos.y + o.height - (o.show_time_labels ? font + 3 : 3)));
  res.frame_min = fmin;
  res.frame_max = fmax;
  const float fw = std::max(fmax.x - fmin.x, 1.0f), fh = std::max(fmax.y - fmin.y, 1.0f);

  // Time window: the last `window` seconds, or [0, window] while the run is younger.
  double t1 = o.t_end, t0 = t1 - o.window;
  if (t0 < 0) {
    t0 = 0;
    t1 = o.window;
  }
  std::size_t lo = history.lower_bound(t0), hi = std::min(history.lower_bound(t1) + 1, history.size());
  if (lo > 0) --lo;
  if (hi < lo) hi = lo;

  // y range over what is visible, plus the thresholds.
  double ymin = INFINITY, ymax = -INFINITY;
  for (const PlotSeries& s : series)
    for (std::size_t i = lo; i < hi; ++i) {
      const double y = transform(history.value(s.channel, i), o.log_abs);
      if (!std::isfinite(y)) continue;
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
  for (const PlotThreshold& th : thresholds) {
    const double y = o.log_abs ? std::log10(std::max(std::abs(th.value), 1e-16)) : th.value;
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
  if (!(ymin <= ymax)) ymin = 0, ymax = 1;
  const double min_span = o.log_abs ? 1.0 : o.min_span;
  if (ymax - ymin < min_span) {
    const double c = 0.5 * (ymin + ymax);
    ymin = c - 0.5 * min_span;
    ymax = c + 0.5 * min_span;
  }
  const double pad = 0.08 * (ymax - ymin);
  ymin -= pad;
  ymax += pad;
  res.y_min = ymin;
  res.y_max = ymax;
  const auto to_x = [&](double t) { return fmin.x + float((t - t0) / (t1 - t0)) * fw; };
  const auto to_y = [&](double y) { return fmax.y - float((y - ymin) / (ymax - ymin)) * fh; };

  // Frame, grid and ticks.
  const ImU32 grid = IM_COL32(255, 255, 255, 22), text = IM_COL32(190, 195, 205, 255);
  dl->AddRectFilled(fmin, fmax, IM_COL32(18, 20, 26, 255));
  char buf[32];
  {
    double step = nice_step((ymax - ymin) / std::max(2.0, double(fh) / (2.2 * font)));
    // Keep labels at least ~1.3 lines apart, however short the plot.
    for (int i = 0; i < 8 && step / (ymax - ymin) * double(fh) < 1.3 * double(font); ++i) step = nice_step(step * 2.1);
    if (o.log_abs) step = std::max(1.0, std::round(step));
    for (double y = std::ceil(ymin / step) * step; y <= ymax; y += step) {
      const float py = std::round(to_y(y)) + 0.5f;
      dl->AddLine(ImVec2(fmin.x, py), ImVec2(fmax.x, py), grid);
      format_tick(buf, sizeof buf, y, step, o.log_abs);
      const ImVec2 ts = ImGui::CalcTextSize(buf);
      dl->AddText(ImVec2(fmin.x - ts.x - 4, py - 0.5f * ts.y), text, buf);
    }
  }
  {
    const double step = nice_step((t1 - t0) / std::max(2.0, double(fw) / (4.5 * font)));
    for (double t = std::ceil(t0 / step) * step; t <= t1 + 1e-9; t += step) {
      const float px = std::round(to_x(t)) + 0.5f;
      dl->AddLine(ImVec2(px, fmin.y), ImVec2(px, fmax.y), grid);
      if (o.show_time_labels) {
        format_tick(buf, sizeof buf, t, step, false);
        if (t + step > t1 + 1e-9) std::snprintf(buf + std::strlen(buf), sizeof buf - std::strlen(buf), " s");
        const ImVec2 ts = ImGui::CalcTextSize(buf);
        dl->AddText(ImVec2(std::clamp(px - 0.5f * ts.x, fmin.x, fmax.x - ts.x), fmax.y + 2), text, buf);
      }
    }
  }

  // Title with unit, then a colour legend (clipped to the widget).
  dl->PushClipRect(pos, ImVec2(pos.x + width, pos.y + o.height), true);
  {
    float x = pos.x + 2;
    if (o.unit && *o.unit)
      std::snprintf(buf, sizeof buf, "%s [%s]", o.title, o.unit);
    else
      std::snprintf(buf, sizeof buf, "%s", o.title);
    dl->AddText(ImVec2(x, pos.y), IM_COL32(235, 238, 245, 255), buf);
    x += ImGui::CalcTextSize(buf).x + font;
    for (const PlotSeries& s : series) {
      dl->AddRectFilled(ImVec2(x, pos.y + 0.35f * font), ImVec2(x + 0.9f * font, pos.y + 0.65f * font), s.color);
      x += font * 1.1f;
      dl->AddText(ImVec2(x, pos.y), text, s.label);
      x += ImGui::CalcTextSize(s.label).x + 0.8f * font;
    }
    if (o.log_abs) dl->AddText(ImVec2(x, pos.y), IM_COL32(150, 155, 165, 255), "(log10 |y|)");
  }
  dl->PopClipRect();

  dl->PushClipRect(fmin, fmax, true);
  for (const PlotThreshold& th : thresholds) {
    const double y = o.log_abs ? std::log10(std::max(std::abs(th.value), 1e-16)) : th.value;
    dashed_hline(dl, fmin.x, fmax.x, to_y(y), th.color);
  }

  // Curves: raw points when sparse, else the min and max of each pixel column in time order.
  // ImGui's thick polyline turns a (nearly) zero-length segment into a spike at its miter, so
  // points within half a pixel of the previous one are dropped, and a column whose min and max
  // are less than a pixel apart is one point: a constant signal draws a flat line.
  static thread_local std::vector<ImVec2> pts;
  const auto add = [&](float x, float y) {
    if (!pts.empty() && std::abs(pts.back().x - x) < 0.5f && std::abs(pts.back().y - y) < 0.5f) return;
    pts.emplace_back(x, y);
  };
  const int columns = int(fw);
  for (const PlotSeries& s : series) {
    pts.clear();
    // Samples that never arrived are a hole in the curve, not a straight line across it.
    const auto draw = [&] {
      if (pts.size() >= 2) dl->AddPolyline(pts.data(), int(pts.size()), s.color, 0, 2.0f);
      res.points_drawn += int(pts.size());
      pts.clear();
    };
    if (hi - lo <= std::size_t(2 * columns)) {
      for (std::size_t i = lo; i < hi; ++i) {
        if (history.gap_before(i)) {
          draw();
          res.gaps += 1;
        }
        const double y = transform(history.value(s.channel, i), o.log_abs);
        if (std::isfinite(y)) add(to_x(history.time(i)), to_y(y));
      }
    } else {
      int col = -1;
      double mn = 0, mx = 0;
      std::size_t imn = 0, imx = 0;
      const auto flush = [&] {
        if (col < 0) return;
        const float x = fmin.x + float(col) + 0.5f;
        const float ymn = to_y(mn), ymx = to_y(mx);
        if (std::abs(ymn - ymx) < 1.0f) {
          add(x, 0.5f * (ymn + ymx));
        } else if (imn <= imx) {
          add(x, ymn);
          add(x, ymx);
        } else {
          add(x, ymx);
          add(x, ymn);
        }
      };
      for (std::size_t i = lo; i < hi; ++i) {
        if (history.gap_before(i)) {
          flush();
          draw();
          col = -1;
          res.gaps += 1;
        }
        const double y = transform(history.value(s.channel, i), o.log_abs);
        if (!std::isfinite(y)) continue;
        const int c = int(std::clamp((history.time(i) - t0) / (t1 - t0) * double(fw), -1.0, double(columns)));
        if (c != col) {
          flush();
          col = c;
          mn = mx = y;
          imn = imx = i;
        } else {
          if (y < mn) mn = y, imn = i;
          if (y > mx) mx = y, imx = i;
        }
      }
      flush();
    }
    draw();
  }
  dl->PopClipRect();
  dl->AddRect(fmin, fmax, IM_COL32(255, 255, 255, 50));

  // Hover read-out: the sample under the mouse.
  if (res.hovered && history.size() > 0) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    if (m.x >= fmin.x && m.x <= fmax.x) {
      const double t = t0 + double(m.x - fmin.x) / fw * (t1 - t0);
      std::size_t i = std::min(history.lower_bound(t), history.size() - 1);
      if (i > 0 && std::abs(history.time(i - 1) - t) < std::abs(history.time(i) - t)) --i;
      const float px = to_x(history.time(i));
      dl->AddLine(ImVec2(px, fmin.y), ImVec2(px, fmax.y), IM_COL32(255, 255, 255, 120));
      ImGui::BeginTooltip();
      ImGui::Text("t = %.3f s", history.time(i));
      for (const PlotSeries& s : series)
        ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(s.color), "%s = %.6g", s.label, double(history.value(s.channel, i)));
      ImGui::EndTooltip();
    }
  }
  ImGui::PopID();
  return res;
}

}  // namespace sightline::gui
