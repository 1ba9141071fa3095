// The gains, one row each: the key every interface uses (YAML `gains.<key>`, CLI `--<key with
// dashes>`, GUI label, IDL field), its meaning and unit, and the laws that use it. Validation,
// flags, panels and docs are written from this table, so a new gain is one row here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/laws/laws.hpp"

namespace sightline {

// How a gain scales with time: a rate [1/s] or a stiffness [1/s^2]. The stiff limit against
// the control step h is k h <= 0.5 for a rate and sqrt(k) h <= 0.5 for a stiffness.
enum class GainUnit { PerSecond, PerSecondSquared };

struct GainSpec {
  std::string_view key;
  double Gains::*field;
  std::string_view meaning;
  GainUnit unit;
};

// Which laws use a gain is said once, in each law's row (LawSpec::gains, core/laws/laws.cpp).
inline constexpr GainSpec kGainSpecs[] = {
    {"k_z", &Gains::k_z, "altitude residual damping", GainUnit::PerSecond},
    {"k_yaw", &Gains::k_yaw, "yaw residual damping", GainUnit::PerSecond},
    {"k_pitch", &Gains::k_pitch, "pitch residual damping", GainUnit::PerSecond},
    {"k_roll", &Gains::k_roll, "level-horizon residual damping", GainUnit::PerSecond},
    {"lambda_z", &Gains::lambda_z, "altitude error rate in mu = y' + lambda y", GainUnit::PerSecond},
    {"lambda_yaw", &Gains::lambda_yaw, "yaw line-of-sight error rate", GainUnit::PerSecond},
    {"lambda_pitch", &Gains::lambda_pitch, "pitch line-of-sight error rate", GainUnit::PerSecond},
    {"lambda_roll", &Gains::lambda_roll, "horizon tilt rate in mu_roll = s2' + lambda s2", GainUnit::PerSecond},
    {"k_position", &Gains::k_position, "position stiffness, per unit mass", GainUnit::PerSecondSquared},
    {"k_velocity", &Gains::k_velocity, "velocity damping, per unit mass", GainUnit::PerSecond},
    {"k_attitude", &Gains::k_attitude, "attitude stiffness, per unit inertia", GainUnit::PerSecondSquared},
    {"k_rate", &Gains::k_rate, "body-rate damping, per unit inertia", GainUnit::PerSecond},
    {"observer_bandwidth", &Gains::observer_bandwidth, "force observer error poles at (s + this)^5",
     GainUnit::PerSecond},
    {"radius_bandwidth", &Gains::radius_bandwidth, "orbit-radius loop poles at (s + this)^3", GainUnit::PerSecond},
    {"momentum_rate", &Gains::momentum_rate, "angular momentum r^2 theta' follows its command at this rate",
     GainUnit::PerSecond},
};
inline constexpr int kGainCount = int(std::size(kGainSpecs));

bool law_uses(LawKind law, const GainSpec& g);  // g.key is in the law's row
std::string_view unit_text(GainUnit u);  // "1/s", "1/s^2"
std::string cli_flag(const GainSpec& g);  // "--k-roll"
const GainSpec* find_gain(std::string_view key);

// Each law's defaults: values with which it holds every built-in scenario (the paper's
// k = 0 for vnhc and vnhc-generic).
Gains default_gains(LawKind law);

// Gains explicitly given (YAML or flags), one bit per kGainSpecs row; the others follow the law.
using GainMask = std::uint32_t;
// `law`'s defaults with the gains in `given` taken from `g`.
Gains gains_for_law(LawKind law, const Gains& g, GainMask given);

// k * step (a rate) or sqrt(k) * step (a stiffness) at most this: RK4, and the zero-order hold
// in sampled-data mode, stay stable and accurate.
constexpr double kMaxGainTimesDt = 0.5;
// "k_z 5 k_yaw 5 ...": the gains `law` uses, in table order.
std::string describe_gains(LawKind law, const Gains& g);

// The largest value of the gain that the stiff limit allows at control step h.
double max_gain(const GainSpec& g, double step);
// Every gain finite and >= 0, and each one `law` uses below max_gain (a gain the law ignores
// may hold any value, so each law keeps its defaults at any dt): nullopt, or a message naming
// gains.<key> and the value.
std::optional<std::string> gains_problem(const Gains& g, double step, LawKind law);

}  // namespace sightline
