// One scenario flown under one law, summarized: the figures sightline-compare tabulates.
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "core/laws/metrics.hpp"
#include "core/run/scenario.hpp"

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
// `final_state` and `steps`, if given, receive where and after how many steps it ended.
RunSummary summarize_scenario(const Scenario& s, const RunOptions& options, State* final_state = nullptr,
                              std::uint64_t* steps = nullptr);

// The figures of one run, one sample at a time: what summarize_scenario and the fleet
// (core/batch/fleet.hpp) both feed, so a sweep's columns are sightline-compare's to the bit.
class SummaryAccumulator {
 public:
  SummaryAccumulator(LawKind law, double dt, double settle_threshold);
  // One sample: time t, its metrics, position, target, the command and whether the rotors saturated.
  void add(double t, const Metrics& m, const Vec3& p, const Vec3& target, const Inputs& u, bool saturated) {
    const double e_pt = m.e_pt, e_z = m.e_z;
    r_.max_e_pt = std::max(r_.max_e_pt, e_pt);
    r_.max_e_z = std::max(r_.max_e_z, e_z);
    sum_e_pt2_ += e_pt * e_pt;
    sum_e_z2_ += e_z * e_z;
    ++n_;
    ends_unsettled_ = !(e_pt < threshold_ && e_z < threshold_);
    if (ends_unsettled_) {
      last_unsettled_ = t;
      ever_unsettled_ = true;
    }
    r_.min_abs_s3 = std::min(r_.min_abs_s3, std::abs(m.s3));
    // Squares, rooted once at the end (sqrt is monotone): no hypot or norm per step.
    const double dx = p.x() - target.x(), dy = p.y() - target.y();
    const double radius2 = dx * dx + dy * dy;
    min_radius2_ = std::min(min_radius2_, radius2);
    max_radius2_ = std::max(max_radius2_, radius2);
    if (std::isfinite(u.f)) r_.peak_thrust = std::max(r_.peak_thrust, u.f);
    if (u.tau.allFinite()) peak_torque2_ = std::max(peak_torque2_, u.tau.squaredNorm());
    if (saturated) r_.saturated_time += dt_;
  }
  // Ends the run at sim time `duration`; `exit_flags` 0 if it stayed regular (then `why` is unused).
  RunSummary finish(double duration, std::uint32_t exit_flags, const std::string& why, bool cancelled) const;

 private:
  RunSummary r_;
  double dt_, threshold_;
  double sum_e_pt2_ = 0, sum_e_z2_ = 0;
  std::uint64_t n_ = 0;
  double last_unsettled_ = 0;  // the last t with e_pt or e_z at or above the threshold
  bool ever_unsettled_ = false, ends_unsettled_ = false;
  double min_radius2_ = std::numeric_limits<double>::infinity(), max_radius2_ = 0, peak_torque2_ = 0;
};

// "s3", "rho", "cond", "non-finite", joined by '+' when several tripped at once; "" for 0.
std::string regularity_monitor_names(std::uint32_t flags);

}  // namespace sightline
