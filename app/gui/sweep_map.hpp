// `sightline --sweep runs.csv`: a sightline-sweep result as a map the user clicks to fly a run.
// The table and the cells are plain data (no ImGui); panels.cpp draws them. A file that is not
// a sweep this build understands is refused with a reason, never half-read.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/batch/sweep.hpp"

namespace sightline::gui {

struct SweepTable {
  std::string path;                           // runs.csv
  SweepSpec spec;                             // from spec.yaml beside it
  std::vector<std::string> axes;              // the axis columns, in order
  std::vector<std::string> metrics;           // the metric columns (kSweepMetricColumns, then any newer)
  std::vector<std::vector<std::string>> rows;  // every field, as written
  std::vector<std::vector<std::string>> values;  // each axis's distinct values, ordered (axis_values)
  int column(const std::string& name) const;  // -1 if absent
};

// Reads DIR/runs.csv and DIR/spec.yaml. The error names the file, the line and what is wrong (a
// missing metric column, axes that differ from the spec's, a row with too few fields).
struct SweepLoad {
  std::optional<SweepTable> table;
  std::string error;
};
SweepLoad load_sweep_table(const std::string& runs_csv);

// What a map cell shows.
enum class CellState { Value, LeftRegularSet, NoValue, Empty };
struct MapCell {
  CellState state = CellState::Empty;
  double value = 0;  // the metric (for LeftRegularSet under exit_time: the exit time)
  int row = -1;      // the run, -1 for an empty cell
  bool regular = false;  // the run stayed in the regular set
};

// One metric over two axes; the other axes fixed at `fixed` (one value per axis, in axes order;
// entries for x and y are ignored). Cells [x][y], axis values ordered numerically when all are
// numbers, else as they appear.
struct SweepMap {
  std::vector<std::string> xs, ys;
  std::vector<std::vector<MapCell>> cells;
  double lo = 0, hi = 1;  // the range of the values shown
};
std::vector<std::string> axis_values(const SweepTable& t, int axis);  // ordered as above; cached in t.values
SweepMap sweep_map(const SweepTable& t, int x_axis, int y_axis, const std::string& metric,
                   const std::vector<std::string>& fixed);

// The scenario of a row: the spec's base with that row's axis values (what the run flew).
Scenario row_scenario(const SweepTable& t, int row);

}  // namespace sightline::gui
