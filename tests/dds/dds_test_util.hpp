// Helpers for the DDS tests: test-unique domain ids and bounded waits (no sleeps as
// synchronization: every wait polls a condition and gives up at a deadline).
#pragma once

#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

namespace sightline::net::test {

// A domain id that differs between concurrently running test processes (and between the
// tests of one binary through `offset`), so parallel runs never cross-talk. [10, 230).
inline int unique_domain(int offset) { return 10 + int((unsigned(getpid()) * 7u + unsigned(offset)) % 220u); }  // 231: kept empty
inline std::string unique_vehicle(const std::string& base) { return base + "-" + std::to_string(getpid()); }

template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace sightline::net::test
