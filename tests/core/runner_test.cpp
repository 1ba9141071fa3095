// Runner (a Session on a thread): commands between steps, acks once applied, validation with
// reasons, non-blocking sample hand-off, pause / single step, and recovery after leaving the
// regular set.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/run/runner.hpp"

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

// Submits and waits (bounded) for the sim thread's ack of that command.
CommandAck submit_and_wait(Runner& r, Command c) {
  const std::uint64_t id = c.id;
  if (auto refusal = r.submit(std::move(c))) return *refusal;
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < end) {
    for (const CommandAck& a : r.take_acks())
      if (a.id == id) return a;
    std::this_thread::sleep_for(1ms);
  }
  return CommandAck{id, false, "no ack within 5 s"};
}

// The newest sample in the ring (every sample carries the session's status).
Sample newest(const Runner& r) {
  SampleRing::Cursor c = r.samples().cursor();
  std::vector<Sample> out;
  r.samples().read(c, out);
  return out.back();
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
  ASSERT_TRUE(submit_and_wait(r, {1, StepOnce{5}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == 5; }));
  const CommandAck ack = submit_and_wait(r, {2, SetGains{{5.0, 1.0, 2.0}}});
  EXPECT_TRUE(ack.accepted) << ack.reason;
  EXPECT_EQ(ack.id, 2u);
  ASSERT_TRUE(submit_and_wait(r, {3, StepOnce{5}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == 10; }));
  std::vector<Sample> all, out;
  r.samples().read(c, all);
  for (const Sample& s : all)
    if (s.logged()) out.push_back(s);
  ASSERT_EQ(out.size(), 11u);  // the initial state and ten steps
  for (const Sample& s : out) EXPECT_EQ(s.gains, (s.seq <= 5 ? Gains{} : Gains{5.0, 1.0, 2.0})) << s.seq;
  // Each applied command is announced by an Update sample that names it.
  std::vector<std::uint64_t> updates;
  for (const Sample& s : all)
    if (s.kind == SampleKind::Update) updates.push_back(s.last_command_id);
  EXPECT_EQ(updates, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(all.back().last_command_id, 3u);
  // The new gain acts: mu_z' = -5 mu_z from step 5 on, and the thrust reflects it.
  EXPECT_LT(out[10].m.mu_z, out[5].m.mu_z * std::exp(-5.0 * 0.005) + 1e-9);
  EXPECT_LT(out[6].u.f, out[4].u.f);
  EXPECT_EQ(r.steps(), 10u) << "paused: no step beyond those asked for";
}

TEST(Runner, InvalidCommandsAreRefusedWithAReasonAndChangeNothing) {
  Runner r(builtin_scenario("orbit"), paused_batch());
  r.start();
  ASSERT_TRUE(submit_and_wait(r, {1, SetGains{{1.0, 2.0, 3.0}}}).accepted);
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
      {ResetNamed{"no-such-scenario"}, "unknown scenario"},
      {ResetNamed{"/etc/passwd"}, "refused"},
      {ResetNamed{"../scenarios/collision.yaml"}, "refused"},
  };
  std::uint64_t id = 10;
  for (const auto& c : cases) {
    const CommandAck ack = submit_and_wait(r, {id, c.body});
    EXPECT_FALSE(ack.accepted) << command_name(c.body);
    EXPECT_EQ(ack.id, id++);
    EXPECT_NE(ack.reason.find(c.mention), std::string::npos) << ack.reason;
  }
  ASSERT_TRUE(submit_and_wait(r, {99, StepOnce{1}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == 1; }));
  ASSERT_TRUE(eventually([&] { return newest(r).seq == 1; }));
  const Sample s = newest(r);
  EXPECT_EQ(s.gains, (Gains{1.0, 2.0, 3.0}));
  EXPECT_EQ(s.task.altitude, 0.58);
  EXPECT_EQ(s.speed, 1.0);
  EXPECT_EQ(s.last_command_id, 99u);  // the refused ones changed nothing, not even this
}

