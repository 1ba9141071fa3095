// SeqGaps: the holes a viewer draws and counts are exactly the steps that never arrived.
#include <gtest/gtest.h>

#include "core/run/sample.hpp"

using namespace sightline;

TEST(SeqGaps, AContiguousStreamHasNoHole) {
  SeqGaps g;
  EXPECT_FALSE(g(SampleKind::Start, 0));
  for (std::uint64_t s = 1; s <= 1000; ++s) EXPECT_FALSE(g(SampleKind::Step, s)) << s;
  EXPECT_EQ(g.missed(), 0u);
}

TEST(SeqGaps, MissingStepsAreOneHoleAndCounted) {
  SeqGaps g;
  g(SampleKind::Start, 0);
  for (std::uint64_t s = 1; s <= 10; ++s) g(SampleKind::Step, s);
  EXPECT_TRUE(g(SampleKind::Step, 250));   // 11 .. 249 never arrived
  EXPECT_FALSE(g(SampleKind::Step, 251));
  EXPECT_TRUE(g(SampleKind::Step, 260));   // 252 .. 259
  EXPECT_EQ(g.missed(), 239u + 8u);
}

TEST(SeqGaps, PublishEveryNIsNotAHole) {
  SeqGaps g;
  g(SampleKind::Step, 100);  // joined mid-run: the first sample is no hole
  for (std::uint64_t s = 110; s <= 1000; s += 10) EXPECT_FALSE(g(SampleKind::Step, s)) << s;
  EXPECT_TRUE(g(SampleKind::Step, 1030));  // 1010 and 1020 missing
  EXPECT_EQ(g.missed(), 2u);
}

TEST(SeqGaps, UpdatesAndResetsAreNotHoles) {
  SeqGaps g;
  g(SampleKind::Start, 0);
  g(SampleKind::Step, 1);
  EXPECT_FALSE(g(SampleKind::Update, 1));  // same state, settings changed
  g(SampleKind::Step, 2);
  EXPECT_FALSE(g(SampleKind::Start, 0));   // a reset starts afresh
  EXPECT_FALSE(g(SampleKind::Step, 1));
  EXPECT_FALSE(g(SampleKind::Step, 2));
  EXPECT_EQ(g.missed(), 0u);
}
