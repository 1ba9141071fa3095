#include "app/sim_options.hpp"

#include <cmath>
#include <iostream>

#include <fmt/format.h>

namespace sightline::app {

void add_scenario_options(CLI::App& app, ScenarioOptions& o) {
  std::string builtins;
  for (std::string_view b : kBuiltinScenarios) builtins += std::string(b) + " | ";
  app.add_option("--scenario", o.scenario, builtins + "PATH.yaml (schema: docs/formats.md, 'Scenario files')")
      ->capture_default_str();
  app.add_option("--law", o.law,
                 fmt::format("control law: {} (default: the scenario's sim.law; a built-in scenario "
                             "flies {})", law_list(), law_name(o.default_law)));
  for (int i = 0; i < kGainCount; ++i)
    app.add_option(cli_flag(kGainSpecs[i]), o.gains[i],
                   gain_help(kGainSpecs[i]) + " (default: the scenario's, else the law's)")
        ->group("Gains");
  app.add_option("--wind", o.wind, "constant wind force X,Y,Z, world frame [N] (the law does not see it)")
      ->delimiter(',')->expected(3)->group("Disturbance");
  app.add_option("--gust", o.gust, "gust amplitude X,Y,Z [N]: adds gust * sin(2 pi t / T)")
      ->delimiter(',')->expected(3)->group("Disturbance");
  app.add_option("--gust-period", o.gust_period, "gust period T [s], at least 10 dt (default: scenario, 2)")
      ->group("Disturbance");
  app.add_option("--dt", o.dt, "physics step [s] (default: scenario, 0.001)");
  app.add_option("--duration", o.duration, "simulated time [s] (default: scenario, 10)");
  app.add_option("--control-period", o.control_period,
                 "sampled-data mode: hold the input for this long [s]; 0 (default) evaluates the "
                 "law at every RK4 stage");
}

std::string gain_help(const GainSpec& g) {
  std::string laws;
  for (LawKind k : kAllLaws)
    if (law_uses(k, g)) laws += (laws.empty() ? "" : ", ") + std::string(law_name(k));
  return fmt::format("{} [{}], >= 0; used by {}", g.meaning, unit_text(g.unit), laws);
}

Scenario resolve_scenario(const ScenarioOptions& o) {
  Scenario s = load_scenario(o.scenario);
  const auto finite = [](const char* flag, double v) {
    if (!std::isfinite(v)) throw ConfigError(fmt::format("{}: must be a finite number, got {}", flag, v));
    return v;
  };
  for (int i = 0; i < kGainCount; ++i)
    if (o.gains[i]) {
      s.gains.*kGainSpecs[i].field = finite(cli_flag(kGainSpecs[i]).c_str(), *o.gains[i]);
      s.gains_given |= 1u << i;
    }
  if (o.law) {
    const auto law = parse_law(*o.law);
    if (!law) throw ConfigError(fmt::format("--law: unknown law '{}' ({})", *o.law, law_list()));
    choose_law(s, *law);
  } else if (is_builtin_scenario(o.scenario)) {
    choose_law(s, o.default_law);
  } else {
    choose_law(s, s.sim.law);  // flags' gains over the file's law defaults
  }
  const auto vec3 = [&](const char* flag, const std::vector<double>& v) {
    return Vec3(finite(flag, v[0]), finite(flag, v[1]), finite(flag, v[2]));
  };
  if (!o.wind.empty()) s.disturbance.wind = vec3("--wind", o.wind);
  if (!o.gust.empty()) s.disturbance.gust_amplitude = vec3("--gust", o.gust);
  if (o.gust_period) s.disturbance.gust_period = finite("--gust-period", *o.gust_period);
  if (o.dt) s.sim.dt = finite("--dt", *o.dt);
  if (o.duration) s.sim.duration = finite("--duration", *o.duration);
  if (o.control_period) s.sim.control_period = finite("--control-period", *o.control_period);
  // A gain a flag gave and validation refuses: the message names the flag too.
  if (const auto problem = gains_problem(s.gains, control_step(s.sim), s.sim.law))
    for (int i = 0; i < kGainCount; ++i)
      if (o.gains[i] && problem->starts_with("gains." + std::string(kGainSpecs[i].key) + " "))
        throw ConfigError(cli_flag(kGainSpecs[i]) + ": " + *problem);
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
  app.add_option("--fault-drop-data", o.fault_drop_data_percent,
                 "testing: lose PCT % of the UDP datagrams with data this process sends, at random (Fast DDS's "
                 "test UDP transport, which then replaces SHM and UDP; docs/reliability.md)")
      ->check(CLI::Range(0u, 100u))
      ->group("Fault injection");
  app.add_option("--security", o.security_dir,
                 "DDS Security: an enclave directory (SROS2 layout: identity_ca.cert.pem, cert.pem, key.pem, "
                 "permissions_ca.cert.pem, governance.p7s, permissions.p7s; scripts/keystore.sh makes one). "
                 "Default: ROS_SECURITY_ENABLE/KEYSTORE/ENCLAVE if set, else none");
  app.add_option("--discovery-server", o.discovery_server,
                 "HOST:PORT[;HOST:PORT...] of Fast DDS Discovery Servers (fast-discovery-server -i ID "
                 "-l HOST -p PORT; the position in the list is the ID) to discover peers through, "
                 "instead of multicast (default: the ROS_DISCOVERY_SERVER variable, if set)")
      ->check([](const std::string& v) {
        for (std::size_t start = 0; start <= v.size();) {
          const std::size_t end = std::min(v.find(';', start), v.size());
          const std::string one = v.substr(start, end - start);
          const std::size_t colon = one.rfind(':');
          if (colon == std::string::npos || colon == 0) return "expected HOST:PORT, got '" + one + "'";
          try {
            std::size_t used = 0;
            const int port = std::stoi(one.substr(colon + 1), &used);
            if (used != one.size() - colon - 1 || port < 1 || port > 65535) throw std::out_of_range("port");
          } catch (const std::exception&) {
            return "expected a port in [1, 65535] after ':' in '" + one + "'";
          }
          start = end + 1;
        }
        return std::string();
      });
}

void add_ros2_flags(CLI::App& app, bool& enabled, net::Ros2Options& o) {
  CLI::Option* flag = app.add_flag("--ros2", enabled,
                                   "also publish ROS 2 topics (odom, tf, markers, wrench, task, clock; "
                                   "docs/ros2.md) for rviz2, Foxglove, PlotJuggler, ros2 topic echo");
  app.add_option("--ros2-rate", o.rate_hz,
                 "with --ros2: publish odom, tf, wrench, task and clock at HZ of sim time (markers at most 10 Hz)")
      ->check([](const std::string& v) {
        try {
          std::size_t used = 0;
          const double hz = std::stod(v, &used);
          if (used != v.size()) return std::string("must be a number in [0.1, 10000] Hz, got '" + v + "'");
          const std::string p = net::ros2_rate_problem(hz);
          return p.empty() ? p : p + ", got '" + v + "'";
        } catch (const std::exception&) {
          return std::string("must be a number in [0.1, 10000] Hz, got '" + v + "'");
        }
      })
      ->needs(flag)
      ->capture_default_str();
  app.add_option("--ros-namespace", o.ros_namespace, "with --ros2: NS of the topics /NS/<vehicle-id>/...")
      ->check([](const std::string& v) {
        const std::string p = net::ros2_namespace_problem(v);
        return p.empty() ? p : "'" + v + "' is not a ROS 2 namespace: " + p;
      })
      ->needs(flag)
      ->capture_default_str();
}

std::string ros2_flags_problem(bool enabled, const net::DdsOptions& dds) {
  if (!enabled) return {};
  if (const std::string p = net::ros2_token_problem(dds.vehicle_id); !p.empty())
    return "--vehicle-id '" + dds.vehicle_id + "': with --ros2 it is part of ROS 2 topic and frame names: " + p;
  return {};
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
