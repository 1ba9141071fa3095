#include "core/run/runner.hpp"

#include <pthread.h>
#include <sys/prctl.h>

#include <chrono>
#include <cstring>

namespace sightline {

Runner::Runner(Scenario scenario, RunnerOptions options) : session_(std::move(scenario), options) {}

Runner::~Runner() { stop(); }

void Runner::start() {
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
}

std::string Runner::set_realtime_priority(int priority) {
  if (!thread_.joinable()) return "the sim thread is not running";
  sched_param param{};
  param.sched_priority = priority;
  if (const int err = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &param); err != 0)
    return std::strerror(err);
  return "";
}

void Runner::stop() {
  session_.request_stop();
  if (thread_.joinable()) thread_.join();
}

void Runner::wait_finished() {
  if (thread_.joinable()) thread_.join();
}

void Runner::run() {
  // 1 us timer slack instead of Linux's default 50 us: a step is due at an exact time, and the
  // sleep before it would otherwise end up to 50 us late (and jitter by as much).
  prctl(PR_SET_TIMERSLACK, 1000UL);
  pthread_setname_np(pthread_self(), "sl-sim");
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  const auto seconds = [&](Clock::time_point t) { return std::chrono::duration<double>(t - t0).count(); };
  for (;;) {
    double now = seconds(Clock::now());
    session_.drain(now);
    if (session_.done()) break;
    if (session_.advance(now, 1) > 0) continue;  // one step per turn: commands land between steps
    now = seconds(Clock::now());
    const double due = session_.next_due(now);
    if (due <= now) continue;
    session_.wait_for_work(due == Session::kInf
                               ? Clock::time_point::max()
                               : t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(due)));
  }
  session_.finish();
  finished_.store(true, std::memory_order_release);
}

}  // namespace sightline
