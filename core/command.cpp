#include "core/command.hpp"

#include <cmath>

#include <fmt/format.h>

namespace sightline {

std::string_view command_name(const CommandBody& body) {
  static constexpr std::string_view names[] = {"set-gains", "set-task", "reset", "set-law", "pause",
                                               "resume",    "step",     "speed", "kick"};
  return names[body.index()];
}

namespace {

struct Checker {
  double dt;
  std::optional<std::string> operator()(const SetGains& c) const { return gains_problem(c.gains, dt); }
  std::optional<std::string> operator()(const SetTask& c) const { return task_problem(c.task); }
  std::optional<std::string> operator()(const ResetScenario& c) const {
    try {
      validate(c.scenario);
    } catch (const ConfigError& e) {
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
};

}  // namespace

bool apply_to_simulation(Simulation& sim, const CommandBody& c) {
  struct Visitor {
    Simulation& sim;
    bool operator()(const SetGains& c) { return sim.set_gains(c.gains), true; }
    bool operator()(const SetTask& c) { return sim.set_task(c.task), true; }
    bool operator()(const SetLaw& c) { return sim.set_law(c.law), true; }
    bool operator()(const ApplyKick& c) { return sim.apply_kick(c.kick), true; }
    bool operator()(const ResetScenario& c) { return sim.reset(c.scenario), true; }
    bool operator()(const Pause&) { return false; }
    bool operator()(const Resume&) { return false; }
    bool operator()(const StepOnce&) { return false; }
    bool operator()(const SetSpeed&) { return false; }
  };
  return std::visit(Visitor{sim}, c);
}

std::optional<std::string> command_problem(const CommandBody& c, double dt) {
  return std::visit(Checker{dt}, c);
}

}  // namespace sightline
