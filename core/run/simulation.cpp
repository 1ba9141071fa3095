#include "core/run/simulation.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/laws/lee_se3.hpp"

namespace sightline {

Simulation::Simulation(Scenario s) { reset(std::move(s)); }

void Simulation::reset(Scenario s) {
  validate(s);
  scenario_ = std::move(s);
  preset_ = "";
  for (std::string_view p : kVehiclePresets)
    if (p == scenario_.vehicle_preset) preset_ = p;  // static storage: a Sample may carry it anywhere
  x_ = initial_state(scenario_);
  reference_ = orbit_reference_through(x_, scenario_.task);
  z_ = initial_law_state(scenario_.sim.law, to_kinematic(x_), context());
  steps_ = 0;
  next_control_step_ = 0;
  delay_.reset(x_, delay_steps(scenario_.estimate, scenario_.sim.dt));
  configure_plant();
}

// The rotors start at the speeds that deliver the first command, so a run starts on its orbit
// without a spin-up transient; a new setting starts them where the command asks.
void Simulation::configure_plant() {
  rotors_ = RotorSet(scenario_.actuators);
  next_control_step_ = steps_;
  refresh_sample();
  rotor_speed_ = rotors_.speeds_of(rotors_.allocate(sample_.u).thrust);
  refresh_sample();
}

void Simulation::draw_estimate() {
  error_ = scenario_.estimate.noisy() ? draw_error(scenario_.estimate, steps_) : MeasurementError{};
  error_R_ = error_.q.toRotationMatrix();
  if (delay_.delay() > 0)
    for (int i = 0; i < 3; ++i) delayed_[i] = to_kinematic(delay_.at(0.5 * i));
}

KinematicState<double> Simulation::seen_at(const KinematicState<double>& k, double fraction) const {
  const KinematicState<double>& x = delay_.delay() > 0 ? delayed_[std::lround(2 * fraction)] : k;
  if (!scenario_.estimate.noisy()) return x;
  return {x.p + error_.p, x.v + error_.v, kin::times(x.R, error_R_), x.omega + error_.omega};
}

std::uint64_t Simulation::total_steps() const {
  return std::uint64_t(std::llround(scenario_.sim.duration / scenario_.sim.dt));
}

void Simulation::refresh_sample() {
  const bool estimating = scenario_.estimate.active();
  if (estimating) draw_estimate();
  const LawContext c = context();
  Sample& s = sample_;
  s.seq = steps_;
  s.t = time();
  s.x = x_;
  const KinematicState<double> truth = to_kinematic(x_);
  s.m = evaluate_metrics(truth, scenario_.vehicle, c.task);
  const KinematicState<double> k = estimating ? seen_at(truth, 0.0) : truth;
  s.seen = estimating ? apply_error(delay_.delay() > 0 ? delay_.at(0.0) : x_, error_) : x_;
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
  if (rotors_.ideal()) {
    s.rotor_thrust = rotors_.exact_thrusts(s.u);
    s.saturated = false;
  } else {
    const RotorSet::Allocation a = rotors_.allocate(s.u);
    s.rotor_thrust = rotors_.lagging() ? rotors_.thrusts_of(rotor_speed_) : a.thrust;
    s.saturated = a.saturated;
  }
  s.law_state = z_;
  s.wind_estimate = report.wind_estimate;
  s.law_limits = report.limits;
  s.gains = c.gains;
  s.task = c.task;
  s.law = scenario_.sim.law;
  s.limits = scenario_.limits;
  s.disturbance = scenario_.disturbance;
  s.vehicle = scenario_.vehicle;
  s.vehicle_preset = preset_;
  s.actuators = scenario_.actuators;
  s.estimate = scenario_.estimate;
  s.law_mass = c.vehicle.mass;
  s.law_inertia = c.vehicle.inertia;
  s.regularity = regularity_flags(s.m, scenario_.limits);
  if (!(std::isfinite(s.u.f) && s.u.tau.allFinite())) s.regularity |= kNonFinite;
}

bool Simulation::step() {
  if (!sample_.regular()) return false;
  bool ok;
  Eigen::Matrix<double, 0, 1> none;
  if (law_spec(scenario_.sim.law).state_size == 0)
    ok = rotors_.lagging() ? integrate(none, rotor_speed_) : integrate(none, none);
  else
    ok = rotors_.lagging() ? integrate(z_, rotor_speed_) : integrate(z_, none);
  if (!ok) {
    sample_.regularity |= kNonFinite;
    return false;
  }
  ++steps_;
  delay_.push(x_);
  refresh_sample();
  return true;
}

// One RK4 step of the plant (the true vehicle), the law's state z (if it has one) and the
// rotor speeds w (if the rotors lag), with the law computing from what it sees at each stage.
template <class LawState_, class RotorState>
bool Simulation::integrate(LawState_& z, RotorState& w) {
  const LawContext c = context();
  const LawSpec& law = law_spec(scenario_.sim.law);
  const Disturbance& wind = scenario_.disturbance;
  const double t0 = time(), dt = scenario_.sim.dt;
  const bool sampled = scenario_.sim.control_period > 0;
  const bool estimating = scenario_.estimate.active();
  // The command at a stage: the held one, or the law's. Stage 1 is the current state, whose
  // command the sample already holds.
  auto command = [&, first = true](const KinematicState<double>& k, const auto& zs, double t,
                                   auto& z_dot) mutable {
    const KinematicState<double> seen = estimating ? seen_at(k, (t - t0) / dt) : k;
    Inputs u;
    if (sampled) {
      u = held_;
    } else if (first) {
      u = sample_.u;
    } else if constexpr (LawState_::RowsAtCompileTime == 0) {
      u = law.compute(seen, z_, c, t, nullptr);
    } else {
      u = law.compute(seen, zs, c, t, nullptr);
    }
    first = false;
    if constexpr (LawState_::RowsAtCompileTime != 0) law.state_rate(seen, zs, u, c, z_dot);
    return u;
  };
  const auto force = [&](double t) { return wind.at(t); };
  if constexpr (RotorState::RowsAtCompileTime == 0) {
    if (rotors_.ideal()) return rk4_step(x_, z, w, t0, dt, scenario_.vehicle, command, IdealActuators{}, force);
    // Rotors without lag: the allocation of every stage's command.
    const auto deliver = [&](const Inputs& u, const RotorState&, RotorState&) {
      return rotors_.wrench(rotors_.allocate(u).thrust);
    };
    return rk4_step(x_, z, w, t0, dt, scenario_.vehicle, command, deliver, force);
  } else {
    // Lagging motors: each speed follows the speed its allocated thrust needs.
    const double rate = 1.0 / scenario_.actuators.time_constant;
    const auto deliver = [&](const Inputs& u, const RotorState& speed, RotorState& speed_dot) {
      speed_dot = rate * (rotors_.speeds_of(rotors_.allocate(u).thrust) - speed);
      return rotors_.wrench(rotors_.thrusts_of(speed));
    };
    return rk4_step(x_, z, w, t0, dt, scenario_.vehicle, command, deliver, force);
  }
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

namespace {

// The scenario with one setting changed, validated as a whole (the rotors must lift the vehicle,
// the delay must be whole steps of its dt, ...). Throws ConfigError.
template <class F>
Scenario changed(const Scenario& s, F&& change) {
  Scenario next = s;
  change(next);
  validate(next);
  return next;
}

}  // namespace

void Simulation::set_actuators(const Actuators& a) {
  scenario_ = changed(scenario_, [&](Scenario& s) { s.actuators = a; });
  configure_plant();
}

void Simulation::set_estimate(const EstimateModel& e) {
  scenario_ = changed(scenario_, [&](Scenario& s) { s.estimate = e; });
  delay_.reset(x_, delay_steps(e, scenario_.sim.dt));  // the delayed past starts at the present
  next_control_step_ = steps_;
  refresh_sample();
}

void Simulation::set_law_model(const LawModel& m) {
  scenario_ = changed(scenario_, [&](Scenario& s) { s.law_model = m; });
  next_control_step_ = steps_;
  refresh_sample();
}

void Simulation::set_vehicle_preset(const std::string& preset) {
  Scenario s = scenario_;
  if (!apply_vehicle_preset(s, preset))
    throw ConfigError(fmt::format("vehicle.preset: unknown preset '{}' ({})", preset, vehicle_preset_list()));
  reset(std::move(s));  // a new airframe flies its own orbit from the start
}

void Simulation::apply_kick(const Kick& k) {
  x_.v += k.delta_v;
  const double angle = k.delta_angle.norm();
  if (angle > 0) x_.q = (x_.q * Quat(Eigen::AngleAxisd(angle, k.delta_angle / angle))).normalized();
  next_control_step_ = steps_;
  refresh_sample();
}

}  // namespace sightline
