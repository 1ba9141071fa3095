// A sweep: one base scenario, axes over its keys, one summary row per run (docs/sweeps.md).
// The spec is read and every run's scenario built and validated before anything flies, so a bad
// grid point is an error naming the axis and the value, not a surprise an hour in.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/batch/comparison.hpp"
#include "core/run/scenario.hpp"

namespace sightline {

// One axis: a scenario key as a dotted path ("gains.k_z", "initial.orbit.vertical_speed",
// "disturbance.wind[0]"), or "law" (sim.law), and its values as the YAML scalars written into
// the scenario (numbers in shortest round-trip form, so the CSV reads back the double flown).
struct SweepAxis {
  std::string path;
  std::vector<std::string> values;  // grid: every point; random: the list to pick from (if a list)
  enum class Kind { List, Linear, Log } kind = Kind::List;
  double lo = 0, hi = 0;  // Linear/Log: the range (random draws are uniform, or log-uniform, in it)
};

struct SweepSpec {
  std::string source;        // the spec file, for messages
  std::string base;          // a built-in name or a scenario file (relative to the spec's folder)
  double duration = -1;      // s; < 0: the base's sim.duration
  double threshold = kSettleThreshold;
  bool random = false;       // runs: grid (false) or {random: count, seed}
  std::uint64_t random_count = 0, random_seed = 1;
  std::vector<SweepAxis> axes;
};

struct SweepRun {
  std::vector<std::string> values;  // one per axis, as written into the scenario and the CSV
  Scenario scenario;
};

// Throws ConfigError naming the key (or the axis) and the value.
SweepSpec parse_sweep_spec(const std::string& text, const std::string& source);
SweepSpec load_sweep_spec(const std::string& path);

std::uint64_t sweep_run_count(const SweepSpec& spec);
// Run `index`'s axis values: grid runs with the first axis slowest, random runs by their draw
// (a pure function of the seed, the run and the axis, so a shard draws what the whole sweep would).
std::vector<std::string> sweep_run_values(const SweepSpec& spec, std::uint64_t index);

// Builds runs' scenarios: the base is read once, each run is the base with its values written in,
// read and validated as a scenario file (ConfigError: "run 17 (gains.k_z = 600): ..."). Safe to
// call from several threads at once (it only reads its own state).
class SweepBuilder {
 public:
  explicit SweepBuilder(const SweepSpec& spec);
  // fast_scenario() when it answers, else yaml_scenario().
  Scenario scenario(std::uint64_t index, const std::vector<std::string>& values) const;
  // Without YAML: the base's Scenario with the values written into their fields and validated
  // (a few us). nullopt when an axis is not a plain number, a gain or the law, or the result
  // does not validate: then only the YAML path, which words the error, decides.
  std::optional<Scenario> fast_scenario(const std::vector<std::string>& values) const;
  // The reference: the base's YAML with the values written in, read as a scenario file.
  Scenario yaml_scenario(std::uint64_t index, const std::vector<std::string>& values) const;
 private:
  const SweepSpec& spec_;
  struct Base;
  std::shared_ptr<const Base> base_;
};

// Every run (of one shard: index % shards == only_shard), built and validated.
std::vector<SweepRun> build_sweep_runs(const SweepSpec& spec, std::uint64_t only_shard = 0,
                                       std::uint64_t shards = 1);

// One run's scenario from its axis values (as runs.csv holds them): what the GUI flies when a
// map cell is clicked.
Scenario sweep_scenario(const SweepSpec& spec, const std::vector<std::string>& values);
// The spec's text with a file base made absolute, so a copy beside runs.csv (DIR/spec.yaml)
// still finds it.
std::string resolved_spec_yaml(const std::string& text, const SweepSpec& spec);

// runs.csv: the axes under their dotted names, then these metric columns.
inline constexpr const char* kSweepMetricColumns[] = {
    "regular", "exit_time", "exit_monitor", "max_e_pt", "rms_e_pt", "max_e_z", "rms_e_z", "t_settle",
    "min_abs_s3", "radius_min", "radius_max", "peak_f", "peak_tau", "saturated_time"};
std::string sweep_csv_header(const SweepSpec& spec);  // no newline
std::string sweep_csv_row(const std::vector<std::string>& values, const RunSummary& r);  // no newline

// A shard's file carries two leading columns, `run` (the index in the whole sweep) and `runs`
// (their number), so that merge can put the rows back in order and see a shard missing.
inline constexpr const char* kShardColumns = "run,runs,";
// Joins shard files into the bytes the unsharded sweep writes. Throws ConfigError naming the
// file and line (different headers, a run twice, a run missing).
std::string merge_sweep_shards(const std::vector<std::string>& paths);

// The YAML text of a built-in scenario (what builtin_scenario() builds), so a sweep can lay its
// axes over it as over a file.
std::string builtin_scenario_yaml(const std::string& name);

}  // namespace sightline
