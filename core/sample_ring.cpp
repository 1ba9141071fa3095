#include "core/sample_ring.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace sightline {

SampleRing::SampleRing(std::size_t capacity, std::size_t staging)
    : slots_(std::max<std::size_t>(capacity, 1)),
      valid_(slots_.size(), 0),
      staging_(std::max<std::size_t>(staging, 1)) {}

void SampleRing::push(const Sample& s) {
  if (staged_ == staging_.size()) {  // readers held the lock for a whole staging area
    staged_first_ = (staged_first_ + 1) % staging_.size();
    --staged_;
    ++gap_;  // it still takes a ring position (a hole), so every reader counts it as lost
    staging_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  staging_[(staged_first_ + staged_) % staging_.size()] = s;
  ++staged_;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (lock) move_staged_in();
  writer_locked_out_.store(!lock, std::memory_order_relaxed);
}

void SampleRing::push_waiting(const Sample& s, const std::atomic<bool>& abandon) {
  for (;;) {
    // Staged samples go in first (waiting for the lock: a batch run has no deadline), so the
    // lossless readers can reach everything before it and the wait below ends.
    if (staged_ > 0 || gap_ > 0) flush();
    const std::uint64_t pos = written_.load(std::memory_order_acquire);  // where this sample goes
    std::uint64_t slowest = kFree;
    for (const auto& next : lossless_next_) slowest = std::min(slowest, next.load(std::memory_order_acquire));
    if (slowest == kFree || pos < slowest + slots_.size() || abandon.load(std::memory_order_relaxed)) break;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  push(s);
}

SampleRing::Cursor SampleRing::lossless_cursor() {
  std::lock_guard lock(mutex_);
  Cursor c;
  c.next = head_ > slots_.size() ? head_ - slots_.size() : 0;
  for (int i = 0; i < kMaxLossless; ++i) {
    std::uint64_t expected = kFree;
    if (lossless_next_[i].compare_exchange_strong(expected, c.next)) {
      c.lossless_slot = i;
      return c;
    }
  }
  throw std::length_error("SampleRing: no free lossless cursor");
}

void SampleRing::release(Cursor& c) {
  if (c.lossless_slot < 0) return;
  lossless_next_[c.lossless_slot].store(kFree, std::memory_order_release);
  c.lossless_slot = -1;
}

void SampleRing::flush() {
  std::lock_guard lock(mutex_);
  move_staged_in();
  writer_locked_out_.store(false, std::memory_order_relaxed);
}

void SampleRing::move_staged_in() {
  const std::size_t cap = slots_.size();
  if (gap_ > 0) {  // the dropped samples are older than everything still staged
    const std::uint64_t holes = std::min<std::uint64_t>(gap_, cap);
    head_ += gap_ - holes;
    for (std::uint64_t i = 0; i < holes; ++i) valid_[head_++ % cap] = 0;
    gap_ = 0;
  }
  const std::size_t n = staging_.size();
  for (; staged_ > 0; --staged_) {
    valid_[head_ % cap] = 1;
    slots_[head_ % cap] = staging_[staged_first_];
    staged_first_ = (staged_first_ + 1) % n;
    ++head_;
  }
  staged_first_ = 0;
  written_.store(head_, std::memory_order_release);
}

SampleRing::Cursor SampleRing::cursor(bool latest) const {
  std::lock_guard lock(mutex_);
  Cursor c;
  const std::uint64_t oldest = head_ > slots_.size() ? head_ - slots_.size() : 0;
  c.next = latest ? head_ : oldest;
  return c;
}

std::size_t SampleRing::read(Cursor& c, std::vector<Sample>& out, std::size_t max) const {
  std::size_t n = 0;
  std::uint64_t end = UINT64_MAX;  // a read stops at the head it found, never chases the writer
  for (bool more = true; more && n < max;) {
    for (int i = 0; i < 200 && n > 0 && writer_locked_out_.load(std::memory_order_relaxed); ++i)
      std::this_thread::yield();  // let the writer in (bounded: a paused writer never clears it)
    std::lock_guard lock(mutex_);
    const std::uint64_t oldest = head_ > slots_.size() ? head_ - slots_.size() : 0;
    if (c.next < oldest) {
      c.lost += oldest - c.next;
      c.next = oldest;
    }
    if (end == UINT64_MAX) end = head_;
    const std::size_t chunk_end = n + std::min(max - n, kReadChunk);
    for (; c.next < end && n < chunk_end; ++c.next) {
      const std::size_t i = c.next % slots_.size();
      if (!valid_[i]) {
        ++c.lost;
        continue;
      }
      out.push_back(slots_[i]);
      ++n;
    }
    more = c.next < end;
    if (c.lossless_slot >= 0) lossless_next_[c.lossless_slot].store(c.next, std::memory_order_release);
  }
  c.read += n;
  return n;
}

}  // namespace sightline