// Bug: an ack said "accepted" for a command later dropped at drain. Now a gain that a reset in
// the same queue makes too stiff is refused by the sim thread, and the sender hears why.
TEST(Runner, AckMeansAppliedEvenWhenAnEarlierResetChangesTheLimit) {
  Runner r(builtin_scenario("orbit"), paused_batch());
  Scenario coarse = builtin_scenario("orbit");
  coarse.sim.dt = 0.01;  // k <= 0.5 / 0.01 = 50 from now on
  // Both are valid when queued (dt = 1 ms: k <= 500) and drained in one batch.
  ASSERT_FALSE(r.submit({1, ResetScenario{coarse}}).has_value());
  ASSERT_FALSE(r.submit({2, SetGains{{100.0, 0, 0}}}).has_value());
  r.start();
  std::vector<CommandAck> acks;
  ASSERT_TRUE(eventually([&] {
    for (CommandAck& a : r.take_acks()) acks.push_back(std::move(a));
    return acks.size() == 2;
  }));
  EXPECT_TRUE(acks[0].accepted) << acks[0].reason;
  EXPECT_FALSE(acks[1].accepted);
  EXPECT_NE(acks[1].reason.find("too stiff"), std::string::npos) << acks[1].reason;
  EXPECT_EQ(newest(r).gains.k_z, 0.0);
  EXPECT_EQ(newest(r).last_command_id, 1u);
}

TEST(Runner, EachCommandHasItsEffect) {
  Runner r(builtin_scenario("orbit"), paused_batch());
  r.start();
  ASSERT_TRUE(submit_and_wait(r, {1, SetLaw{LawKind::VnhcGeneric}}).accepted);
  EXPECT_EQ(newest(r).law, LawKind::VnhcGeneric);
  const Task task{Vec3(0.1, -0.2, 0.0), 0.6};
  ASSERT_TRUE(submit_and_wait(r, {2, SetTask{task}}).accepted);
  EXPECT_EQ(newest(r).task.target, task.target);
  EXPECT_EQ(newest(r).task.altitude, 0.6);
  EXPECT_NEAR(newest(r).m.e_z, 0.02, 1e-12);  // the vehicle is still at 0.58
  const Vec3 v0 = newest(r).x.v;
  ASSERT_TRUE(submit_and_wait(r, {3, ApplyKick{{Vec3(0, 0, 0.25), Vec3::Zero()}}}).accepted);
  EXPECT_NEAR(newest(r).x.v.z() - v0.z(), 0.25, 1e-15);
  EXPECT_NEAR(newest(r).m.mu_z, 0.25, 1e-15);
  ASSERT_TRUE(submit_and_wait(r, {4, SetSpeed{3.5}}).accepted);
  EXPECT_EQ(newest(r).speed, 3.5);
  const std::uint64_t before = r.steps();
  ASSERT_TRUE(submit_and_wait(r, {5, StepOnce{5}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == before + 5; }));
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(r.steps(), before + 5) << "exactly 5 steps";
  EXPECT_TRUE(newest(r).paused);
  ASSERT_TRUE(submit_and_wait(r, {6, ResetNamed{"vertical-kick"}}).accepted);
  EXPECT_TRUE(eventually([&] { return newest(r).kind == SampleKind::Start || newest(r).seq == 0; }));
  EXPECT_NEAR(newest(r).m.mu_z, 0.2, 1e-15);
  EXPECT_EQ(newest(r).law, LawKind::VnhcGeneric) << "a built-in reset by name keeps the law in force";
  ASSERT_TRUE(submit_and_wait(r, {7, ResetScenario{builtin_scenario("vertical-kick")}}).accepted);
  EXPECT_TRUE(eventually([&] { return newest(r).law == LawKind::Vnhc; })) << "a whole scenario brings its own";
}

