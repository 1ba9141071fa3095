// ArrivalPredictor: the publisher's spin window follows a steady step period, and predicts
// nothing for a pause, a burst or an unknown period.
#include <gtest/gtest.h>

#include "dds/arrival_predictor.hpp"

using sightline::net::ArrivalPredictor;
using namespace std::chrono_literals;

namespace {
ArrivalPredictor::Clock::time_point at(std::chrono::microseconds us) { return ArrivalPredictor::Clock::time_point(us); }
}  // namespace

TEST(ArrivalPredictor, PredictsTheNextPushOfASteadyPeriod) {
  ArrivalPredictor p;
  for (int i = 0; i <= ArrivalPredictor::kWarm; ++i) p.arrived(at(1000us * i + 10s));
  const auto w = p.next_window();
  ASSERT_TRUE(w.has_value());
  const auto due = at(1000us * (ArrivalPredictor::kWarm + 1) + 10s);
  EXPECT_EQ(due - w->begin, ArrivalPredictor::kLead);
  EXPECT_EQ(w->end - due, ArrivalPredictor::kLag);
  EXPECT_EQ(p.period(), std::chrono::duration_cast<ArrivalPredictor::Clock::duration>(1000us));
}

TEST(ArrivalPredictor, NothingUntilWarmAndAfterAPause) {
  ArrivalPredictor p;
  EXPECT_FALSE(p.next_window());
  for (int i = 0; i < ArrivalPredictor::kWarm; ++i) p.arrived(at(1000us * i));
  EXPECT_FALSE(p.next_window()) << "kWarm - 1 intervals seen";
  p.arrived(at(1000us * ArrivalPredictor::kWarm));
  EXPECT_TRUE(p.next_window());
  p.arrived(at(1000us * ArrivalPredictor::kWarm + 200ms));  // paused for 200 ms
  EXPECT_FALSE(p.next_window());
}

TEST(ArrivalPredictor, TheWindowIsAtMostATenthOfTheStepPeriod) {
  ArrivalPredictor p;
  for (int i = 0; i <= ArrivalPredictor::kWarm; ++i) p.arrived(at(250us * i));  // 4 kHz
  const auto w = p.next_window();
  ASSERT_TRUE(w.has_value());
  EXPECT_LE(w->end - w->begin, std::chrono::duration_cast<ArrivalPredictor::Clock::duration>(25us));
}

TEST(ArrivalPredictor, FollowsASpeedChange) {
  ArrivalPredictor p;
  auto t = at(0us);
  for (int i = 0; i < 20; ++i) p.arrived(t += 1000us);
  for (int i = 0; i < 40; ++i) p.arrived(t += 2000us);  // --speed 0.5
  const double period_us = std::chrono::duration<double, std::micro>(p.period()).count();
  EXPECT_NEAR(period_us, 2000.0, 20.0);
}

TEST(ArrivalPredictor, NothingWhileStepsComeFasterThanItPredicts) {
  ArrivalPredictor p;
  auto t = at(0us);
  for (int i = 0; i < 20; ++i) p.arrived(t += 1000us);
  ASSERT_TRUE(p.next_window());
  p.arrived(t += 100us);  // --speed 10: a step every 100 us
  EXPECT_FALSE(p.next_window()) << "a stale 1 ms window would spin for nothing";
}
