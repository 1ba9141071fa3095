#include "app/gui/sweep_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace sightline::gui {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::stringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

int SweepTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < axes.size(); ++i)
    if (axes[i] == name) return int(i);
  for (std::size_t i = 0; i < metrics.size(); ++i)
    if (metrics[i] == name) return int(axes.size() + i);
  return -1;
}

SweepLoad load_sweep_table(const std::string& runs_csv) {
  SweepLoad r;
  std::ifstream in(runs_csv);
  if (!in) {
    r.error = fmt::format("{}: cannot read it", runs_csv);
    return r;
  }
  SweepTable t;
  t.path = runs_csv;
  std::string line;
  if (!std::getline(in, line)) {
    r.error = fmt::format("{}: empty (no header)", runs_csv);
    return r;
  }
  const std::vector<std::string> header = split(line);
  const auto regular = std::find(header.begin(), header.end(), "regular");
  if (regular == header.end()) {
    r.error = fmt::format("{}: line 1: no 'regular' column: not a sightline-sweep runs.csv (a shard? merge it first)",
                          runs_csv);
    return r;
  }
  t.axes.assign(header.begin(), regular);
  t.metrics.assign(regular, header.end());
  for (const char* m : kSweepMetricColumns)
    if (std::find(t.metrics.begin(), t.metrics.end(), m) == t.metrics.end()) {
      r.error = fmt::format("{}: line 1: no '{}' column (from another version of sightline-sweep?)", runs_csv, m);
      return r;
    }
  for (int n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> f = split(line);
    if (f.size() != header.size()) {
      r.error = fmt::format("{}: line {}: {} fields, the header has {}", runs_csv, n, f.size(), header.size());
      return r;
    }
    t.rows.push_back(std::move(f));
  }
  const std::string spec_path = (std::filesystem::path(runs_csv).parent_path() / "spec.yaml").string();
  try {
    t.spec = load_sweep_spec(spec_path);
  } catch (const ConfigError& e) {
    r.error = fmt::format("{} (sightline-sweep writes it beside runs.csv; the map needs it to fly a run)", e.what());
    return r;
  }
  std::vector<std::string> spec_axes;
  for (const SweepAxis& a : t.spec.axes) spec_axes.push_back(a.path);
  if (spec_axes != t.axes) {
    r.error = fmt::format("{}: its axes are not those of {} (another sweep's spec?)", runs_csv, spec_path);
    return r;
  }
  for (int a = 0; a < int(t.axes.size()); ++a) t.values.push_back(axis_values(t, a));
  r.table = std::move(t);
  return r;
}

std::vector<std::string> axis_values(const SweepTable& t, int axis) {
  std::vector<std::string> seen;
  for (const auto& row : t.rows)
    if (std::find(seen.begin(), seen.end(), row[std::size_t(axis)]) == seen.end()) seen.push_back(row[std::size_t(axis)]);
  if (std::all_of(seen.begin(), seen.end(), [](const std::string& s) { return number(s).has_value(); }))
    std::sort(seen.begin(), seen.end(), [](const std::string& a, const std::string& b) { return *number(a) < *number(b); });
  return seen;
}

SweepMap sweep_map(const SweepTable& t, int x_axis, int y_axis, const std::string& metric,
                   const std::vector<std::string>& fixed) {
  SweepMap m;
  m.xs = t.values[std::size_t(x_axis)];
  m.ys = t.values[std::size_t(y_axis)];
  m.cells.assign(m.xs.size(), std::vector<MapCell>(m.ys.size()));
  const int mc = t.column(metric), rc = t.column("regular");
  bool any = false;
  double lo = 0, hi = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    bool match = true;
    for (std::size_t a = 0; a < t.axes.size() && match; ++a)
      if (int(a) != x_axis && int(a) != y_axis && a < fixed.size() && !fixed[a].empty()) match = row[a] == fixed[a];
    if (!match) continue;
    const auto xi = std::find(m.xs.begin(), m.xs.end(), row[std::size_t(x_axis)]) - m.xs.begin();
    const auto yi = std::find(m.ys.begin(), m.ys.end(), row[std::size_t(y_axis)]) - m.ys.begin();
    MapCell& c = m.cells[std::size_t(xi)][std::size_t(yi)];
    c.row = int(r);
    const bool left = row[std::size_t(rc)] == "0";
    c.regular = !left;
    const std::optional<double> v = mc < 0 ? std::nullopt : number(row[std::size_t(mc)]);
    // A run that left the set has partial figures: shown as "left", except its exit time.
    if (left && !(metric == "exit_time" && v)) {
      c.state = CellState::LeftRegularSet;
    } else if (!v) {
      c.state = CellState::NoValue;
    } else {
      c.state = left ? CellState::LeftRegularSet : CellState::Value;
      c.value = *v;
      lo = any ? std::min(lo, *v) : *v;
      hi = any ? std::max(hi, *v) : *v;
      any = true;
    }
  }
  m.lo = lo;
  m.hi = hi > lo ? hi : lo + 1;
  return m;
}

Scenario row_scenario(const SweepTable& t, int row) {
  const auto& r = t.rows.at(std::size_t(row));
  return sweep_scenario(t.spec, std::vector<std::string>(r.begin(), r.begin() + std::ptrdiff_t(t.axes.size())));
}

}  // namespace sightline::gui
