// One simulated vehicle: scenario, state, clock and the live-tunable settings. Stepping is
// synchronous and allocation-free; threads live elsewhere (core/runner.hpp).
#pragma once

#include <cstdint>

#include "core/integrator.hpp"
#include "core/laws.hpp"
#include "core/sample.hpp"
#include "core/scenario.hpp"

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
  void reset(Scenario s);          // validates; throws ConfigError

 private:
  void refresh_sample();
  LawContext context() const { return {scenario_.vehicle, scenario_.task, scenario_.gains, reference_}; }

  Scenario scenario_;
  State x_;
  LawState z_ = LawState::Zero();
  OrbitReference reference_;          // lee-se3's orbit, through the initial state
  std::uint64_t steps_ = 0;
  Sample sample_;
  Inputs held_;                       // sampled-data mode: the input being held
  LawReport held_report_;             // and what the law said with it
  std::uint64_t next_control_step_ = 0;
};

}  // namespace sightline
