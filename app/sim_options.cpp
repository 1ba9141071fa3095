#include "app/sim_options.hpp"

#include <cmath>
#include <iostream>

#include <fmt/format.h>

namespace sightline::app {

void add_scenario_options(CLI::App& app, ScenarioOptions& o) {
  std::string builtins;
  for (std::string_view b : kBuiltinScenarios) builtins += std::string(b) + " | ";
  app.add_option("--scenario", o.scenario, builtins + "PATH.yaml (schema: README, 'Scenario files')")
      ->capture_default_str();
  app.add_option("--law", o.law, "control law: " + law_list() + " (default: the scenario's, vnhc)");
  app.add_option("--k-z", o.k_z, "altitude residual damping k_z >= 0 [1/s] (default: scenario, 0)");
  app.add_option("--k-yaw", o.k_yaw, "yaw residual damping k_yaw >= 0 [1/s] (default: scenario, 0)");
  app.add_option("--k-pitch", o.k_pitch, "pitch residual damping k_pitch >= 0 [1/s] (default: scenario, 0)");
  app.add_option("--dt", o.dt, "physics step [s] (default: scenario, 0.001)");
  app.add_option("--duration", o.duration, "simulated time [s] (default: scenario, 10)");
  app.add_option("--control-period", o.control_period,
                 "sampled-data mode: hold the input for this long [s]; 0 (default) evaluates the "
                 "law at every RK4 stage");
}

Scenario resolve_scenario(const ScenarioOptions& o) {
  Scenario s = load_scenario(o.scenario);
  const auto finite = [](const char* flag, double v) {
    if (!std::isfinite(v)) throw ConfigError(fmt::format("{}: must be a finite number, got {}", flag, v));
    return v;
  };
  if (o.law) {
    const auto law = parse_law(*o.law);
    if (!law) throw ConfigError(fmt::format("--law: unknown law '{}' ({})", *o.law, law_list()));
    s.sim.law = *law;
  }
  if (o.k_z) s.gains.k_z = finite("--k-z", *o.k_z);
  if (o.k_yaw) s.gains.k_yaw = finite("--k-yaw", *o.k_yaw);
  if (o.k_pitch) s.gains.k_pitch = finite("--k-pitch", *o.k_pitch);
  if (o.dt) s.sim.dt = finite("--dt", *o.dt);
  if (o.duration) s.sim.duration = finite("--duration", *o.duration);
  if (o.control_period) s.sim.control_period = finite("--control-period", *o.control_period);
  validate(s);
  return s;
}

void add_dds_flags(CLI::App& app, net::DdsOptions& o, const std::string& vehicle_help) {
  app.add_option("--domain", o.domain, "DDS domain id (0-232)")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--vehicle-id,--vehicle", o.vehicle_id, vehicle_help)
      ->check([](const std::string& v) {
        return v.size() > 255 ? std::string("at most 255 characters travel over DDS") : std::string();
      })
      ->capture_default_str();
  app.add_option("--qos", o.qos_file, "Fast DDS XML profile file to load instead of the built-in one")
      ->check(CLI::ExistingFile);
}

std::optional<int> parse_or_exit(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\nRun with --help for the list of flags.\n";
    return kExitBadInput;
  }
  return std::nullopt;
}

}  // namespace sightline::app
