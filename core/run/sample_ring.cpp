#include "core/run/sample_ring.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <stdexcept>
#include <thread>

namespace sightline {

namespace {

// The futex word is the atomic's own 32 bits (std::atomic<uint32_t> is lock-free and
// layout-compatible on Linux). Private: the ring is never shared between processes.
long futex(const std::atomic<std::uint32_t>& word, int op, std::uint32_t value, const timespec* timeout) {
  return syscall(SYS_futex, reinterpret_cast<const std::uint32_t*>(&word), op, value, timeout, nullptr, 0);
}

}  // namespace

SampleRing::SampleRing(std::size_t capacity, std::size_t staging)
    : slots_(std::max<std::size_t>(capacity, 1)),
      valid_(slots_.size(), 0),
      staging_(std::max<std::size_t>(staging, 1)) {}

Sample& SampleRing::next_staged() {
  if (staged_ == staging_.size()) {  // readers held the lock for a whole staging area
    staged_first_ = (staged_first_ + 1) % staging_.size();
    --staged_;
    ++gap_;  // it still takes a ring position (a hole), so every reader counts it as lost
    staging_dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  return staging_[(staged_first_ + staged_) % staging_.size()];
}

Sample& SampleRing::next_slot() { return slots_[head_ % slots_.size()]; }

void SampleRing::slot_written() {
  valid_[head_ % slots_.size()] = 1;
  ++head_;
  written_.store(head_, std::memory_order_release);
}

void SampleRing::wait_for_lossless_readers(const std::atomic<bool>& abandon) {
  for (;;) {
    // Staged samples go in first (waiting for the lock: a batch run has no deadline), so the
    // lossless readers can reach everything before it and the wait below ends.
    if (staged_ > 0 || gap_ > 0) flush();
    const std::uint64_t pos = written_.load(std::memory_order_acquire);  // where the next sample goes
    std::uint64_t slowest = kFree;
    for (const auto& next : lossless_next_) slowest = std::min(slowest, next.load(std::memory_order_acquire));
    if (slowest == kFree || pos < slowest + slots_.size() || abandon.load(std::memory_order_relaxed)) return;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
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

bool SampleRing::try_flush() {
  if (staged_ == 0 && gap_ == 0) return true;
  {
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock) return false;
    move_staged_in();
    writer_locked_out_.store(false, std::memory_order_relaxed);
  }
  wake_readers();
  return true;
}

void SampleRing::flush() {
  {
    std::lock_guard lock(mutex_);
    move_staged_in();
    writer_locked_out_.store(false, std::memory_order_relaxed);
  }
  wake_readers();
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

void SampleRing::wake_readers() const {
  epoch_.fetch_add(1, std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) > 0) futex(epoch_, FUTEX_WAKE_PRIVATE, INT_MAX, nullptr);
}

bool SampleRing::wait_for_new(const Cursor& c, std::chrono::microseconds timeout) const {
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  // Read the word before checking, so a move-in after the check changes it and the futex
  // returns at once instead of sleeping through it.
  const std::uint32_t seen = epoch_.load(std::memory_order_seq_cst);
  bool fresh = written_.load(std::memory_order_acquire) > c.next;
  if (!fresh) {
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const timespec ts{static_cast<time_t>(s.count()),
                      static_cast<long>(std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - s).count())};
    futex(epoch_, FUTEX_WAIT_PRIVATE, seen, &ts);
    fresh = written_.load(std::memory_order_acquire) > c.next;
  }
  sleepers_.fetch_sub(1, std::memory_order_seq_cst);
  return fresh;
}

bool SampleRing::spin_for_new(const Cursor& c, std::chrono::steady_clock::time_point until) const {
  for (;;) {
    for (int i = 0; i < 64; ++i) {  // ~64 pause instructions between clock reads
      if (written_.load(std::memory_order_acquire) > c.next) return true;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    }
    if (std::chrono::steady_clock::now() >= until) return written_.load(std::memory_order_acquire) > c.next;
  }
}

SampleRing::Cursor SampleRing::cursor(bool latest) const {
  std::lock_guard lock(mutex_);
  Cursor c;
  const std::uint64_t oldest = head_ > slots_.size() ? head_ - slots_.size() : 0;
  c.next = latest ? head_ : oldest;
  return c;
}

void SampleRing::skip_to_recent(Cursor& c, std::size_t keep) const {
  std::lock_guard lock(mutex_);
  if (head_ > keep && c.next < head_ - keep) {
    c.lost += head_ - keep - c.next;
    c.next = head_ - keep;
  }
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
