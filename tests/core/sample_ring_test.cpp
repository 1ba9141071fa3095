// SampleRing: the hand-off out of the sim thread.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/run/sample_ring.hpp"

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

// Batch runs: push_waiting() never overruns a lossless cursor, however slow its reader.
TEST(SampleRing, ALosslessReaderGetsEverySampleInOrder) {
  SampleRing ring(64, 8);
  SampleRing::Cursor c = ring.lossless_cursor();
  constexpr std::uint64_t kN = 20000;
  std::atomic<bool> never{false};
  std::uint64_t got = 0, out_of_order = 0;
  std::thread reader([&] {
    std::vector<Sample> out;
    while (got < kN) {
      out.clear();
      ring.read(c, out, 7);  // small, slow reads: the writer must wait for them
      for (const Sample& s : out) out_of_order += s.seq != got++;
      if (got % 1000 < 7) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  for (std::uint64_t i = 0; i < kN; ++i) ring.push_waiting(numbered(i), never);
  ring.flush();
  reader.join();
  EXPECT_EQ(got, kN);
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(c.lost, 0u);
  ring.release(c);
  // Released: the writer no longer waits for it.
  for (std::uint64_t i = 0; i < 1000; ++i) ring.push_waiting(numbered(kN + i), never);
  EXPECT_EQ(ring.written(), kN + 1000);
}

TEST(SampleRing, AnAbandonedWaitStopsWaiting) {
  SampleRing ring(4, 4);
  SampleRing::Cursor c = ring.lossless_cursor();  // never reads
  std::atomic<bool> abandon{true};
  for (std::uint64_t i = 0; i < 100; ++i) ring.push_waiting(numbered(i), abandon);
  ring.flush();
  std::vector<Sample> out;
  ring.read(c, out);
  EXPECT_EQ(c.lost, 96u);
  EXPECT_EQ(out.size(), 4u);
}

}  // namespace
}  // namespace sightline
