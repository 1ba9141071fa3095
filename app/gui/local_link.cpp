#include "app/gui/local_link.hpp"

#include <cmath>
#include <utility>

namespace sightline::gui {

// ---------------------------------------------------------------------------- RunnerLink

RunnerLink::RunnerLink(const Scenario& scenario, double speed, bool start_paused) {
  RunnerOptions o;
  o.realtime = true;
  o.speed = speed;
  o.start_paused = start_paused;
  o.stop_at_duration = false;  // the GUI flies on until the user resets or quits
  runner_ = std::make_unique<Runner>(scenario, o);
  cursor_ = runner_->samples().cursor();
  runner_->start();
}

RunnerLink::~RunnerLink() { runner_->stop(); }

std::optional<Sample> RunnerLink::poll(std::vector<Sample>& fresh) {
  runner_->read_snapshot(snapshot_);  // the newest value, fresh or not
  runner_->samples().read(cursor_, fresh);
  return snapshot_.sample;
}

LinkStatus RunnerLink::status() const {
  LinkStatus s;
  s.source = "local";
  s.paused = snapshot_.status.paused;
  s.speed = snapshot_.status.speed;
  s.realtime = true;
  s.has_timing = true;
  s.real_time_factor = snapshot_.status.real_time_factor;
  s.lateness_p99 = snapshot_.status.lateness_p99;
  s.lost = cursor_.lost;
  s.limits = snapshot_.status.limits;
  return s;
}

std::uint64_t RunnerLink::submit(const CommandBody& body) {
  const std::uint64_t id = next_id_++;
  acks_.push_back(runner_->submit(Command{id, body}));
  return id;
}

std::vector<CommandAck> RunnerLink::take_acks() { return std::exchange(acks_, {}); }

// ---------------------------------------------------------------------------- SteppedLink

SteppedLink::SteppedLink(const Scenario& scenario, double sim_time_per_frame)
    : sim_(scenario), sim_time_per_frame_(sim_time_per_frame) {
  fresh_.push_back(sim_.sample());  // the initial state is sample 0, as with the Runner
}

void SteppedLink::advance_frame() {
  std::uint64_t n = 0;
  if (paused_) {
    n = pending_steps_;
    pending_steps_ = 0;
  } else {
    carry_ += sim_time_per_frame_ * speed_ / sim_.scenario().sim.dt;
    const double whole = std::floor(carry_ + 1e-9);
    carry_ -= whole;
    n = std::uint64_t(whole);
  }
  for (std::uint64_t i = 0; i < n; ++i) {
    if (!sim_.step()) break;  // left the regular set: the state stays where it was
    fresh_.push_back(sim_.sample());
  }
}

std::optional<Sample> SteppedLink::poll(std::vector<Sample>& fresh) {
  fresh.insert(fresh.end(), fresh_.begin(), fresh_.end());
  fresh_.clear();
  return sim_.sample();
}

LinkStatus SteppedLink::status() const {
  LinkStatus s;
  s.source = "stepped";
  s.paused = paused_;
  s.speed = speed_;
  s.realtime = false;
  s.limits = sim_.scenario().limits;
  return s;
}

std::uint64_t SteppedLink::submit(const CommandBody& body) {
  const std::uint64_t id = next_id_++;
  CommandAck ack{id, false, {}};
  if (auto problem = command_problem(body, control_step(sim_.scenario().sim))) {
    ack.reason = *problem;
  } else {
    try {
      apply(body);
      ack.accepted = true;
    } catch (const ConfigError& e) {  // a reset to a scenario that fails validation
      ack.reason = e.what();
    }
  }
  acks_.push_back(std::move(ack));
  return id;
}

std::vector<CommandAck> SteppedLink::take_acks() { return std::exchange(acks_, {}); }

void SteppedLink::apply(const CommandBody& body) {
  if (apply_to_simulation(sim_, body)) {
    if (std::holds_alternative<ResetScenario>(body)) {
      carry_ = 0;
      pending_steps_ = 0;
      fresh_.push_back(sim_.sample());
    }
    return;
  }
  // Pacing: this link's clock is the frame counter.
  if (std::holds_alternative<Pause>(body) || std::holds_alternative<Resume>(body)) {
    paused_ = std::holds_alternative<Pause>(body);
    pending_steps_ = 0;
  } else if (const auto* step = std::get_if<StepOnce>(&body)) {
    if (paused_) pending_steps_ += step->count;  // only while paused, as in the Runner
  } else if (const auto* speed = std::get_if<SetSpeed>(&body)) {
    speed_ = speed->speed;
  }
}

}  // namespace sightline::gui