TEST(Runner, CommandsAfterTheEndAreRefused) {
  Scenario sc = builtin_scenario("orbit");
  sc.sim.duration = 0.01;
  RunnerOptions o;
  o.realtime = false;
  o.stop_at_duration = true;
  Runner r(sc, o);
  r.start();
  r.wait_finished();
  const CommandAck a = submit_and_wait(r, {7, SetGains{{1, 1, 1}}});
  EXPECT_FALSE(a.accepted);
  EXPECT_NE(a.reason.find("ended"), std::string::npos) << a.reason;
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
  ASSERT_TRUE(submit_and_wait(r, {1, Pause{}}).accepted);
  EXPECT_TRUE(newest(r).paused) << "the ack comes after the pause took effect";
  const std::uint64_t held = r.steps();
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(r.steps(), held);
  ASSERT_TRUE(submit_and_wait(r, {2, StepOnce{3}}).accepted);
  ASSERT_TRUE(eventually([&] { return r.steps() == held + 3; }));
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(r.steps(), held + 3);
  ASSERT_TRUE(submit_and_wait(r, {3, Resume{}}).accepted);
  EXPECT_TRUE(eventually([&] { return r.steps() > held + 20; }));
}

TEST(Runner, StepRequestsWhileRunningAreNotReplayedLater) {
  RunnerOptions o;
  o.realtime = true;
  Runner r(builtin_scenario("orbit"), o);
  r.start();
  ASSERT_TRUE(eventually([&] { return r.steps() > 10; }));
  ASSERT_TRUE(submit_and_wait(r, {1, StepOnce{500}}).accepted);  // ignored: not paused
  ASSERT_TRUE(submit_and_wait(r, {2, Pause{}}).accepted);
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
  ASSERT_TRUE(eventually([&] { return !newest(r).regular(); }));
  const std::uint64_t stuck = r.steps();
  EXPECT_EQ(stuck, 150u);  // rho = 0.2 - t reaches 0.05 at t = 0.15 s
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(r.steps(), stuck);
  const Sample s = newest(r);
  EXPECT_TRUE(s.regularity & kRhoLow);
  EXPECT_TRUE(std::isfinite(s.u.f));
  // Read in order from here: in batch the sim flies far ahead of this thread, and the paper's law
  // leaves the regular set again some seconds into the orbit, so the newest sample is the wrong
  // one to look at (under load it was already irregular again). A lossless cursor loses nothing.
  SampleRing::Cursor c = r.samples().lossless_cursor();
  ASSERT_TRUE(submit_and_wait(r, {1, ResetScenario{builtin_scenario("orbit")}}).accepted);
  int starts = 0;  // the ring still holds the first run, from its Start at construction
  bool recovered = false;
  std::vector<Sample> out;
  for (const auto end = std::chrono::steady_clock::now() + 5s; !recovered && std::chrono::steady_clock::now() < end;) {
    out.clear();
    r.samples().read(c, out);
    for (const Sample& x : out) {
      if (x.kind == SampleKind::Start) ++starts;
      if (starts == 2 && x.seq > 100) {  // after the reset's Start
        EXPECT_TRUE(x.regular()) << "step " << x.seq << " after the reset: " << int(x.regularity);
        recovered = true;
        break;
      }
    }
    std::this_thread::sleep_for(1ms);
  }
  r.samples().release(c);
  EXPECT_EQ(starts, 2);
  EXPECT_TRUE(recovered);
}

// Bug: the real-time factor went negative after a reset and counted paused time.
TEST(Runner, RealTimeFactorStaysTrueAcrossResetAndPause) {
  RunnerOptions o;
  o.realtime = true;
  o.speed = 2.0;
  Runner r(builtin_scenario("orbit"), o);
  r.start();
  ASSERT_TRUE(eventually([&] { return newest(r).real_time_factor > 0; }));
  EXPECT_NEAR(newest(r).real_time_factor, 2.0, 0.3);
  ASSERT_TRUE(submit_and_wait(r, {1, ResetScenario{builtin_scenario("orbit")}}).accepted);
  ASSERT_TRUE(submit_and_wait(r, {2, Pause{}}).accepted);
  std::this_thread::sleep_for(700ms);  // paused time must not enter the next window
  ASSERT_TRUE(submit_and_wait(r, {3, Resume{}}).accepted);
  SampleRing::Cursor c = r.samples().cursor(true);
  std::vector<Sample> out;
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < end) {
    r.samples().read(c, out);
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_FALSE(out.empty());
  for (const Sample& s : out) EXPECT_GE(s.real_time_factor, 0.0) << s.t;
  EXPECT_NEAR(out.back().real_time_factor, 2.0, 0.3);
}

