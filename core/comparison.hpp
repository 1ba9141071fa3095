// One scenario flown under one law, summarized: the figures sightline-compare tabulates.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "core/scenario.hpp"

namespace sightline {

struct RunSummary {
  LawKind law = LawKind::Vnhc;
  double duration = 0;        // sim time flown [s] (less than asked if the run left the regular set)
  bool stayed_regular = true;
  std::string left_because;   // describe_regularity() at the exit, when it did not stay regular
  std::uint32_t exit_flags = 0;  // the RegularityFlag bits at the exit (0: stayed regular)
  bool cancelled = false;        // stopped by `cancel` before the end: the figures are partial
  double max_e_pt = 0, rms_e_pt = 0;
  double max_e_z = 0, rms_e_z = 0;
  // Earliest t after which e_pt and e_z both stay below the settle threshold to the end of
  // the run; +inf if they never do (or the run left the regular set).
  double settle_time = std::numeric_limits<double>::infinity();
  double min_abs_s3 = std::numeric_limits<double>::infinity();
  double min_radius = std::numeric_limits<double>::infinity();  // horizontal distance to the target
  double max_radius = 0;
  double peak_thrust = 0;  // max f [N]
  double peak_torque = 0;  // max |tau| [N m]
  double saturated_time = 0;  // sim time the rotors were saturated [s]
};

// The robustness block: the same scenario on a less ideal vehicle.
enum class Robustness {
  Noise,      // the law sees a noisy state (kRobustnessNoise)
  Crazyflie,  // the Crazyflie preset: 30 g, its rotors, a 72 ms motor lag
  MassError,  // the law believes the vehicle 10 % heavier than it is
};
inline constexpr Robustness kAllRobustness[] = {Robustness::Noise, Robustness::Crazyflie, Robustness::MassError};
inline const EstimateModel kRobustnessNoise{.seed = 1, .position_noise = 1e-3, .velocity_noise = 1e-3,
                                                .attitude_noise = 1e-3, .rate_noise = 1e-2};
Scenario robustness_variant(Scenario base, Robustness r);
std::string describe_robustness(Robustness r);  // a title for its table

inline constexpr double kSettleThreshold = 1e-6;

// Flies `s` (its gains not set explicitly follow `law`'s defaults) for `duration` seconds of sim
// time, or the scenario's duration if negative. `progress`, if given, is called now and then
// with the fraction done.
RunSummary summarize_run(Scenario s, LawKind law, double duration = -1,
                         const std::function<void(double)>& progress = {});

// The same for a scenario flown as it is, with its own settle threshold; stops early (cancelled)
// once `cancel` is set, if given. What sightline-sweep runs.
struct RunOptions {
  double settle_threshold = kSettleThreshold;
  const std::atomic<bool>* cancel = nullptr;
};
RunSummary summarize_scenario(const Scenario& s, const RunOptions& options);

// "s3", "rho", "cond", "non-finite", joined by '+' when several tripped at once; "" for 0.
std::string regularity_monitor_names(std::uint32_t flags);

}  // namespace sightline
