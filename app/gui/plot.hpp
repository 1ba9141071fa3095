// The plot widget: one function draws a time-series plot of History channels with ImDrawList
// (ImGui 1.86 has no ImPlot). Sliding time window, min/max decimation per pixel column (so the
// cost is bounded by the plot's width, not the history's length), optional log10 |y| axis,
// dashed threshold lines, ticks with units, and a hover read-out. UI thread only.
#pragma once

#include <span>

#include <imgui.h>

#include "app/gui/history.hpp"

namespace sightline::gui {

struct PlotSeries {
  const char* label;  // legend and read-out, e.g. "mu_z [m/s]"
  int channel;        // History channel
  ImU32 color;
};

struct PlotThreshold {
  double value;
  ImU32 color;
  const char* label;
};

struct PlotOptions {
  const char* title = "";
  const char* unit = "";    // y-axis unit, printed after the title
  double t_end = 0;         // right edge of the time window [s]
  double window = 10;       // width of the time window [s]
  float height = 120;       // pixels, including the axes
  bool log_abs = false;     // plot log10 |y|
  bool show_time_labels = true;
  double min_span = 1e-6;   // smallest y range (avoids zooming into round-off noise)
};

// What the widget drew; tests use it to find the curves in a screenshot.
struct PlotResult {
  ImVec2 frame_min, frame_max;  // the data area in screen pixels
  double y_min = 0, y_max = 0;  // the y range shown (log10 units if log_abs)
  bool hovered = false;
  int points_drawn = 0;
  int gaps = 0;                 // holes drawn (samples missing), summed over the series
};

PlotResult plot_widget(const char* id, const History& history, std::span<const PlotSeries> series,
                       std::span<const PlotThreshold> thresholds, const PlotOptions& options);

}  // namespace sightline::gui
