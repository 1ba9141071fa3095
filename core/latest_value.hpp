// LatestValue<T>: a wait-free single-writer / single-reader "latest snapshot" (triple
// buffer). The writer never waits; the reader always gets the most recent complete value.
// Used for the 3D view's snapshot of the vehicle.
#pragma once

#include <atomic>
#include <cstdint>

namespace sightline {

template <class T>
class LatestValue {
 public:
  // Writer side: publish a new value.
  void publish(const T& v) {
    slots_[back_] = v;
    const std::uint8_t prev = middle_.exchange(std::uint8_t(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndex;
  }

  // Reader side: copies the newest value into out; returns false if nothing new since the last read.
  bool read(T& out) {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) {
      out = slots_[front_];
      return false;
    }
    const std::uint8_t prev = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndex;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  T slots_[3]{};
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0;   // writer-owned
  std::uint8_t front_ = 2;  // reader-owned
};

}  // namespace sightline
