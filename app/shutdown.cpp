#include "app/shutdown.hpp"

#include <signal.h>

#include <atomic>
#include <thread>

namespace sightline::app {
namespace {

std::atomic<bool> g_shutdown{false};
static_assert(std::atomic<bool>::is_always_lock_free, "async-signal-safe flag");

extern "C" void on_shutdown_signal(int) { g_shutdown.store(true, std::memory_order_relaxed); }

}  // namespace

void install_shutdown_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_shutdown_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A reader that closes the pipe (`--csv - | head`) makes the next write fail with EPIPE, which
  // the writer reports and turns into exit 1, instead of a silent death by SIGPIPE (141).
  signal(SIGPIPE, SIG_IGN);
}

bool shutdown_requested() { return g_shutdown.load(std::memory_order_relaxed); }

void sleep_unless_shutdown(std::chrono::milliseconds d) {
  const auto until = std::chrono::steady_clock::now() + d;
  while (!shutdown_requested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= until) return;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(until - now, std::chrono::milliseconds(10)));
  }
}

}  // namespace sightline::app
