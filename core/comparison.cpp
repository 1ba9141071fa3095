#include "core/comparison.hpp"

#include <algorithm>
#include <cmath>

#include "core/simulation.hpp"

namespace sightline {

namespace {

struct Accumulator {
  RunSummary r;
  double sum_e_pt2 = 0, sum_e_z2 = 0;
  std::uint64_t n = 0;
  double threshold = kSettleThreshold;
  double last_unsettled = 0;  // the last t with e_pt or e_z at or above the threshold
  bool ever_unsettled = false, ends_unsettled = false;

  void add(const Sample& s) {
    const double e_pt = s.m.e_pt, e_z = s.m.e_z;
    r.max_e_pt = std::max(r.max_e_pt, e_pt);
    r.max_e_z = std::max(r.max_e_z, e_z);
    sum_e_pt2 += e_pt * e_pt;
    sum_e_z2 += e_z * e_z;
    ++n;
    ends_unsettled = !(e_pt < threshold && e_z < threshold);
    if (ends_unsettled) {
      last_unsettled = s.t;
      ever_unsettled = true;
    }
    r.min_abs_s3 = std::min(r.min_abs_s3, std::abs(s.m.s3));
    const Vec3 d = s.x.p - s.task.target;
    const double radius = std::hypot(d.x(), d.y());
    r.min_radius = std::min(r.min_radius, radius);
    r.max_radius = std::max(r.max_radius, radius);
    if (std::isfinite(s.u.f)) r.peak_thrust = std::max(r.peak_thrust, s.u.f);
    if (s.u.tau.allFinite()) r.peak_torque = std::max(r.peak_torque, s.u.tau.norm());
    if (s.saturated) r.saturated_time += dt;
  }
  double dt = 0;
};

RunSummary fly(const Scenario& s, const RunOptions& options, const std::function<void(double)>& progress) {
  Simulation sim(s);
  Accumulator acc;
  acc.dt = s.sim.dt;
  acc.threshold = options.settle_threshold;
  acc.r.law = s.sim.law;
  acc.add(sim.sample());
  const std::uint64_t total = sim.total_steps();
  const std::uint64_t report_every = std::max<std::uint64_t>(1, total / 100);
  while (sim.steps() < total) {
    if (!sim.step()) {
      acc.r.stayed_regular = false;
      acc.r.exit_flags = sim.sample().regularity;
      acc.r.left_because = describe_regularity(sim.sample().regularity, sim.sample().m, s.limits);
      break;
    }
    acc.add(sim.sample());
    if (progress && sim.steps() % report_every == 0) progress(double(sim.steps()) / double(total));
    if (options.cancel && sim.steps() % 1024 == 0 && options.cancel->load(std::memory_order_relaxed)) {
      acc.r.cancelled = true;
      break;
    }
  }
  RunSummary r = acc.r;
  r.duration = sim.time();
  r.rms_e_pt = std::sqrt(acc.sum_e_pt2 / double(acc.n));
  r.rms_e_z = std::sqrt(acc.sum_e_z2 / double(acc.n));
  if (r.stayed_regular && !r.cancelled && !acc.ends_unsettled)
    r.settle_time = acc.ever_unsettled ? acc.last_unsettled + s.sim.dt : 0.0;
  return r;
}

}  // namespace

RunSummary summarize_run(Scenario s, LawKind law, double duration,
                         const std::function<void(double)>& progress) {
  choose_law(s, law);
  if (duration >= 0) s.sim.duration = duration;
  return fly(s, RunOptions{}, progress);
}

RunSummary summarize_scenario(const Scenario& s, const RunOptions& options) { return fly(s, options, {}); }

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
