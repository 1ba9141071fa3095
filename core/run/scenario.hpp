// Scenarios: vehicle, task, initial state, gains and run settings. Built-ins `orbit` and
// `vertical-kick`, or a YAML file with the schema of DESIGN.md Sec. 3 (every key optional,
// defaults are the paper's; anything unknown, mistyped or out of range is an error).
#pragma once

#include <optional>
#include <string_view>
#include <stdexcept>
#include <string>
#include <variant>

#include "core/vehicle/actuators.hpp"
#include "core/vehicle/estimate.hpp"
#include "core/laws/gains.hpp"
#include "core/laws/laws.hpp"
#include "core/laws/metrics.hpp"

namespace sightline {

// Thrown for a bad scenario or setting; the message names the field and the value.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Placement on the line-of-sight orbit (DESIGN.md Sec. 2): b1 on the target, b2 horizontal,
// horizontal radius `radius` about the target, tangential speed speed_scale * sqrt(g (z0 - z*)),
// plus `vertical_speed` along e3. Omega makes mu_yaw = mu_pitch = 0. Then, off the task: the body
// turned by `yaw_offset_deg` about e3 (b1 off the line of sight) and raised by `altitude_offset`.
struct OrbitPlacement {
  double radius = 0.9;
  double angle_deg = 20.0;
  double speed_scale = 1.0;
  double vertical_speed = 0.0;
  double yaw_offset_deg = 0.0;
  double altitude_offset = 0.0;
  friend bool operator==(const OrbitPlacement&, const OrbitPlacement&) = default;
};

struct SimSettings {
  double dt = 1e-3;
  double duration = 10.0;
  LawKind law = LawKind::Vnhc;
  double control_period = 0.0;  // > 0: sampled-data mode, input held for this long
  friend bool operator==(const SimSettings&, const SimSettings&) = default;
};

// What the law believes of the vehicle where it differs from the truth (`vehicle`): 0 (or a
// zero vector) is "the vehicle's own".
struct LawModel {
  double mass = 0.0;
  Vec3 inertia = Vec3::Zero();
  bool exact() const { return mass == 0.0 && inertia.isZero(0); }
  bool operator==(const LawModel&) const = default;
};

struct Scenario {
  std::string name = "orbit";
  std::string vehicle_preset = "paper";  // the last preset applied (kVehiclePresets)
  VehicleParams vehicle;
  Actuators actuators;
  EstimateModel estimate;
  LawModel law_model;
  Task task;
  std::variant<OrbitPlacement, State> initial = OrbitPlacement{};
  Gains gains;
  GainMask gains_given = 0;  // the gains the YAML or a flag set; the others follow the law
  SimSettings sim;
  RegularityLimits limits;
  Disturbance disturbance;
  friend bool operator==(const Scenario&, const Scenario&) = default;  // every field, exactly
};

// Airframes: `paper` (1 kg, J = diag(2, 2, 6), ideal actuators: the paper's vehicle) and
// `crazyflie` (the Crazyflie 2.0 identification of RotorPy's lineage, with its rotors).
inline constexpr std::string_view kVehiclePresets[] = {"paper", "crazyflie"};
std::string vehicle_preset_list();  // "paper, crazyflie"
// Sets vehicle and actuators to the preset, and the law's model to the truth; false if the
// name is unknown.
bool apply_vehicle_preset(Scenario& s, std::string_view preset);
// The vehicle the law computes with: `vehicle` with law_model's mass and inertia where given.
VehicleParams law_vehicle(const VehicleParams& truth, const LawModel& m);
std::optional<std::string> law_model_problem(const LawModel& m);

// Switches the scenario's law; gains not given explicitly take the new law's defaults.
void choose_law(Scenario& s, LawKind law);

// The relative equilibrium itself, for tests and the GUI's reference circle.
State orbit_state(const VehicleParams& vp, const Task& task, const OrbitPlacement& o);
// Tangential speed of the line-of-sight orbit; throws if the altitude is not above the target.
double orbit_speed(const VehicleParams& vp, const Task& task);

State initial_state(const Scenario& s);

// The built-in scenarios, by name (the one list every executable and message uses).
//   orbit          on the line-of-sight orbit (paper Fig. 2)
//   vertical-kick  + 0.2 m/s along e3 (paper Figs. 3-7)
//   yaw-offset     b1 10 deg off the line of sight and 0.1 m above z0 (configuration errors)
inline constexpr std::string_view kBuiltinScenarios[] = {"orbit", "vertical-kick", "yaw-offset"};
bool is_builtin_scenario(std::string_view name);
std::string builtin_scenario_list();  // "orbit, vertical-kick, yaw-offset"

// A built-in name, or a path to a YAML file.
Scenario load_scenario(const std::string& name_or_path);
Scenario builtin_scenario(const std::string& name);  // throws ConfigError if unknown
Scenario parse_scenario_yaml(const std::string& text, const std::string& source_name);

// Checks everything parse-independent: positive mass/inertia/dt, finite numbers, gains
// that are non-negative and not too stiff for dt, orbit feasibility. Throws ConfigError.
void validate(const Scenario& s);
// Supported magnitude of vehicle.mass, vehicle.gravity and each vehicle.inertia entry (SI).
constexpr double kMinVehicleValue = 1e-9, kMaxVehicleValue = 1e9;
// The period at which the input changes: dt, or the control period in sampled-data mode.
double control_step(const SimSettings& sim);
// Gains: gains_problem(g, control_step(), law) (core/laws/gains.hpp).
// Disturbance: finite, the gust period at least 10 dt so RK4 resolves it.
std::string describe_disturbance(const Disturbance& d);  // "[..] N + [..] N sin(2 pi t / T s)"
std::optional<std::string> disturbance_problem(const Disturbance& d, double dt);
std::optional<std::string> task_problem(const Task& t);

}  // namespace sightline
