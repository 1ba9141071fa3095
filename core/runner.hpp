// Runner: owns one Simulation on its own thread (the "sim thread"), in the manner of
// MuJoCo's simulate. Hand-offs, one mechanism each:
//   commands in  -> submit(): validated on the caller's thread, queued, drained between steps
//   samples out  -> samples(): a SampleRing every consumer reads with its own cursor
//   latest state -> read_snapshot(): a LatestValue for the one view that wants "now"
// The sim thread never waits on a consumer. In real-time mode it paces against absolute
// deadlines (start + n dt / speed) and re-anchors, counting a resync, when it falls more
// than kMaxLag behind instead of spiralling.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "core/command.hpp"
#include "core/latest_value.hpp"
#include "core/sample_ring.hpp"

namespace sightline {

struct RunnerOptions {
  bool realtime = true;
  double speed = 1.0;
  bool start_paused = false;
  bool stop_at_duration = false;  // finish after the scenario's duration (CLI); else run on
  std::size_t ring_capacity = 1 << 16;
};

struct RunnerStatus {
  bool paused = false;
  bool finished = false;  // the sim thread has ended (duration reached, or stopped)
  double speed = 1.0;
  double real_time_factor = 0;    // sim time / wall time over the last ~0.5 s
  double lateness_p99 = 0;        // s, step start vs its deadline, last 1024 steps
  std::uint64_t resyncs = 0;      // times pacing re-anchored after falling behind
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_rejected_late = 0;  // valid when queued, not after an earlier command
  RegularityLimits limits;
};

struct Snapshot {
  Sample sample;
  RunnerStatus status;
};

class Runner {
 public:
  static constexpr std::chrono::milliseconds kMaxLag{200};

  Runner(Scenario scenario, RunnerOptions options);  // throws ConfigError
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  void start();
  void stop();            // ask the sim thread to end and join it
  void wait_finished();   // join once it has reached the duration (stop_at_duration)
  bool finished() const { return finished_.load(std::memory_order_acquire); }

  // Thread-safe. Validates against the current settings, then queues.
  CommandAck submit(Command c);

  // Latest sample and status. One reader thread (the view). False if nothing new.
  bool read_snapshot(Snapshot& out) { return snapshot_.read(out); }

  // Every step's sample, in order, for any number of cursors.
  const SampleRing& samples() const { return ring_; }

  std::uint64_t steps() const { return steps_.load(std::memory_order_relaxed); }

 private:
  void run();
  void drain_commands();
  void apply(const CommandBody& c);
  void publish();
  void update_timing(std::chrono::steady_clock::time_point now, double lateness);

  using Clock = std::chrono::steady_clock;

  Simulation sim_;          // sim thread only (after start)
  RunnerOptions options_;
  RunnerStatus status_;     // sim thread only; copied into snapshots

  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<Command> queue_;  // guarded by queue_mutex_
  bool stop_requested_ = false;  // guarded by queue_mutex_
  std::atomic<double> control_step_;  // current control step, for validation on producer threads

  std::uint64_t pending_steps_ = 0;  // sim thread: single steps requested while paused
  Clock::time_point anchor_time_;
  std::uint64_t anchor_step_ = 0;
  bool reanchor_ = true;

  // Timing statistics (sim thread only).
  static constexpr std::size_t kLatenessWindow = 1024;
  double lateness_[kLatenessWindow] = {};
  std::size_t lateness_n_ = 0;
  Clock::time_point rtf_wall_;
  double rtf_sim_ = 0;

  SampleRing ring_;
  LatestValue<Snapshot> snapshot_;
  std::atomic<std::uint64_t> steps_{0};
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace sightline