// Paused single steps are not paced, so they stay out of the lateness figure.
TEST(Session, PausedSingleStepsDoNotEnterTheLatenessFigure) {
  SessionOptions o;
  o.start_paused = true;
  Session s(builtin_scenario("orbit"), o);
  ASSERT_FALSE(s.submit({1, StepOnce{1000}}).has_value());
  s.drain(0.0);
  EXPECT_EQ(s.advance(100.0), 1000u);  // every requested step, at once, whatever the clock
  EXPECT_EQ(s.sample().lateness_p99, 0.0);
}

TEST(Session, FrameClockPacingIsExact) {
  SessionOptions o;
  o.max_lag = Session::kInf;
  Session s(builtin_scenario("orbit"), o);
  double clock = 0;
  std::uint64_t total = 0;
  for (int frame = 1; frame <= 60; ++frame) {
    s.drain(clock);
    clock = frame / 60.0;
    total += s.advance(clock);
    EXPECT_EQ(total, std::uint64_t(std::floor(frame * 1000.0 / 60.0 + 1e-9))) << frame;
  }
  // Speed 2: twice the steps per frame from the next frame on.
  ASSERT_FALSE(s.submit({1, SetSpeed{2.0}}).has_value());
  s.drain(clock);
  EXPECT_EQ(s.advance(clock + 0.5), 1000u);
}

TEST(Session, RealTimeResyncsInsteadOfSpiralling) {
  SessionOptions o;
  o.max_lag = 0.2;
  Session s(builtin_scenario("orbit"), o);
  s.drain(0.0);
  // 10 s late: the first late step re-anchors, so the backlog is not flown at once.
  EXPECT_EQ(s.advance(0.0), 0u);
  EXPECT_EQ(s.advance(10.0, 1), 1u);
  EXPECT_EQ(s.advance(10.0), 0u);
  EXPECT_GT(s.next_due(10.0), 10.0);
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
  std::uint64_t snapshots = 0, samples = 0;  // snapshots: Update samples seen
  std::thread view([&] {
    std::vector<Sample> out;
    while (!done.load()) {
      out.clear();
      samples += r.samples().read(c, out);
      for (const Sample& s : out) snapshots += s.kind == SampleKind::Update;
      std::this_thread::sleep_for(1ms);
    }
  });
  std::thread tuner([&] {
    for (int i = 0; i < 50; ++i) {
      r.submit({std::uint64_t(i) + 1, SetGains{{0.1 * i, 0.05 * i, 0.02 * i}}});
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
  std::size_t acks = 0;
  for (const CommandAck& a : r.take_acks()) acks += a.accepted;
  EXPECT_EQ(acks, 55u);
  EXPECT_NEAR(newest(r).gains.k_z, 4.9, 1e-12);
}

// The GUI's --duration: the run pauses when sim time reaches it (the step's own sample says
// paused), once per run, whatever the scenario's own duration; resuming goes on past it, and
// single steps asked for before it all run.
TEST(Session, PauseAtPausesOnceAtThatTime) {
  Scenario sc = builtin_scenario("orbit");  // its own duration: 10 s
  SessionOptions o;
  o.realtime = false;
  o.pause_at = 0.25;
  Session s(sc, o);
  EXPECT_EQ(s.advance(0.0, 10000), 250u);
  EXPECT_TRUE(s.sample().paused);
  EXPECT_NEAR(s.sample().t, 0.25, 1e-12);
  EXPECT_EQ(s.advance(0.0, 10000), 0u) << "stays paused";
  ASSERT_FALSE(s.submit({1, Resume{}}).has_value());
  s.drain(0.0);
  EXPECT_EQ(s.advance(0.0, 100), 100u) << "resumed: no second pause past it";
  EXPECT_FALSE(s.sample().paused);
  // A reset starts a new run, which pauses there again; a step request across it runs whole.
  ASSERT_FALSE(s.submit({2, ResetScenario{sc}}).has_value());
  ASSERT_FALSE(s.submit({3, Pause{}}).has_value());
  ASSERT_FALSE(s.submit({4, StepOnce{300}}).has_value());
  s.drain(0.0);
  EXPECT_EQ(s.advance(0.0, 10000), 300u);
  EXPECT_TRUE(s.sample().paused);
}

}  // namespace
}  // namespace sightline
