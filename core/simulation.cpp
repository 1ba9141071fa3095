#include "core/simulation.hpp"

#include <cmath>

#include "core/lee_se3.hpp"

namespace sightline {

Simulation::Simulation(Scenario s) { reset(std::move(s)); }

void Simulation::reset(Scenario s) {
  validate(s);
  scenario_ = std::move(s);
  x_ = initial_state(scenario_);
  reference_ = orbit_reference_through(x_, scenario_.task);
  z_ = initial_law_state(scenario_.sim.law, to_kinematic(x_), context());
  steps_ = 0;
  next_control_step_ = 0;
  refresh_sample();
}

std::uint64_t Simulation::total_steps() const {
  return std::uint64_t(std::llround(scenario_.sim.duration / scenario_.sim.dt));
}

void Simulation::refresh_sample() {
  const KinematicState<double> k = to_kinematic(x_);
  const LawContext c = context();
  Sample& s = sample_;
  s.seq = steps_;
  s.t = time();
  s.x = x_;
  s.m = evaluate_metrics(k, c.vehicle, c.task);
  const bool sampled = scenario_.sim.control_period > 0;
  const LawSpec& law = law_spec(scenario_.sim.law);
  LawReport report;
  if (sampled && steps_ >= next_control_step_) {
    held_ = law.compute(k, z_, c, s.t, &report);
    held_report_ = report;
    next_control_step_ = steps_ + std::uint64_t(std::max<long long>(
                                      1, std::llround(scenario_.sim.control_period / scenario_.sim.dt)));
  }
  if (sampled) {
    s.u = held_;
    report = held_report_;
  } else {
    s.u = law.compute(k, z_, c, s.t, &report);
  }
  s.law_state = z_;
  s.wind_estimate = report.wind_estimate;
  s.law_limits = report.limits;
  s.gains = c.gains;
  s.task = c.task;
  s.law = scenario_.sim.law;
  s.limits = scenario_.limits;
  s.disturbance = scenario_.disturbance;
  s.regularity = regularity_flags(s.m, scenario_.limits);
  if (!(std::isfinite(s.u.f) && s.u.tau.allFinite())) s.regularity |= kNonFinite;
}

bool Simulation::step() {
  if (!sample_.regular()) return false;
  const LawContext c = context();
  const LawSpec& law = law_spec(scenario_.sim.law);
  const Disturbance& wind = scenario_.disturbance;
  const auto force = [&](double t) { return wind.at(t); };
  const double t0 = time(), dt = scenario_.sim.dt;
  const bool sampled = scenario_.sim.control_period > 0;
  // The input at a stage: the held one, or the law's. Stage 1 is the current state, whose
  // input the sample already holds.
  auto input = [&, first = true](const KinematicState<double>& k, const LawState& z, double t) mutable {
    if (sampled) return held_;
    if (first) {
      first = false;
      return sample_.u;
    }
    return law.compute(k, z, c, t, nullptr);
  };
  bool ok;
  if (law.state_size == 0) {
    ok = rk4_step(x_, t0, dt, c.vehicle, [&](const KinematicState<double>& k, double t) { return input(k, z_, t); },
                  force);
  } else {
    ok = rk4_step(x_, z_, t0, dt, c.vehicle,
                  [&](const KinematicState<double>& k, const LawState& z, double t, LawState& z_dot) {
                    const Inputs u = input(k, z, t);
                    law.state_rate(k, z, u, c, z_dot);
                    return u;
                  },
                  force);
  }
  if (!ok) {
    sample_.regularity |= kNonFinite;
    return false;
  }
  ++steps_;
  refresh_sample();
  return true;
}

void Simulation::set_gains(const Gains& g) {
  scenario_.gains = g;
  next_control_step_ = steps_;  // a held input is recomputed with the new gains
  refresh_sample();
}

void Simulation::set_task(const Task& t) {
  scenario_.task = t;
  next_control_step_ = steps_;
  refresh_sample();
}

void Simulation::set_law(LawKind law) {
  if (law != scenario_.sim.law) z_ = initial_law_state(law, to_kinematic(x_), context());
  scenario_.sim.law = law;
  next_control_step_ = steps_;
  refresh_sample();
}

void Simulation::set_disturbance(const Disturbance& d) {
  scenario_.disturbance = d;
  refresh_sample();
}

void Simulation::apply_kick(const Kick& k) {
  x_.v += k.delta_v;
  const double angle = k.delta_angle.norm();
  if (angle > 0) x_.q = (x_.q * Quat(Eigen::AngleAxisd(angle, k.delta_angle / angle))).normalized();
  next_control_step_ = steps_;
  refresh_sample();
}

}  // namespace sightline
