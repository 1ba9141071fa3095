// Session: the one driver of a simulation. It owns the Simulation, the command queue, the
// pacing policy and the session status, and writes every Sample into one SampleRing. It is
// synchronous: whoever owns it supplies a clock and calls drain() and advance().
//   Runner (core/run/runner.hpp)      a Session on its own thread with the wall clock
//   the GUI's stepped mode        a Session advanced per frame by a fixed sim time (frame clock)
//   batch (Runner, realtime off)  every step is due at once; the ring waits for lossless readers
//
// Pacing (real-time): step n -> n+1 is due when clock >= anchor + (n + 1 - n0) dt / speed, so sim
// time never runs ahead of the clock. The anchor (clock, n0) is reset on start, resume, speed
// change and reset, and whenever a step starts more than max_lag behind its deadline (a resync,
// instead of spiralling). Paused: only requested single steps are due.
//
// Commands: submit() validates on the caller's thread and queues; drain() applies them between
// steps (try_lock: a producer never makes the sim wait) and re-checks what can change in between
// (the gains' stiffness limit after a reset to another dt). The ack is produced when the command
// is applied or refused at that point, never earlier, and waits in take_acks().
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <vector>

#include "core/run/command.hpp"
#include "core/run/sample_ring.hpp"
#include "core/run/simulation.hpp"

namespace sightline {

struct SessionOptions {
  bool realtime = true;  // pace against the clock given to advance(); false: batch, as fast as possible
  double speed = 1.0;
  bool start_paused = false;
  bool stop_at_duration = false;  // done once the scenario's duration is reached (CLI runs)
  std::optional<double> pause_at{};  // s of sim time: pause there, once per run (the GUI's --duration)
  double max_lag = 0.2;           // s behind a deadline before pacing re-anchors (inf: never)
  std::size_t ring_capacity = 1 << 16;  // samples (a minute at 1 kHz for the plots and a slow reader)
  std::size_t ring_staging = 8192;      // samples the writer holds while a reader has the lock
};

class Session {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  Session(Scenario scenario, SessionOptions options);  // throws ConfigError

  // --- any thread -----------------------------------------------------------------------------
  // Validates against the current settings. A refusal is returned at once; otherwise the command
  // is queued and its ack (applied, or refused at apply time) comes from take_acks(origin).
  // `origin` tells submitters apart, so each takes only its own acks.
  std::optional<CommandAck> submit(Command c, int origin = 0);
  std::vector<CommandAck> take_acks(int origin = 0);
  void request_stop();  // done() turns true; a wait_for_work() in progress returns
  const SampleRing& samples() const { return ring_; }
  SampleRing& samples() { return ring_; }
  std::uint64_t steps() const { return steps_.load(std::memory_order_relaxed); }
  bool realtime() const { return options_.realtime; }

  // --- the owner's thread only ----------------------------------------------------------------
  // Applies the queued commands; `now` is the clock reading [s] (events re-anchor pacing there).
  void drain(double now);
  // Runs the steps due at clock time `now` [s], at most max_steps; returns how many ran.
  std::size_t advance(double now, std::size_t max_steps = SIZE_MAX);
  // Clock time at which the next step is due (<= now: due now); kInf: none until a command.
  double next_due(double now) const;
  bool done() const;
  // Sleeps until `deadline`, a queued command or request_stop(). Before sleeping it makes sure
  // the last sample is in the ring, not staged behind a reader's lock (otherwise, paused, the
  // status a command just changed would never reach a reader): if the lock is busy it sleeps
  // at most 1 ms and tries again on the next call. A deadline within kCommandWakeHorizon is
  // slept to without waking for commands: that step applies them, and a storm of commands
  // between steps would otherwise wake the sim thread (and emit an Update sample) for each.
  static constexpr std::chrono::microseconds kCommandWakeHorizon{2000};
  void wait_for_work(std::chrono::steady_clock::time_point deadline);
  // End of the run: flushes the ring and refuses whatever is still queued.
  void finish();
  Sample sample() const;  // the newest sample written
  const Simulation& simulation() const { return sim_; }

 private:
  struct Queued {
    Command command;
    int origin;
  };
  struct Answer {
    CommandAck ack;
    int origin;
  };

  bool apply(const Queued& q);  // false: refused at apply time
  bool refuse(const Queued& q, std::string reason);
  void pause(bool paused);
  void emit(SampleKind kind);
  void set_status(Sample& out) const;  // the status fields of the newest sample
  void reanchor() { anchor_pending_ = true; }
  void record_lateness(double lateness);
  void update_rtf(double now);
  void hand_over_acks(bool wait);

  Simulation sim_;
  SessionOptions options_;
  SampleRing ring_;

  // Producers' side.
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Queued> queue_;          // guarded by queue_mutex_
  std::atomic<bool> stop_{false};
  // The settings submit() validates against on producer threads; the sim thread re-checks
  // when it applies (an earlier command in the queue may have changed them).
  std::atomic<double> dt_, control_period_;
  std::atomic<LawKind> law_;
  SimSettings validation_settings() const;
  void publish_validation_settings();  // sim thread, after a reset or a law switch
  std::atomic<std::uint64_t> steps_{0};
  std::mutex ack_mutex_;
  std::vector<Answer> acks_;          // guarded by ack_mutex_

  // Owner's side.
  std::vector<Answer> outbox_;  // acks not yet handed over (the ack lock was busy)
  // The status of the newest sample written (emit() copies the simulation's sample straight into
  // the ring with these fields set; sample() rebuilds it).
  SampleKind last_kind_ = SampleKind::Start;
  std::int64_t stamp_ns_ = 0;     // the clock as last read
  std::uint32_t unstamped_ = 0;   // batch steps since the clock was read
  bool paused_ = false;
  bool paused_at_once_ = false;  // this run has reached options_.pause_at
  double speed_ = 1.0;
  std::uint64_t pending_steps_ = 0;  // single steps requested while paused
  std::uint64_t last_command_id_ = 0;
  bool anchor_pending_ = true;
  double anchor_clock_ = 0;
  std::uint64_t anchor_step_ = 0;
  double last_now_ = 0;  // the latest clock reading given to drain() or advance()

  // Timing statistics.
  static constexpr std::size_t kLatenessWindow = 1024;
  double lateness_[kLatenessWindow] = {};
  std::size_t lateness_n_ = 0;
  double lateness_p99_ = 0;
  bool rtf_window_open_ = false;
  double rtf_clock_ = 0, rtf_sim_ = 0, rtf_ = 0;
};

}  // namespace sightline
