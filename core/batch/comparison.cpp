#include "core/batch/comparison.hpp"

#include <algorithm>
#include <cmath>

#include "core/run/simulation.hpp"

namespace sightline {

namespace {

RunSummary fly(const Scenario& s, const RunOptions& options, const std::function<void(double)>& progress,
               State* final_state = nullptr, std::uint64_t* steps = nullptr) {
  Simulation sim(s);
  SummaryAccumulator acc(s.sim.law, s.sim.dt, options.settle_threshold);
  const auto add = [&](const Sample& x) { acc.add(x.t, x.m, x.x.p, x.task.target, x.u, x.saturated); };
  add(sim.sample());
  const std::uint64_t total = sim.total_steps();
  const std::uint64_t report_every = std::max<std::uint64_t>(1, total / 100);
  std::uint32_t exit_flags = 0;
  bool cancelled = false;
  while (sim.steps() < total) {
    if (!sim.step()) {
      exit_flags = sim.sample().regularity;
      break;
    }
    add(sim.sample());
    if (progress && sim.steps() % report_every == 0) progress(double(sim.steps()) / double(total));
    if (options.cancel && sim.steps() % 1024 == 0 && options.cancel->load(std::memory_order_relaxed)) {
      cancelled = true;
      break;
    }
  }
  const Sample& last = sim.sample();
  if (final_state) *final_state = sim.state();
  if (steps) *steps = sim.steps();
  return acc.finish(sim.time(), exit_flags,
                    exit_flags ? describe_regularity(exit_flags, last.m, s.limits) : std::string(), cancelled);
}

}  // namespace

SummaryAccumulator::SummaryAccumulator(LawKind law, double dt, double settle_threshold)
    : dt_(dt), threshold_(settle_threshold) {
  r_.law = law;
}

RunSummary SummaryAccumulator::finish(double duration, std::uint32_t exit_flags, const std::string& why,
                                      bool cancelled) const {
  RunSummary r = r_;
  r.duration = duration;
  r.stayed_regular = exit_flags == 0;
  r.exit_flags = exit_flags;
  if (exit_flags) r.left_because = why;
  r.cancelled = cancelled;
  r.rms_e_pt = std::sqrt(sum_e_pt2_ / double(n_));
  r.rms_e_z = std::sqrt(sum_e_z2_ / double(n_));
  r.min_radius = std::sqrt(min_radius2_);
  r.max_radius = std::sqrt(max_radius2_);
  r.peak_torque = std::sqrt(peak_torque2_);
  if (r.stayed_regular && !r.cancelled && !ends_unsettled_)
    r.settle_time = ever_unsettled_ ? last_unsettled_ + dt_ : 0.0;
  return r;
}

RunSummary summarize_run(Scenario s, LawKind law, double duration,
                         const std::function<void(double)>& progress) {
  choose_law(s, law);
  if (duration >= 0) s.sim.duration = duration;
  return fly(s, RunOptions{}, progress);
}

RunSummary summarize_scenario(const Scenario& s, const RunOptions& options, State* final_state,
                              std::uint64_t* steps) {
  return fly(s, options, {}, final_state, steps);
}

std::string regularity_monitor_names(std::uint32_t flags) {
  std::string out;
  for (const auto& [bit, name] : {std::pair{kS3Low, "s3"}, {kRhoLow, "rho"}, {kCondHigh, "cond"},
                                  {kNonFinite, "non-finite"}})
    if (flags & bit) out.append(out.empty() ? "" : "+").append(name);
  return out;
}

Scenario robustness_variant(Scenario base, Robustness r) {
  switch (r) {
    case Robustness::Noise: base.estimate = kRobustnessNoise; break;
    case Robustness::Crazyflie: apply_vehicle_preset(base, "crazyflie"); break;
    case Robustness::MassError: base.law_model.mass = 1.1 * base.vehicle.mass; break;
  }
  return base;
}

std::string describe_robustness(Robustness r) {
  switch (r) {
    case Robustness::Noise:
      return "the law sees noise: 1 mm, 1 mm/s, 1 mrad, 10 mrad/s per axis";
    case Robustness::Crazyflie:
      return "on the Crazyflie preset: 30 g, rotors to 2500 rad/s, 72 ms motor lag";
    case Robustness::MassError:
      return "the law believes the mass 10 % high";
  }
  return "";
}

}  // namespace sightline
