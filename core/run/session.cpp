#include "core/run/session.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include <fmt/format.h>

namespace sightline {

namespace {

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

Session::Session(Scenario scenario, SessionOptions options)
    : sim_(std::move(scenario)),
      options_(options),
      ring_(options.ring_capacity, options.ring_staging),
      dt_(sim_.scenario().sim.dt),
      control_period_(sim_.scenario().sim.control_period),
      law_(sim_.scenario().sim.law) {
  if (auto problem = command_problem(SetSpeed{options.speed}, sim_.scenario().sim)) throw ConfigError(*problem);
  if (!(options.max_lag > 0)) throw ConfigError(fmt::format("max_lag must be positive, got {}", options.max_lag));
  paused_ = options.start_paused;
  speed_ = options.speed;
  emit(SampleKind::Start);  // the initial state is sample 0
}

// ------------------------------------------------------------------------------ any thread

std::optional<CommandAck> Session::submit(Command c, int origin) {
  const auto refusal = [&](std::string reason) { return CommandAck{c.id, false, std::move(reason)}; };
  // A named reset is resolved here, once, off the sim thread (it may read a file); from then on
  // it is a ResetScenario like any other.
  if (const auto* named = std::get_if<ResetNamed>(&c.body)) {
    try {
      c.body = ResetScenario{resolve_named_reset(named->name), is_builtin_scenario(named->name)};
    } catch (const std::exception& e) {  // ConfigError, or a YAML/IO error
      return refusal(e.what());
    }
  }
  if (auto problem = command_problem(c.body, validation_settings()))
    return refusal(*problem);
  {
    std::lock_guard lock(queue_mutex_);
    if (stop_.load(std::memory_order_relaxed)) return refusal("the simulation has ended");
    queue_.push_back(Queued{std::move(c), origin});
  }
  queue_cv_.notify_all();
  return std::nullopt;
}

std::vector<CommandAck> Session::take_acks(int origin) {
  std::vector<CommandAck> out;
  std::lock_guard lock(ack_mutex_);
  std::erase_if(acks_, [&](Answer& a) {
    if (a.origin != origin) return false;
    out.push_back(std::move(a.ack));
    return true;
  });
  return out;
}

void Session::request_stop() {
  {
    std::lock_guard lock(queue_mutex_);
    stop_.store(true, std::memory_order_relaxed);
  }
  queue_cv_.notify_all();
}

// ------------------------------------------------------------------------------ owner

void Session::drain(double now) {
  last_now_ = now;
  hand_over_acks(false);
  std::deque<Queued> batch;
  {
    // try_lock: a producer holding the lock for a moment costs us one step's latency, never a wait.
    std::unique_lock lock(queue_mutex_, std::try_to_lock);
    if (!lock || queue_.empty()) return;
    batch.swap(queue_);
  }
  bool changed = false;  // an accepted command whose effect no sample shows yet
  for (const Queued& q : batch) {
    const bool reset = std::holds_alternative<ResetScenario>(q.command.body) ||
                       std::holds_alternative<SetVehiclePreset>(q.command.body);
    if (apply(q)) changed = !reset;  // a reset has just emitted its own Start sample
  }
  if (changed) emit(SampleKind::Update);
  hand_over_acks(false);
}

bool Session::apply(const Queued& q) {
  const CommandBody& body = q.command.body;
  // Re-check what an earlier command in the queue may have changed: a reset to another dt
  // moves the gains' stiffness limit, and a law switch changes which gains it applies to.
  const SimSettings& sim = sim_.scenario().sim;
  if (const auto* g = std::get_if<SetGains>(&body))
    if (auto problem = gains_problem(g->gains, control_step(sim), sim.law)) return refuse(q, *problem);
  if (const auto* l = std::get_if<SetLaw>(&body))
    if (auto problem = gains_problem(sim_.scenario().gains, control_step(sim), l->law))
      return refuse(q, "set-law: " + *problem);
  if (const auto* d = std::get_if<SetDisturbance>(&body))
    if (auto problem = disturbance_problem(d->disturbance, sim.dt)) return refuse(q, *problem);
  std::optional<Scenario> tuned;  // a built-in reset flown with the law and gains in force
  if (const auto* r = std::get_if<ResetScenario>(&body); r && r->keep_law_and_gains) {
    tuned = r->scenario;
    tuned->sim.law = sim.law;
    tuned->gains = sim_.scenario().gains;
    tuned->gains_given = ~GainMask{0};
    if (auto problem = gains_problem(tuned->gains, control_step(tuned->sim), tuned->sim.law))
      return refuse(q, "reset: " + *problem);
  }
  // The rest of a real vehicle's settings depend on the vehicle flown: checked on the scenario
  // they would make (a preset's rotors must lift its airframe, ...).
  const auto problem_of = [&](auto&& change) -> std::optional<std::string> {
    Scenario next = sim_.scenario();
    change(next);
    try {
      validate(next);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return std::nullopt;
  };
  if (const auto* a = std::get_if<SetActuators>(&body))
    if (auto p = problem_of([&](Scenario& s) { s.actuators = a->actuators; })) return refuse(q, "set-actuators: " + *p);
  if (const auto* e = std::get_if<SetEstimate>(&body))
    if (auto p = problem_of([&](Scenario& s) { s.estimate = e->estimate; })) return refuse(q, "set-estimate: " + *p);
  if (const auto* m = std::get_if<SetLawModel>(&body))
    if (auto p = problem_of([&](Scenario& s) { s.law_model = m->model; })) return refuse(q, "set-law-model: " + *p);
  if (const auto* v = std::get_if<SetVehiclePreset>(&body)) {
    tuned = sim_.scenario();
    if (!apply_vehicle_preset(*tuned, v->preset))
      return refuse(q, fmt::format("set-vehicle: unknown preset '{}' ({})", v->preset, vehicle_preset_list()));
    try {
      validate(*tuned);
    } catch (const ConfigError& e) {
      return refuse(q, fmt::format("set-vehicle: {}", e.what()));
    }
  }
  last_command_id_ = q.command.id;
  struct Visitor {
    Session& s;
    const std::optional<Scenario>& tuned;
    void operator()(const SetGains& c) { s.sim_.set_gains(c.gains); }
    void operator()(const SetTask& c) { s.sim_.set_task(c.task); }
    void operator()(const SetLaw& c) {
      s.sim_.set_law(c.law);
      s.publish_validation_settings();
    }
    void operator()(const ApplyKick& c) { s.sim_.apply_kick(c.kick); }
    void operator()(const SetDisturbance& c) { s.sim_.set_disturbance(c.disturbance); }
    void operator()(const SetActuators& c) { s.sim_.set_actuators(c.actuators); }  // validated above
    void operator()(const SetEstimate& c) { s.sim_.set_estimate(c.estimate); }
    void operator()(const SetLawModel& c) { s.sim_.set_law_model(c.model); }
    void operator()(const SetVehiclePreset&) { (*this)(ResetScenario{*tuned, false}); }
    void operator()(const ResetScenario& c) {
      s.sim_.reset(tuned ? *tuned : c.scenario);  // validated on submit (and, tuned, just above)
      s.paused_at_once_ = false;  // a new run pauses at options_.pause_at again
      s.steps_.store(0, std::memory_order_relaxed);
      s.publish_validation_settings();
      s.pending_steps_ = 0;
      s.reanchor();
      s.emit(SampleKind::Start);
    }
    void operator()(const ResetNamed&) {}  // resolved into a ResetScenario by submit()
    void operator()(const Pause&) { s.pause(true); }
    void operator()(const Resume&) { s.pause(false); }
    void operator()(const StepOnce& c) {
      // Only meaningful while paused; ignored while running (and never replayed later).
      if (s.paused_) s.pending_steps_ = std::min<std::uint64_t>(s.pending_steps_ + c.count, kMaxStepCount);
    }
    void operator()(const SetSpeed& c) {
      s.speed_ = c.speed;
      s.reanchor();
    }
  };
  std::visit(Visitor{*this, tuned}, body);
  outbox_.push_back(Answer{CommandAck{q.command.id, true, {}}, q.origin});
  return true;
}

SimSettings Session::validation_settings() const {
  SimSettings s;
  s.dt = dt_.load(std::memory_order_relaxed);
  s.control_period = control_period_.load(std::memory_order_relaxed);
  s.law = law_.load(std::memory_order_relaxed);
  return s;
}

void Session::publish_validation_settings() {
  const SimSettings& s = sim_.scenario().sim;
  dt_.store(s.dt, std::memory_order_relaxed);
  control_period_.store(s.control_period, std::memory_order_relaxed);
  law_.store(s.law, std::memory_order_relaxed);
}

void Session::pause(bool paused) {
  paused_ = paused;
  pending_steps_ = 0;
  reanchor();
}

bool Session::refuse(const Queued& q, std::string reason) {
  outbox_.push_back(Answer{CommandAck{q.command.id, false, std::move(reason)}, q.origin});
  return false;
}

void Session::hand_over_acks(bool wait) {
  if (outbox_.empty()) return;
  std::unique_lock lock(ack_mutex_, std::defer_lock);
  if (wait)
    lock.lock();
  else if (!lock.try_lock())
    return;  // the next drain tries again
  for (Answer& a : outbox_) acks_.push_back(std::move(a));
  outbox_.clear();
}

std::size_t Session::advance(double now, std::size_t max_steps) {
  const double before = last_now_;
  last_now_ = now;
  const double dt = sim_.scenario().sim.dt;
  std::size_t n = 0;
  while (n < max_steps && !done() && sim_.sample().regular()) {
    double lateness = std::numeric_limits<double>::quiet_NaN();  // NaN: not a paced step
    if (paused_) {
      if (pending_steps_ == 0) break;
      --pending_steps_;
    } else if (options_.realtime) {
      if (anchor_pending_) {  // anchored at the clock reading when the event happened
        anchor_clock_ = before;
        anchor_step_ = sim_.steps();
        anchor_pending_ = false;
        rtf_window_open_ = false;
      }
      // Due once the clock has covered the step's end (the 1e-9 step keeps frame clocks exact).
      const double owed = (now - anchor_clock_) * speed_ / dt;
      const double index = double(sim_.steps() + 1 - anchor_step_);
      if (owed + 1e-9 < index) break;
      lateness = (owed - index) * dt / speed_;
      if (lateness > options_.max_lag) reanchor();
    }
    if (!sim_.step()) {  // a non-finite value: the state stays, the sample says why
      emit(SampleKind::Update);
      break;
    }
    ++n;
    steps_.store(sim_.steps(), std::memory_order_relaxed);
    if (!std::isnan(lateness)) record_lateness(lateness);
    // Paused in the step's own sample, so a viewer sees the run stop there; resuming goes on
    // (the same run does not pause there again). Single steps already asked for still run.
    if (options_.pause_at && !paused_at_once_ && sim_.time() >= *options_.pause_at - 0.5 * dt) {
      paused_at_once_ = true;
      if (!paused_) {
        paused_ = true;
        reanchor();
      }
    }
    emit(SampleKind::Step);
    if (paused_ && pending_steps_ == 0) break;
  }
  update_rtf(now);
  return n;
}

double Session::next_due(double now) const {
  if (done() || !sim_.sample().regular()) return kInf;
  if (paused_) return pending_steps_ > 0 ? now : kInf;
  if (!options_.realtime || anchor_pending_) return now;
  return anchor_clock_ + double(sim_.steps() + 1 - anchor_step_) * sim_.scenario().sim.dt / speed_;
}

bool Session::done() const {
  if (stop_.load(std::memory_order_relaxed)) return true;
  return options_.stop_at_duration && (sim_.steps() >= sim_.total_steps() || !sim_.sample().regular());
}

void Session::wait_for_work(std::chrono::steady_clock::time_point deadline) {
  // Bounded, so that a clock jump or a lost notification costs at most 100 ms.
  const auto now = std::chrono::steady_clock::now();
  deadline = std::min(deadline, now + (ring_.try_flush() ? std::chrono::milliseconds(100) : std::chrono::milliseconds(1)));
  if (deadline - now <= kCommandWakeHorizon) {
    std::this_thread::sleep_until(deadline);
    return;
  }
  std::unique_lock lock(queue_mutex_);
  queue_cv_.wait_until(lock, deadline, [&] { return stop_.load(std::memory_order_relaxed) || !queue_.empty(); });
}

void Session::finish() {
  std::deque<Queued> left;
  {
    std::lock_guard lock(queue_mutex_);
    stop_.store(true, std::memory_order_relaxed);  // submit() refuses from now on
    left.swap(queue_);
  }
  for (const Queued& q : left) refuse(q, "the simulation has ended");
  hand_over_acks(true);
  ring_.flush();
}

void Session::record_lateness(double lateness) {
  lateness_[lateness_n_++ % kLatenessWindow] = lateness;
  if (lateness_n_ % 256 == 0) {
    const std::size_t n = std::min(lateness_n_, kLatenessWindow);
    double tmp[kLatenessWindow];
    std::copy_n(lateness_, n, tmp);
    std::nth_element(tmp, tmp + n * 99 / 100, tmp + n);
    lateness_p99_ = tmp[n * 99 / 100];
  }
}

void Session::update_rtf(double now) {
  // The window restarts whenever pacing re-anchors (reset, pause, resume, speed): paused time
  // and the jump of t back to 0 never enter it.
  if (!rtf_window_open_ || paused_) {
    rtf_window_open_ = !paused_;
    rtf_clock_ = now;
    rtf_sim_ = sim_.time();
    return;
  }
  if (now - rtf_clock_ >= 0.5) {
    rtf_ = (sim_.time() - rtf_sim_) / (now - rtf_clock_);
    rtf_clock_ = now;
    rtf_sim_ = sim_.time();
  }
}

void Session::emit(SampleKind kind) {
  last_kind_ = kind;
  // The clock costs about 20 ns, a twentieth of a step: batch steps read it every 16th sample
  // (stamps then lag by at most 16 steps' compute, ~7 us); live samples and status changes always.
  if (options_.realtime || kind != SampleKind::Step || ++unstamped_ >= 16) {
    stamp_ns_ = realtime_ns();
    unstamped_ = 0;
  }
  const auto status = [this](Sample& out) { set_status(out); };
  if (options_.realtime)
    ring_.push(sim_.sample(), status);
  else
    ring_.push_waiting(sim_.sample(), stop_, status);  // batch: lossless readers get every sample
}

void Session::set_status(Sample& out) const {
  out.kind = last_kind_;
  out.paused = paused_;
  out.speed = speed_;
  out.last_command_id = last_command_id_;
  out.stamp_ns = stamp_ns_;
  out.real_time_factor = rtf_;
  out.lateness_p99 = lateness_p99_;
}

Sample Session::sample() const {
  Sample s = sim_.sample();
  set_status(s);
  return s;
}

}  // namespace sightline
