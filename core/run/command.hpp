// Commands into the sim thread: every change the GUI, a DDS peer or a test makes to a
// running simulation is one of these, validated before it is queued.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "core/run/scenario.hpp"

namespace sightline {

struct SetGains { Gains gains; };
struct SetTask { Task task; };
struct ResetScenario {  // in-process: a whole scenario
  Scenario scenario;
  // A built-in reset by name: fly its geometry with the law and gains in force (as the GUI's
  // scenario picker does), not the built-in's defaults (the paper's law at k = 0).
  bool keep_law_and_gains = false;
};
struct ResetNamed { std::string name; };      // travels: a built-in name or a YAML file under the
                                              // sim's working directory (resolve_named_reset)
struct SetLaw { LawKind law; };
struct Pause {};
struct Resume {};
struct StepOnce { std::uint32_t count = 1; };  // while paused: advance this many steps (ignored while running)
struct SetSpeed { double speed = 1.0; };       // real-time multiplier
struct ApplyKick { Kick kick; };
struct SetDisturbance { Disturbance disturbance; };  // the wind from now on (gust phase: sim time)
// A real vehicle. The rotors, estimate and model change in flight; a preset is a new airframe,
// so it restarts the run on the scenario's geometry with the law and gains in force.
struct SetActuators { Actuators actuators; };
struct SetEstimate { EstimateModel estimate; };
struct SetLawModel { LawModel model; };
struct SetVehiclePreset { std::string preset; };

using CommandBody = std::variant<SetGains, SetTask, ResetScenario, ResetNamed, SetLaw, Pause, Resume,
                                 StepOnce, SetSpeed, ApplyKick, SetDisturbance, SetActuators, SetEstimate,
                                 SetLawModel, SetVehiclePreset>;

struct Command {
  std::uint64_t id = 0;
  CommandBody body;
};

// The answer to one command: accepted means applied by the sim thread (a sample with
// last_command_id == id follows); otherwise nothing changed and `reason` says why.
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

// Why `c` cannot be applied to a simulation with settings `sim` (its dt, control period and law:
// the gains' stiff limit uses control_step(sim) and the law, the gust period dt); nullopt if it
// can. A ResetNamed is checked by resolving it (resolve_named_reset). A SetLaw is checked
// against the gains in force when it is applied, and so is what depends on the vehicle flown
// (the rotors must lift it).
std::optional<std::string> command_problem(const CommandBody& c, const SimSettings& sim);

// The scenario a ResetNamed names: a built-in, or a YAML file given relative to the sim's
// working directory, without ".." (a remote peer does not choose arbitrary files on this host).
// Throws ConfigError naming the problem.
Scenario resolve_named_reset(const std::string& name);

}  // namespace sightline
