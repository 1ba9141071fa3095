// SampleRing: the bounded hand-off of samples from the sim thread to its consumers (plots,
// DDS publisher, CSV writer). The writer never blocks: it tries the ring's lock and, if a
// reader holds it, keeps the sample in a small staging area that is moved in on the next
// successful try. Each consumer owns a Cursor; a consumer that falls behind the ring's
// capacity loses the oldest samples and the Cursor counts them.
// Batch runs have no deadline, so there the writer may wait instead: push_waiting() holds a
// sample back while a *lossless* cursor (lossless_cursor()) would lose it.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <vector>

#include "core/run/sample.hpp"

namespace sightline {

class SampleRing {
 public:
  // staging: samples the writer can hold while a reader has the lock (8192: 8 ms at the
  // fastest real-time rate, 1000x; minutes at 1x).
  explicit SampleRing(std::size_t capacity, std::size_t staging = 8192);

  // Writer (the sim thread only). Never blocks; if the staging area overflows while
  // readers hold the lock, the oldest staged sample is dropped (every reader sees the gap).
  void push(const Sample& s) {
    push(s, [](Sample&) {});
  }
  // The same, with finish(copy) applied to the ring's copy (a session's status fields): the
  // sample is copied once, into its slot when the lock is free, into staging when not.
  template <class Finish>
  void push(const Sample& s, Finish&& finish);
  // Writer: waits (polling) while a lossless cursor is a whole capacity behind, then pushes.
  // Gives up waiting once `abandon` is set (the run is being stopped).
  void push_waiting(const Sample& s, const std::atomic<bool>& abandon) {
    push_waiting(s, abandon, [](Sample&) {});
  }
  template <class Finish>
  void push_waiting(const Sample& s, const std::atomic<bool>& abandon, Finish&& finish) {
    wait_for_lossless_readers(abandon);
    push(s, finish);
  }
  // Writer: moves staged samples in, waiting for the lock (call once the sim has stopped).
  void flush();
  // Writer: moves staged samples in if the lock is free; true when nothing is left staged. A
  // writer about to go idle calls it, so its last sample does not wait for a next push.
  bool try_flush();

  struct Cursor {
    std::uint64_t next = 0;  // ring position of the next sample to read
    std::uint64_t lost = 0;  // samples this reader missed
    std::uint64_t read = 0;  // samples this reader received
    int lossless_slot = -1;  // >= 0: push_waiting() waits for this reader
  };
  // A cursor that starts at the oldest sample still held (or at the newest, if `latest`).
  Cursor cursor(bool latest = false) const;
  // A cursor from the oldest sample held, which push_waiting() never overruns. At most
  // kMaxLossless at a time; release() it when done reading. Throws std::length_error if none is free.
  Cursor lossless_cursor();
  void release(Cursor& c);
  static constexpr int kMaxLossless = 4;

  // Copies up to `max` unread samples into out (appending); returns how many. Readers give
  // way: the lock is released every kReadChunk samples and, if the writer's last try failed,
  // the reader yields (briefly, bounded) so the writer can move its staged samples in. A large
  // read therefore never overflows the staging area; the writer still never waits.
  std::size_t read(Cursor& c, std::vector<Sample>& out, std::size_t max = SIZE_MAX) const;
  // Moves a cursor more than `keep` samples behind the newest to `keep` behind it; the skipped
  // samples count as lost. For a reader that wants a recent view, not every sample (the ROS 2
  // publisher, which decimates): it never copies more than it will look at. Not for a lossless cursor.
  void skip_to_recent(Cursor& c, std::size_t keep) const;
  static constexpr std::size_t kReadChunk = 128;

  // Reader: sleeps until the writer moves in a sample this cursor has not read, wake_readers()
  // is called, or `timeout` passes; true if there is something to read. The writer pays one
  // atomic increment per push, plus a futex wake (no wait, ever) only while someone sleeps.
  bool wait_for_new(const Cursor& c, std::chrono::microseconds timeout) const;
  void wake_readers() const;  // any thread: every wait_for_new() returns now
  // Reader: busy-waits (no syscall) until a sample this cursor has not read is moved in or
  // `until` passes; true if there is something to read. For a reader that knows when the next
  // push is due and cannot afford a futex wake-up's latency (the DDS publisher's spin window).
  bool spin_for_new(const Cursor& c, std::chrono::steady_clock::time_point until) const;

  std::uint64_t written() const { return written_.load(std::memory_order_acquire); }
  std::uint64_t dropped_in_staging() const { return staging_dropped_.load(std::memory_order_relaxed); }
  std::size_t capacity() const { return slots_.size(); }

 private:
  void move_staged_in();  // lock held
  Sample& next_slot();     // lock held, nothing staged: the slot of the next position
  void slot_written();     // lock held: that slot now holds the next position's sample
  Sample& next_staged();   // lock not held: the staging slot for the next sample (drops the oldest if full)
  void wait_for_lossless_readers(const std::atomic<bool>& abandon);

  mutable std::mutex mutex_;
  std::vector<Sample> slots_;        // guarded by mutex_
  std::vector<char> valid_;          // guarded: false marks a hole left by a staging drop
  std::uint64_t head_ = 0;           // guarded: positions [head_ - capacity, head_) are held
  std::vector<Sample> staging_;      // writer-owned
  std::size_t staged_ = 0, staged_first_ = 0;
  std::uint64_t gap_ = 0;            // writer-owned: staged samples dropped, not yet marked
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> staging_dropped_{0};
  std::atomic<bool> writer_locked_out_{false};  // the writer's last try_lock failed
  // wait_for_new()/wake: a futex word bumped on every move-in, and the number of sleepers.
  mutable std::atomic<std::uint32_t> epoch_{0};
  mutable std::atomic<int> sleepers_{0};
  static constexpr std::uint64_t kFree = UINT64_MAX;
  // Next position of each lossless cursor (kFree: slot unused); written by its reader.
  mutable std::atomic<std::uint64_t> lossless_next_[kMaxLossless] = {kFree, kFree, kFree, kFree};
};

template <class Finish>
void SampleRing::push(const Sample& s, Finish&& finish) {
  bool moved = false;
  {
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (lock) {
      move_staged_in();  // the older staged samples first
      Sample& slot = next_slot();
      slot = s;
      finish(slot);
      slot_written();
      moved = true;
    }
    writer_locked_out_.store(!lock, std::memory_order_relaxed);
  }
  if (moved) {
    wake_readers();  // after unlocking: the woken reader's first step is to lock
    return;
  }
  Sample& staged = next_staged();
  staged = s;
  finish(staged);
  ++staged_;
}

}  // namespace sightline
