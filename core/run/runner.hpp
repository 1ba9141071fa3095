// Runner: a Session (core/run/session.hpp) on its own thread, the "sim thread", paced by the wall
// clock, in the manner of MuJoCo's simulate. Hand-offs, one mechanism each:
//   commands in  -> submit(): validated on the caller's thread, queued, applied between steps;
//                   the ack comes back from take_acks() once the sim thread applied (or refused) it
//   samples out  -> samples(): the SampleRing every consumer reads with its own cursor; each
//                   Sample carries the session's status (paused, speed, last command, timing)
// The sim thread never waits on a consumer in real-time mode. In batch mode (realtime = false)
// it runs as fast as it can and waits only for lossless readers (SampleRing::lossless_cursor).
#pragma once

#include <atomic>
#include <string>
#include <thread>

#include "core/run/session.hpp"

namespace sightline {

using RunnerOptions = SessionOptions;

class Runner {
 public:
  Runner(Scenario scenario, RunnerOptions options);  // throws ConfigError
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  void start();
  // After start(): runs the sim thread under SCHED_FIFO at `priority` (1-99), so that the
  // process's own DDS threads and other programs on a busy machine no longer delay its steps.
  // Returns "" or why the system refused (it needs CAP_SYS_NICE or an rtprio limit, ulimit -r).
  std::string set_realtime_priority(int priority);
  void stop();           // ask the sim thread to end and join it
  void wait_finished();  // join once the session is done (stop_at_duration)
  bool finished() const { return finished_.load(std::memory_order_acquire); }

  // Thread-safe (Session::submit, Session::take_acks).
  std::optional<CommandAck> submit(Command c, int origin = 0) { return session_.submit(std::move(c), origin); }
  std::vector<CommandAck> take_acks(int origin = 0) { return session_.take_acks(origin); }

  const SampleRing& samples() const { return session_.samples(); }
  SampleRing& samples() { return session_.samples(); }
  std::uint64_t steps() const { return session_.steps(); }
  bool realtime() const { return session_.realtime(); }
  // For pieces that talk to the session from other threads (dds/sim_bridge): only Session's
  // "any thread" members may be used through it while the sim thread runs.
  Session& session() { return session_; }

 private:
  void run();

  Session session_;  // the sim thread's, after start(), but for its thread-safe members
  std::atomic<bool> finished_{false};
  std::thread thread_;
};

}  // namespace sightline
