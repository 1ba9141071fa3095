// SampleRing and LatestValue: the hand-offs out of the sim thread.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/latest_value.hpp"
#include "core/sample_ring.hpp"

namespace sightline {
namespace {

Sample numbered(std::uint64_t i) {
  Sample s;
  s.seq = i;
  s.t = double(i);
  return s;
}

TEST(SampleRing, AReaderThatFallsBehindLosesTheOldestAndCountsThem) {
  SampleRing ring(4);
  SampleRing::Cursor c = ring.cursor();
  for (std::uint64_t i = 0; i < 10; ++i) ring.push(numbered(i));
  std::vector<Sample> out;
  EXPECT_EQ(ring.read(c, out), 4u);
  EXPECT_EQ(c.lost, 6u);
  EXPECT_EQ(c.read, 4u);
  ASSERT_EQ(out.size(), 4u);
  for (std::uint64_t i = 0; i < 4; ++i) EXPECT_EQ(out[i].seq, 6 + i);
  EXPECT_EQ(ring.read(c, out), 0u);
}

TEST(SampleRing, LargeReadsCrossChunksInOrder) {
  SampleRing ring(5000);
  SampleRing::Cursor c = ring.cursor();
  for (std::uint64_t i = 0; i < 3000; ++i) ring.push(numbered(i));
  std::vector<Sample> out;
  EXPECT_EQ(ring.read(c, out, 1000), 1000u);  // several kReadChunk chunks
  EXPECT_EQ(ring.read(c, out), 2000u);
  ASSERT_EQ(out.size(), 3000u);
  for (std::uint64_t i = 0; i < 3000; ++i) ASSERT_EQ(out[i].seq, i);
  EXPECT_EQ(c.lost, 0u);
  EXPECT_EQ(ring.dropped_in_staging(), 0u);
}

TEST(SampleRing, CursorsAreIndependent) {
  SampleRing ring(100);
  SampleRing::Cursor a = ring.cursor();
  for (std::uint64_t i = 0; i < 10; ++i) ring.push(numbered(i));
  SampleRing::Cursor b = ring.cursor(/*latest=*/true);
  std::vector<Sample> out;
  EXPECT_EQ(ring.read(a, out, 3), 3u);
  EXPECT_EQ(ring.read(b, out), 0u);
  ring.push(numbered(10));
  out.clear();
  EXPECT_EQ(ring.read(b, out), 1u);
  EXPECT_EQ(out[0].seq, 10u);
  out.clear();
  EXPECT_EQ(ring.read(a, out), 8u);
  EXPECT_EQ(out.front().seq, 3u);
  EXPECT_EQ(a.lost + b.lost, 0u);
}

// A writer pushing flat out and a slow reader: every sample is either read, in order, or
// counted as lost; the writer finishes without ever waiting.
TEST(SampleRing, ConcurrentSlowReaderSeesAnOrderedStreamAndCountsTheRest) {
  constexpr std::uint64_t kN = 200000;
  SampleRing ring(512, 64);
  SampleRing::Cursor c = ring.cursor();
  std::atomic<bool> done{false};
  std::uint64_t last = 0, out_of_order = 0, first = ~0ull;
  std::thread reader([&] {
    std::vector<Sample> out;
    for (;;) {
      const bool finished = done.load();
      out.clear();
      ring.read(c, out, 100);
      for (const Sample& s : out) {
        if (first == ~0ull) first = s.seq;
        else if (s.seq <= last) ++out_of_order;
        last = s.seq;
      }
      if (finished && out.empty()) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  for (std::uint64_t i = 0; i < kN; ++i) ring.push(numbered(i));
  ring.flush();
  done.store(true);
  reader.join();
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(c.read + c.lost, kN);
  EXPECT_GT(c.lost, 0u) << "the reader was meant to fall behind";
  EXPECT_EQ(last, kN - 1) << "the newest sample always arrives";
  EXPECT_EQ(ring.written(), kN);
}

TEST(LatestValue, ReaderSeesMonotoneValuesAndTheLastOne) {
  LatestValue<Sample> v;
  std::atomic<bool> done{false};
  std::uint64_t regressions = 0, reads = 0;
  std::atomic<std::uint64_t> reader_progress{0};
  std::thread reader([&] {
    Sample s;
    std::uint64_t prev = 0;
    while (!done.load()) {
      if (v.read(s)) {
        ++reads;
        reader_progress.store(reads, std::memory_order_relaxed);
        if (s.seq < prev || s.t != double(s.seq)) ++regressions;  // torn or stale
        prev = s.seq;
      }
    }
  });
  // Publish at least 200000 values, and keep going (bounded) until the reader has had a turn.
  std::uint64_t i = 1;
  for (; i <= 200000 || (reader_progress.load(std::memory_order_relaxed) == 0 && i <= 200000000); ++i) v.publish(numbered(i));
  const std::uint64_t last = i - 1;
  done.store(true);
  reader.join();
  Sample s;
  v.read(s);
  EXPECT_EQ(s.seq, last);
  EXPECT_EQ(regressions, 0u);
  EXPECT_GT(reads, 0u);
}

}  // namespace
}  // namespace sightline
