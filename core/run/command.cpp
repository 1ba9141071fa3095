#include "core/run/command.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

namespace sightline {

std::string_view command_name(const CommandBody& body) {
  static constexpr std::string_view names[] = {"set-gains", "set-task", "reset", "reset", "set-law",
                                               "pause",     "resume",   "step",  "speed", "kick",
                                               "wind",      "set-actuators", "set-estimate", "set-law-model",
                                               "set-vehicle"};
  static_assert(std::size(names) == std::variant_size_v<CommandBody>);
  return names[body.index()];
}

Scenario resolve_named_reset(const std::string& name) {
  if (name.empty()) throw ConfigError("reset: empty scenario name");
  if (is_builtin_scenario(name)) return builtin_scenario(name);
  const std::filesystem::path p(name);
  bool escapes = p.is_absolute() || name.find('\\') != std::string::npos;
  for (const auto& part : p)
    if (part == "..") escapes = true;
  if (escapes)
    throw ConfigError(fmt::format(
        "reset: scenario '{}' refused: a reset names a built-in ({}) or a YAML file relative to the "
        "sim's working directory, without '..'",
        name, builtin_scenario_list()));
  return load_scenario(name);
}

namespace {

struct Checker {
  const SimSettings& sim;
  std::optional<std::string> operator()(const SetGains& c) const {
    return gains_problem(c.gains, control_step(sim), sim.law);
  }
  std::optional<std::string> operator()(const SetTask& c) const { return task_problem(c.task); }
  std::optional<std::string> operator()(const ResetScenario& c) const {
    try {
      validate(c.scenario);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return std::nullopt;
  }
  std::optional<std::string> operator()(const ResetNamed& c) const {
    try {
      resolve_named_reset(c.name);
    } catch (const std::exception& e) {  // ConfigError, or a YAML/IO error
      return e.what();
    }
    return std::nullopt;
  }
  std::optional<std::string> operator()(const SetLaw&) const { return std::nullopt; }
  std::optional<std::string> operator()(const Pause&) const { return std::nullopt; }
  std::optional<std::string> operator()(const Resume&) const { return std::nullopt; }
  std::optional<std::string> operator()(const StepOnce& c) const {
    if (c.count < 1 || c.count > kMaxStepCount)
      return fmt::format("step.count must be in [1, {}], got {}", kMaxStepCount, c.count);
    return std::nullopt;
  }
  std::optional<std::string> operator()(const SetSpeed& c) const {
    if (!std::isfinite(c.speed) || c.speed < kMinSpeed || c.speed > kMaxSpeed)
      return fmt::format("speed must be in [{}, {}], got {}", kMinSpeed, kMaxSpeed, c.speed);
    return std::nullopt;
  }
  std::optional<std::string> operator()(const ApplyKick& c) const {
    if (!c.kick.delta_v.allFinite() || !c.kick.delta_angle.allFinite()) return "kick must be finite";
    if (c.kick.delta_v.norm() > kMaxKickSpeed)
      return fmt::format("kick.delta_v must be at most {} m/s, got {}", kMaxKickSpeed, c.kick.delta_v.norm());
    if (c.kick.delta_angle.norm() > kMaxKickAngle)
      return fmt::format("kick.delta_angle must be at most {} rad, got {}", kMaxKickAngle, c.kick.delta_angle.norm());
    return std::nullopt;
  }
  std::optional<std::string> operator()(const SetDisturbance& c) const {
    return disturbance_problem(c.disturbance, sim.dt);
  }
  std::optional<std::string> operator()(const SetActuators& c) const {
    return actuators_problem(c.actuators, 0.0);  // the hover thrust is checked at apply time
  }
  std::optional<std::string> operator()(const SetEstimate& c) const { return estimate_problem(c.estimate, sim.dt); }
  std::optional<std::string> operator()(const SetLawModel& c) const { return law_model_problem(c.model); }
  std::optional<std::string> operator()(const SetVehiclePreset& c) const {
    for (std::string_view p : kVehiclePresets)
      if (p == c.preset) return std::nullopt;
    return fmt::format("vehicle.preset: unknown preset '{}' ({})", c.preset, vehicle_preset_list());
  }
};

}  // namespace

std::optional<std::string> command_problem(const CommandBody& c, const SimSettings& sim) {
  return std::visit(Checker{sim}, c);
}

}  // namespace sightline
