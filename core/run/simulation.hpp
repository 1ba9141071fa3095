// One simulated vehicle: scenario, state, clock and the live-tunable settings. Stepping is
// synchronous and allocation-free; threads live elsewhere (core/run/runner.hpp).
#pragma once

#include <cstdint>

#include "core/vehicle/integrator.hpp"
#include "core/laws/laws.hpp"
#include "core/run/sample.hpp"
#include "core/run/scenario.hpp"

namespace sightline {

class Simulation {
 public:
  explicit Simulation(Scenario s);  // validates; throws ConfigError

  const Scenario& scenario() const { return scenario_; }
  const State& state() const { return x_; }
  const LawState& law_state() const { return z_; }  // the law's own state (zero if it has none)
  double time() const { return double(steps_) * scenario_.sim.dt; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t total_steps() const;  // duration / dt, rounded

  // The sample at the current state (vehicle and settings; the session fills in its status).
  // Also tells whether the state is regular.
  const Sample& sample() const { return sample_; }

  // Advances one dt. Returns false, leaving the state as it was, when the current state is
  // outside the regular set or the step would produce a non-finite value.
  bool step();

  void set_gains(const Gains& g);  // caller validated (gains_problem)
  void set_task(const Task& t);    // caller validated (task_problem)
  void set_law(LawKind law);  // a law with a state starts it afresh at the current state
  void apply_kick(const Kick& k);
  void set_disturbance(const Disturbance& d);  // caller validated (disturbance_problem)
  // The rotors, what the law sees and what it believes; each validated against the scenario
  // (throws ConfigError naming the key, and changes nothing).
  void set_actuators(const Actuators& a);
  void set_estimate(const EstimateModel& e);
  void set_law_model(const LawModel& m);
  void set_vehicle_preset(const std::string& preset);  // vehicle and actuators; restarts the run
  void reset(Scenario s);          // validates; throws ConfigError

 private:
  void refresh_sample();
  void configure_plant();  // rotors_, delay line and rotor speeds from the scenario
  template <class LawState_, class RotorState>
  bool integrate(LawState_& z, RotorState& w);
  // What the law sees at a stage of the step about to be taken (k its true state, `fraction`
  // 0, 1/2 or 1 of the step): the delayed truth there, with this step's measurement error.
  KinematicState<double> seen_at(const KinematicState<double>& k, double fraction) const;
  void draw_estimate();  // this step's error and delayed states
  LawContext context() const {
    return {law_vehicle(scenario_.vehicle, scenario_.law_model), scenario_.task, scenario_.gains, reference_};
  }

  Scenario scenario_;
  std::string_view preset_;           // scenario_.vehicle_preset's kVehiclePresets entry
  State x_;
  LawState z_ = LawState::Zero();
  RotorSet rotors_;
  Vec4 rotor_speed_ = Vec4::Zero();   // rad/s, the motors' state when they lag
  DelayLine delay_;
  MeasurementError error_;            // this step's draw
  Mat3 error_R_ = Mat3::Identity();   // its rotation
  KinematicState<double> delayed_[3]; // the delayed truth at 0, 1/2 and 1 of this step
  OrbitReference reference_;          // lee-se3's orbit, through the initial state
  std::uint64_t steps_ = 0;
  Sample sample_;
  Inputs held_;                       // sampled-data mode: the input being held
  LawReport held_report_;             // and what the law said with it
  std::uint64_t next_control_step_ = 0;
};

}  // namespace sightline
