// The scenario, law and gain flags shared by sightline-sim and sightline (DESIGN.md Sec. 3).
// Flags not given leave the scenario's own values (which default to the paper's).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "core/scenario.hpp"

namespace sightline::app {

struct ScenarioOptions {
  std::string scenario = "orbit";
  std::optional<std::string> law;
  std::optional<double> k_z, k_yaw, k_pitch;
  std::optional<double> dt, duration, control_period;
};

// Registers --scenario, --law, --k-z, --k-yaw, --k-pitch, --dt, --duration, --control-period.
void add_scenario_options(CLI::App& app, ScenarioOptions& o);

// Loads the scenario and applies the flags; throws ConfigError naming the flag and value.
Scenario resolve_scenario(const ScenarioOptions& o);

// Exit codes of DESIGN.md Sec. 3.
inline constexpr int kExitOk = 0, kExitBadInput = 2, kExitIrregular = 3;

// Parses argv; returns an exit code if the program should stop now (--help: 0, errors: 2).
std::optional<int> parse_or_exit(CLI::App& app, int argc, char** argv);

}  // namespace sightline::app
