// The scenario, law, gain and wind flags shared by sightline-sim, sightline-compare and sightline
// (DESIGN.md Sec. 3). Flags not given leave the scenario's own values; gains neither the file nor
// a flag gives follow the law's defaults (default_gains).
#pragma once

#include "app/exit_codes.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/run/scenario.hpp"
#include "dds/dds_options.hpp"
#include "dds/ros2_options.hpp"

namespace sightline::app {

struct ScenarioOptions {
  std::string scenario = "orbit";
  std::optional<std::string> law;
  LawKind default_law = LawKind::Vnhc;  // for a built-in scenario flown without --law
  std::array<std::optional<double>, kGainCount> gains;  // one per kGainSpecs row
  std::optional<double> dt, duration, control_period;
  std::vector<double> wind, gust;  // 3 numbers each when given
  std::optional<double> gust_period;
};

// Registers --scenario, --law, one flag per gain (--k-z, --k-roll, --lambda-z, --k-position, ...),
// --dt, --duration, --control-period, --wind, --gust, --gust-period.
void add_scenario_options(CLI::App& app, ScenarioOptions& o);

// "<meaning> [unit], >= 0; used by <laws>": the --help line of a gain flag (sim, GUI, cmd).
std::string gain_help(const GainSpec& g);

// Loads the scenario and applies the flags; throws ConfigError naming the flag and value.
Scenario resolve_scenario(const ScenarioOptions& o);

// The flags every DDS tool shares: --domain, --vehicle-id (alias --vehicle), --qos,
// --discovery-server. `vehicle_help`
// says what the id means for this tool.
void add_dds_flags(CLI::App& app, net::DdsOptions& o, const std::string& vehicle_help);

// --ros2 (sets `enabled`), --ros2-rate HZ and --ros-namespace NS (docs/ros2.md). After
// parsing, ros2_flags_problem() checks what CLI11 cannot: the vehicle id as a ROS name part.
void add_ros2_flags(CLI::App& app, bool& enabled, net::Ros2Options& o);
// "" or the message (naming the flag and the value) for a bad combination of the flags.
std::string ros2_flags_problem(bool enabled, const net::DdsOptions& dds);

// Parses argv; returns an exit code if the program should stop now (--help: 0, errors: 2).
std::optional<int> parse_or_exit(CLI::App& app, int argc, char** argv);

}  // namespace sightline::app
