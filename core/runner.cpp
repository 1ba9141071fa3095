#include "core/runner.hpp"

#include <algorithm>

namespace sightline {

Runner::Runner(Scenario scenario, RunnerOptions options)
    : sim_(std::move(scenario)), options_(options), control_step_(control_step(sim_.scenario().sim)),
      ring_(options.ring_capacity) {
  if (auto problem = command_problem(SetSpeed{options.speed}, control_step_))
    throw ConfigError(*problem);
  status_.paused = options.start_paused;
  status_.speed = options.speed;
  status_.limits = sim_.scenario().limits;
  ring_.push(sim_.sample());  // the initial state is sample 0 (before the thread exists)
  publish();
}

Runner::~Runner() { stop(); }

void Runner::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

void Runner::stop() {
  {
    std::lock_guard lock(queue_mutex_);
    stop_requested_ = true;
  }
  queue_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Runner::wait_finished() {
  if (thread_.joinable()) thread_.join();
}

CommandAck Runner::submit(Command c) {
  CommandAck ack{c.id, false, {}};
  if (auto problem = command_problem(c.body, control_step_.load(std::memory_order_relaxed))) {
    ack.reason = *problem;
    return ack;
  }
  {
    std::lock_guard lock(queue_mutex_);
    queue_.push_back(std::move(c));
  }
  queue_cv_.notify_all();
  ack.accepted = true;
  return ack;
}

void Runner::drain_commands() {
  // try_lock: a producer holding the lock for a moment costs us one step's worth of latency,
  // never a wait.
  std::deque<Command> batch;
  {
    std::unique_lock lock(queue_mutex_, std::try_to_lock);
    if (!lock || queue_.empty()) return;
    batch.swap(queue_);
  }
  for (const Command& c : batch) {
    // Re-check: an earlier command in the batch (a reset) may have changed the step.
    if (command_problem(c.body, control_step(sim_.scenario().sim))) {
      ++status_.commands_rejected_late;
      continue;
    }
    apply(c.body);
    ++status_.commands_applied;
  }
  publish();
}

void Runner::apply(const CommandBody& body) {
  if (apply_to_simulation(sim_, body)) {
    if (std::holds_alternative<ResetScenario>(body)) {
      ring_.push(sim_.sample());  // the new initial state is sample 0 of the new run
      pending_steps_ = 0;
      control_step_.store(control_step(sim_.scenario().sim), std::memory_order_relaxed);
      status_.limits = sim_.scenario().limits;
      reanchor_ = true;
    }
    return;
  }
  // Pacing: the clock is the Runner's.
  if (std::holds_alternative<Pause>(body) || std::holds_alternative<Resume>(body)) {
    status_.paused = std::holds_alternative<Pause>(body);
    pending_steps_ = 0;
    reanchor_ = true;
  } else if (const auto* step = std::get_if<StepOnce>(&body)) {
    // Only meaningful while paused; ignored while running (it is never replayed later).
    if (status_.paused) pending_steps_ = std::min<std::uint64_t>(pending_steps_ + step->count, kMaxStepCount);
  } else if (const auto* speed = std::get_if<SetSpeed>(&body)) {
    status_.speed = speed->speed;
    reanchor_ = true;
  }
}

void Runner::publish() {
  steps_.store(sim_.steps(), std::memory_order_relaxed);
  snapshot_.publish(Snapshot{sim_.sample(), status_});
}

void Runner::update_timing(Clock::time_point now, double lateness) {
  lateness_[lateness_n_++ % kLatenessWindow] = lateness;
  if (lateness_n_ % 256 == 0) {
    const std::size_t n = std::min(lateness_n_, kLatenessWindow);
    double tmp[kLatenessWindow];
    std::copy_n(lateness_, n, tmp);
    std::nth_element(tmp, tmp + n * 99 / 100, tmp + n);
    status_.lateness_p99 = tmp[n * 99 / 100];
  }
  const double wall = std::chrono::duration<double>(now - rtf_wall_).count();
  if (wall >= 0.5) {
    status_.real_time_factor = (sim_.time() - rtf_sim_) / wall;
    rtf_wall_ = now;
    rtf_sim_ = sim_.time();
  }
}

void Runner::run() {
  rtf_wall_ = Clock::now();
  rtf_sim_ = sim_.time();
  for (;;) {
    drain_commands();
    {
      std::unique_lock lock(queue_mutex_, std::try_to_lock);
      if (lock && stop_requested_) break;
    }
    if (options_.stop_at_duration &&
        (sim_.steps() >= sim_.total_steps() || !sim_.sample().regular()))
      break;  // the CLI's run is over (duration reached, or the regular set left)
    const bool idle = (status_.paused && pending_steps_ == 0) || !sim_.sample().regular();
    if (idle) {
      // Nothing to simulate: sleep until a command arrives (or a short timeout).
      std::unique_lock lock(queue_mutex_);
      if (stop_requested_) break;
      queue_cv_.wait_for(lock, std::chrono::milliseconds(20),
                         [&] { return stop_requested_ || !queue_.empty(); });
      reanchor_ = true;
      continue;
    }

    Clock::time_point now = Clock::now();
    double lateness = 0;
    if (options_.realtime && !status_.paused) {
      if (reanchor_) {
        anchor_time_ = now;
        anchor_step_ = sim_.steps();
        reanchor_ = false;
      }
      const auto deadline =
          anchor_time_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                             double(sim_.steps() - anchor_step_) * sim_.scenario().sim.dt / status_.speed));
      if (now < deadline) {
        std::unique_lock lock(queue_mutex_);
        queue_cv_.wait_until(lock, deadline, [&] { return stop_requested_ || !queue_.empty(); });
        if (stop_requested_ || !queue_.empty()) continue;  // handle it first, then re-evaluate
        now = Clock::now();
      }
      lateness = std::chrono::duration<double>(now - deadline).count();
      if (now - deadline > kMaxLag) {
        ++status_.resyncs;
        reanchor_ = true;
      }
    }

    if (status_.paused && pending_steps_ > 0) --pending_steps_;
    if (sim_.step()) {
      const Sample& s = sim_.sample();
      ring_.push(s);
    }
    update_timing(now, lateness);
    publish();
  }
  ring_.flush();
  status_.finished = true;
  publish();
  finished_.store(true, std::memory_order_release);
}

}  // namespace sightline
