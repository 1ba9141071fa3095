// Runner: commands between steps, validation with reasons, non-blocking sample hand-off,
// pause / single step, and recovery after leaving the regular set.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/runner.hpp"

namespace sightline {
namespace {

using namespace std::chrono_literals;

// Polls until pred() holds or 5 s pass; returns pred().
template <class Pred>
bool eventually(Pred pred) {
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (!pred() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(1ms);
  return pred();
}

Snapshot snapshot_of(Runner& r) {
  Snapshot s;
  r.read_snapshot(s);
  return s;
}

RunnerOptions paused_batch() {
  RunnerOptions o;
  o.realtime = false;
  o.start_paused = true;
  return o;
}

TEST(Runner, CommandsTakeEffectBetweenSteps) {
  Runner r(builtin_scenario("vertical-kick"), paused_batch());
  SampleRing::Cursor c = r.samples().cursor();
  r.start();
  ASSERT_TRUE(r.submit({1, StepOnce{5}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == 5; }));
  const CommandAck ack = r.submit({2, SetGains{{5.0, 1.0, 2.0}}});
  EXPECT_TRUE(ack.accepted) << ack.reason;
  EXPECT_EQ(ack.id, 2u);
  ASSERT_TRUE(r.submit({3, StepOnce{5}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == 10; }));
  std::vector<Sample> out;
  r.samples().read(c, out);
  ASSERT_EQ(out.size(), 11u);  // the initial state and ten steps
  for (const Sample& s : out) EXPECT_EQ(s.gains, (s.seq <= 5 ? Gains{} : Gains{5.0, 1.0, 2.0})) << s.seq;
  // The new gain acts: mu_z' = -5 mu_z from step 5 on, and the thrust reflects it.
  EXPECT_LT(out[10].m.mu_z, out[5].m.mu_z * std::exp(-5.0 * 0.005) + 1e-9);
  EXPECT_LT(out[6].u.f, out[4].u.f);
  EXPECT_EQ(r.steps(), 10u) << "paused: no step beyond those asked for";
}

TEST(Runner, InvalidCommandsAreRefusedWithAReasonAndChangeNothing) {
  Runner r(builtin_scenario("orbit"), paused_batch());
  r.start();
  ASSERT_TRUE(r.submit({1, SetGains{{1.0, 2.0, 3.0}}}).accepted);
  Scenario bad = builtin_scenario("orbit");
  bad.vehicle.mass = -1;
  const struct {
    CommandBody body;
    const char* mention;
  } cases[] = {
      {SetGains{{std::nan(""), 0, 0}}, "k_z"},
      {SetGains{{0, -1, 0}}, "k_yaw"},
      {SetGains{{0, 0, 1e7}}, "too stiff"},
      {SetTask{{Vec3(0, std::numeric_limits<double>::infinity(), 0), 0.5}}, "task.target"},
      {SetTask{{Vec3::Zero(), std::nan("")}}, "task.altitude"},
      {SetSpeed{0.0}, "speed"},
      {SetSpeed{std::nan("")}, "speed"},
      {StepOnce{0}, "step.count"},
      {ApplyKick{{Vec3(100, 0, 0), Vec3::Zero()}}, "kick.delta_v"},
      {ResetScenario{bad}, "vehicle.mass"},
  };
  std::uint64_t id = 10;
  for (const auto& c : cases) {
    const CommandAck ack = r.submit({id, c.body});
    EXPECT_FALSE(ack.accepted) << command_name(c.body);
    EXPECT_EQ(ack.id, id++);
    EXPECT_NE(ack.reason.find(c.mention), std::string::npos) << ack.reason;
  }
  ASSERT_TRUE(r.submit({99, StepOnce{1}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == 1; }));
  ASSERT_TRUE(eventually([&] { return snapshot_of(r).sample.seq == 1; }));
  const Snapshot s = snapshot_of(r);
  EXPECT_EQ(s.sample.gains, (Gains{1.0, 2.0, 3.0}));
  EXPECT_EQ(s.sample.task.altitude, 0.58);
  EXPECT_EQ(s.status.speed, 1.0);
  EXPECT_EQ(s.status.commands_applied, 2u);
}

TEST(Runner, AReaderThatNeverReadsDoesNotSlowTheSim) {
  Scenario sc = builtin_scenario("orbit");
  sc.sim.duration = 20.0;
  RunnerOptions o;
  o.realtime = false;
  o.stop_at_duration = true;
  o.ring_capacity = 1000;
  Runner r(sc, o);
  SampleRing::Cursor idle = r.samples().cursor();
  r.start();
  r.wait_finished();
  EXPECT_EQ(r.steps(), 20000u);
  std::vector<Sample> out;
  r.samples().read(idle, out);
  EXPECT_EQ(idle.read, 1000u);
  EXPECT_EQ(idle.lost, 20001u - 1000u);
  EXPECT_EQ(out.back().seq, 20000u);
  EXPECT_EQ(out.front().seq, 19001u);
}

TEST(Runner, PauseHoldsAndSingleStepAdvancesExactly) {
  RunnerOptions o;
  o.realtime = true;
  Runner r(builtin_scenario("orbit"), o);
  r.start();
  ASSERT_TRUE(eventually([&] { return r.steps() > 20; }));
  ASSERT_TRUE(r.submit({1, Pause{}}).accepted);
  ASSERT_TRUE(eventually([&] { return snapshot_of(r).status.paused; }));
  const std::uint64_t held = r.steps();
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(r.steps(), held);
  ASSERT_TRUE(r.submit({2, StepOnce{3}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == held + 3; }));
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(r.steps(), held + 3);
  ASSERT_TRUE(r.submit({3, Resume{}}).accepted);
  EXPECT_TRUE(eventually([&] { return r.steps() > held + 20; }));
}

TEST(Runner, StepRequestsWhileRunningAreNotReplayedLater) {
  RunnerOptions o;
  o.realtime = true;
  Runner r(builtin_scenario("orbit"), o);
  r.start();
  ASSERT_TRUE(eventually([&] { return r.steps() > 10; }));
  ASSERT_TRUE(r.submit({1, StepOnce{500}}).accepted);  // ignored: not paused
  ASSERT_TRUE(r.submit({2, Pause{}}).accepted);
  ASSERT_TRUE(eventually([&] { return snapshot_of(r).status.paused; }));
  const std::uint64_t held = r.steps();
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(r.steps(), held);
}

TEST(Runner, ZeroDurationTakesNoStep) {
  Scenario sc = builtin_scenario("orbit");
  sc.sim.duration = 0;
  RunnerOptions o;
  o.stop_at_duration = true;
  Runner r(sc, o);
  r.start();
  r.wait_finished();
  EXPECT_EQ(r.steps(), 0u);
}

TEST(Runner, RejectsANonFiniteSpeedUpFront) {
  RunnerOptions o;
  o.speed = std::nan("");
  EXPECT_THROW(Runner(builtin_scenario("orbit"), o), ConfigError);
}

TEST(Runner, StopsAtTheRegularSetBoundaryAndResetRecovers) {
  Scenario sc = builtin_scenario("orbit");
  sc.task = {Vec3(0, 0, 0.58), 0.58};
  State x;
  x.p = Vec3(0.2, 0, 0.58);
  x.v = Vec3(-1, 0, 0);
  x.q = Quat(0, 0, 0, 1);
  sc.initial = x;
  RunnerOptions o;
  o.realtime = false;
  Runner r(sc, o);
  r.start();
  ASSERT_TRUE(eventually([&] { return !snapshot_of(r).sample.regular(); }));
  const std::uint64_t stuck = r.steps();
  EXPECT_EQ(stuck, 150u);  // rho = 0.2 - t reaches 0.05 at t = 0.15 s
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(r.steps(), stuck);
  const Snapshot s = snapshot_of(r);
  EXPECT_TRUE(s.sample.regularity & kRhoLow);
  EXPECT_TRUE(std::isfinite(s.sample.u.f));
  ASSERT_TRUE(r.submit({1, ResetScenario{builtin_scenario("orbit")}}).accepted);
  EXPECT_TRUE(eventually([&] { return snapshot_of(r).sample.regular() && r.steps() > 100; }));
}

// The GUI's pattern: a reader thread polling snapshot and ring while commands arrive from
// another thread. Run under ThreadSanitizer in CI.
TEST(Runner, ConcurrentReadersAndCommandSources) {
  RunnerOptions o;
  o.realtime = true;
  o.speed = 20.0;
  Runner r(builtin_scenario("orbit"), o);
  SampleRing::Cursor c = r.samples().cursor();
  r.start();
  std::atomic<bool> done{false};
  std::uint64_t snapshots = 0, samples = 0;
  std::thread view([&] {
    Snapshot s;
    std::vector<Sample> out;
    while (!done.load()) {
      if (r.read_snapshot(s)) ++snapshots;
      out.clear();
      samples += r.samples().read(c, out);
      std::this_thread::sleep_for(1ms);
    }
  });
  std::thread tuner([&] {
    for (int i = 0; i < 50; ++i) {
      r.submit({std::uint64_t(i), SetGains{{0.1 * i, 0.05 * i, 0.02 * i}}});
      if (i % 10 == 0) r.submit({1000u + i, ApplyKick{{Vec3(0, 0, 0.01), Vec3::Zero()}}});
      std::this_thread::sleep_for(2ms);
    }
  });
  tuner.join();
  std::this_thread::sleep_for(20ms);
  done.store(true);
  view.join();
  r.stop();
  EXPECT_GT(snapshots, 10u);
  EXPECT_GT(samples, 100u);
  EXPECT_EQ(c.lost, 0u);
  Snapshot last;
  r.read_snapshot(last);
  EXPECT_EQ(last.status.commands_applied, 55u);
  EXPECT_NEAR(last.sample.gains.k_z, 4.9, 1e-12);
}

}  // namespace
}  // namespace sightline
