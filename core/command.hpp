// Commands into the sim thread: every change the GUI, a DDS peer or a test makes to a
// running simulation is one of these, validated before it is queued.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "core/simulation.hpp"

namespace sightline {

struct SetGains { Gains gains; };
struct SetTask { Task task; };
struct ResetScenario { Scenario scenario; };
struct SetLaw { LawKind law; };
struct Pause {};
struct Resume {};
struct StepOnce { std::uint32_t count = 1; };  // while paused: advance this many steps (ignored while running)
struct SetSpeed { double speed = 1.0; };       // real-time multiplier
struct ApplyKick { Kick kick; };

using CommandBody = std::variant<SetGains, SetTask, ResetScenario, SetLaw, Pause, Resume, StepOnce,
                                 SetSpeed, ApplyKick>;

struct Command {
  std::uint64_t id = 0;
  CommandBody body;
};

struct CommandAck {
  std::uint64_t id = 0;
  bool accepted = false;
  std::string reason;  // why it was refused (empty when accepted)
};

std::string_view command_name(const CommandBody& body);

inline constexpr double kMinSpeed = 0.01, kMaxSpeed = 1000.0;
inline constexpr double kMaxKickSpeed = 10.0;   // m/s
inline constexpr double kMaxKickAngle = 1.0;    // rad
inline constexpr std::uint32_t kMaxStepCount = 1000000;

// Applies the commands that change the simulation itself (gains, task, law, kick, reset) and
// returns true; returns false, changing nothing, for the pacing commands (pause, resume, step,
// speed), which belong to whoever drives the clock. A reset throws ConfigError if its
// scenario fails validation.
bool apply_to_simulation(Simulation& sim, const CommandBody& c);

// Why `c` cannot be applied to a simulation whose control step (control_step()) is `step`;
// nullopt if it can.
std::optional<std::string> command_problem(const CommandBody& c, double step);

}  // namespace sightline
