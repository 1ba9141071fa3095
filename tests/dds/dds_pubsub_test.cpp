// sightline/state: conversion, an in-process round trip of every field, and a reliable 1 kHz
// stream from a real-time Runner with zero loss and contiguous sequence numbers.
#include <gtest/gtest.h>

#include <time.h>

#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include "core/run/runner.hpp"
#include "core/run/scenario.hpp"
#include "dds/convert.hpp"
#include "dds/participant.hpp"
#include "dds/remote_vehicle.hpp"
#include "dds/sim_bridge.hpp"
#include "dds_test_util.hpp"

namespace sightline::net {
namespace {

using std::chrono::milliseconds;

// Fifteen gains, no two equal (a swap in the conversion would show).
Gains distinctive_gains() {
  return {1.25, 2.5, 3.75, 4.125, 5.0625, 6.5, 7.75, 8.875, 9.25, 10.5, 11.75, 12.125, 13.375, 14.5, 15.625};
}

// A sample whose every field holds a distinct, non-round value.
Sample distinctive_sample(std::uint64_t seq) {
  Sample s;
  s.seq = seq;
  s.t = 0.001 * double(seq) + 1.0 / 3.0;
  s.x.p = Vec3(0.1, -0.2, 0.3 + 1e-17);
  s.x.v = Vec3(1.5, -2.5, std::nextafter(3.5, 4.0));
  s.x.q = Quat(0.9, 0.1, -0.3, 0.2);  // deliberately not normalized: bits must survive
  s.x.omega = Vec3(-0.01, 0.02, -0.03);
  s.u.f = 9.80665;
  s.u.tau = Vec3(0.0, -1e-300, 7.25);
  s.m = Metrics{0.11, 0.12, 0.13, 0.14, 0.15, 1.0708, 0.97, 12.5};
  s.gains = distinctive_gains();
  s.disturbance = Disturbance{Vec3(0.3, -0.1, 0.01), Vec3(-0.2, 0.4, 1e-3), 3.25};
  s.task = Task{Vec3(0.5, -0.5, 0.05), 0.61};
  s.law = LawKind::VnhcGeneric;
  s.regularity = kS3Low | kCondHigh;
  s.limits = RegularityLimits{0.0625, 0.03125, 12345.5};
  s.kind = seq % 2 ? SampleKind::Step : SampleKind::Update;
  s.paused = true;
  s.speed = 2.75;
  s.last_command_id = (std::uint64_t(1) << 62) + seq;
  s.stamp_ns = 1765700000123456789LL;
  s.real_time_factor = 1.0 / 7.0;
  s.lateness_p99 = 3.0e-5;
  // A law with a state of its own (every entry distinct), its estimate and its limits.
  if (seq % 3 != 2) {
    s.law = LawKind::VnhcStation;
    for (int i = 0; i < kMaxLawState; ++i) s.law_state(i) = 0.5 + i / 7.0 + double(seq);
    s.wind_estimate = Vec3(0.31, -0.07, 1e-9);
    s.law_limits = kRollSaturated | kEstimateClipped;
  }
  // A real vehicle: rotors, what the law saw, the settings in force.
  s.rotor_thrust = Vec4(0.071, -0.5, 1e-7, 0.0733 + double(seq));
  s.saturated = seq % 2 == 1;
  s.seen.p = Vec3(0.1 + 1e-9, -0.2, 0.3);
  s.seen.q = Quat(0.89, 0.11, -0.29, 0.21);
  s.vehicle_preset = "crazyflie";
  s.vehicle = VehicleParams{0.031, 9.8, Vec3(1.5e-5, 1.6e-5, 2.9e-5)};
  s.actuators = Actuators{ActuatorModel::Rotors, RotorLayout::Plus, 0.047, 2.4e-8, 7.9e-11, 10.5, 2499.5, 0.071};
  s.estimate = EstimateModel{(std::uint64_t(1) << 63) + 5, 1e-3, 2e-3, 3e-3, 4e-3, Vec3(0.01, -0.02, 0.03), 0.007};
  s.law_mass = 0.033;
  s.law_inertia = Vec3(1.7e-5, 1.8e-5, 3.1e-5);
  return s;
}

void expect_same(const Sample& a, const Sample& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.x.p, b.x.p);
  EXPECT_EQ(a.x.v, b.x.v);
  EXPECT_EQ(a.x.q.coeffs(), b.x.q.coeffs());
  EXPECT_EQ(a.x.omega, b.x.omega);
  EXPECT_EQ(a.u.f, b.u.f);
  EXPECT_EQ(a.u.tau, b.u.tau);
  EXPECT_EQ(a.m.e_pt, b.m.e_pt);
  EXPECT_EQ(a.m.e_z, b.m.e_z);
  EXPECT_EQ(a.m.mu_z, b.m.mu_z);
  EXPECT_EQ(a.m.mu_yaw, b.m.mu_yaw);
  EXPECT_EQ(a.m.mu_pitch, b.m.mu_pitch);
  EXPECT_EQ(a.m.rho, b.m.rho);
  EXPECT_EQ(a.m.s3, b.m.s3);
  EXPECT_EQ(a.m.cond, b.m.cond);
  EXPECT_EQ(a.gains, b.gains);
  EXPECT_EQ(a.disturbance, b.disturbance);
  EXPECT_EQ(a.task.target, b.task.target);
  EXPECT_EQ(a.task.altitude, b.task.altitude);
  EXPECT_EQ(a.law, b.law);
  EXPECT_EQ(a.regularity, b.regularity);
  EXPECT_EQ(a.limits.min_abs_s3, b.limits.min_abs_s3);
  EXPECT_EQ(a.limits.min_rho, b.limits.min_rho);
  EXPECT_EQ(a.limits.max_cond, b.limits.max_cond);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.paused, b.paused);
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_EQ(a.last_command_id, b.last_command_id);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.real_time_factor, b.real_time_factor);
  EXPECT_EQ(a.lateness_p99, b.lateness_p99);
  EXPECT_EQ(a.law_state, b.law_state);
  EXPECT_EQ(a.wind_estimate, b.wind_estimate);
  EXPECT_EQ(a.law_limits, b.law_limits);
  EXPECT_EQ(a.rotor_thrust, b.rotor_thrust);
  EXPECT_EQ(a.saturated, b.saturated);
  EXPECT_EQ(a.seen.p, b.seen.p);
  EXPECT_EQ(a.seen.q.coeffs(), b.seen.q.coeffs());
  EXPECT_EQ(a.vehicle_preset, b.vehicle_preset);
  EXPECT_EQ(a.vehicle.mass, b.vehicle.mass);
  EXPECT_EQ(a.vehicle.inertia, b.vehicle.inertia);
  EXPECT_EQ(a.actuators, b.actuators);
  EXPECT_EQ(a.estimate, b.estimate);
  EXPECT_EQ(a.law_mass, b.law_mass);
  EXPECT_EQ(a.law_inertia, b.law_inertia);
}

// The bridge sends the current state again (an Update of the sample before it) to a reader whose
// match it hears while the stream is quiet, which under TSan can follow the first writes. The
// samples without those resends; each resend must repeat the state before it.
std::vector<Sample> without_resends(const std::vector<Sample>& got, std::uint64_t& resends) {
  std::vector<Sample> out;
  resends = 0;
  for (const Sample& s : got) {
    if (s.kind == SampleKind::Update && !out.empty() && s.seq == out.back().seq) {
      EXPECT_EQ(s.x.p, out.back().x.p) << "a resend of seq " << s.seq << " is not the state before it";
      ++resends;
      continue;
    }
    out.push_back(s);
  }
  return out;
}

TEST(DdsConvert, StateRoundTripKeepsEveryField) {
  const Sample s = distinctive_sample(42);
  wire::VehicleState w;
  to_wire(s, w);
  std::string problem;
  const std::optional<Sample> back = from_wire(w, &problem);
  ASSERT_TRUE(back) << problem;
  expect_same(s, *back);
  EXPECT_EQ(w.law_state().size(), 16u);
  // A stateless law sends no law state.
  const Sample calm = distinctive_sample(2);
  to_wire(calm, w);
  EXPECT_EQ(w.law_state().size(), 0u);
  expect_same(calm, *from_wire(w, &problem));
}

// No silent fallback: a law this build does not know is not shown as vnhc.
TEST(DdsConvert, AnUnknownLawOnTheWireIsRefusedNotGuessed) {
  wire::VehicleState w;
  to_wire(distinctive_sample(1), w);
  w.law(static_cast<wire::ControlLaw>(57));
  std::string problem;
  EXPECT_FALSE(from_wire(w, &problem).has_value());
  EXPECT_NE(problem.find("unknown law 57"), std::string::npos) << problem;
}

TEST(DdsConvert, CommandsRoundTrip) {
  std::string problem;
  const CommandBody bodies[] = {SetGains{Gains{1, 2, 3}},
                                SetTask{Task{Vec3(1, 2, 3), 4}},
                                Pause{},
                                Resume{},
                                StepOnce{17},
                                SetSpeed{2.5},
                                SetLaw{LawKind::VnhcGeneric},
                                ApplyKick{Kick{Vec3(0.1, 0, 0), Vec3(0, 0.2, 0)}},
                                SetDisturbance{Disturbance{Vec3(0.3, 0, 0), Vec3(0, 0.2, 0), 4.0}}};
  for (const CommandBody& b : bodies) {
    ASSERT_FALSE(wire_problem(b, "v"));
    const wire::Command w = to_wire(b, 99, "v");
    EXPECT_EQ(w.command_id(), 99u);
    EXPECT_EQ(w.target_vehicle(), "v");
    const auto back = from_wire(w, &problem);
    ASSERT_TRUE(back) << problem;
    EXPECT_EQ(back->index(), b.index());
  }
  const auto g = std::get<SetGains>(*from_wire(to_wire(SetGains{distinctive_gains()}, 1, "v"), &problem));
  EXPECT_EQ(g.gains, distinctive_gains());
  const Disturbance wind{Vec3(0.3, -0.1, 0.01), Vec3(-0.2, 0.4, 1e-3), 3.25};
  const auto d = std::get<SetDisturbance>(*from_wire(to_wire(SetDisturbance{wind}, 1, "v"), &problem));
  EXPECT_EQ(d.disturbance, wind);
  for (LawKind law : kAllLaws) {  // every law, both directions, in commands and in states
    const auto l = std::get<SetLaw>(*from_wire(to_wire(SetLaw{law}, 1, "v"), &problem));
    EXPECT_EQ(l.law, law) << law_name(law);
    Sample s = distinctive_sample(1);
    s.law = law;
    wire::VehicleState w;
    to_wire(s, w);
    const auto back = from_wire(w, &problem);
    ASSERT_TRUE(back) << problem;
    EXPECT_EQ(back->law, law) << law_name(law);
  }
  const auto k = std::get<StepOnce>(*from_wire(to_wire(StepOnce{17}, 1, "v"), &problem));
  EXPECT_EQ(k.count, 17u);

  // A reset travels as its name; the sim's Session resolves it (core tests cover that).
  const auto reset = from_wire(to_wire(ResetNamed{"vertical-kick"}, 1, "v"), &problem);
  ASSERT_TRUE(reset) << problem;
  EXPECT_EQ(std::get<ResetNamed>(*reset).name, "vertical-kick");
  // What cannot travel is refused before it is sent.
  EXPECT_TRUE(wire_problem(ResetScenario{builtin_scenario("orbit")}, "v").has_value());
  EXPECT_NE(wire_problem(ResetNamed{std::string(256, 'x')}, "v").value_or("").find("at most 255"), std::string::npos);
  EXPECT_FALSE(wire_problem(ResetNamed{std::string(255, 'x')}, "v").has_value());
  EXPECT_TRUE(wire_problem(Pause{}, std::string(300, 'v')).has_value());

  wire::Command bad = to_wire(Pause{}, 1, "v");
  bad.kind(static_cast<wire::CommandKind>(77));
  EXPECT_FALSE(from_wire(bad, &problem));
  EXPECT_NE(problem.find("unknown command kind 77"), std::string::npos) << problem;
}

TEST(DdsPubSub, EveryFieldSurvivesTheWire) {
  DdsOptions o;
  o.domain = test::unique_domain(1);
  o.vehicle_id = test::unique_vehicle("fields");
  o.hold_for_readers = 1;  // every sample: the bridge writes once the reader has matched
  SampleRing ring(64);
  std::vector<Sample> sent;
  for (std::uint64_t i = 0; i < 5; ++i) sent.push_back(distinctive_sample(i));
  for (const Sample& s : sent) ring.push(s);
  ring.flush();

  RemoteVehicle remote(o);
  SimBridge bridge(ring, o);
  ASSERT_TRUE(test::wait_until([&] { return remote.received() >= sent.size(); }, milliseconds(10000)))
      << "received " << remote.received();
  bridge.finish();
  ASSERT_TRUE(test::wait_until([&] { return remote.received() >= sent.size() + bridge.stats().resent; },
                               milliseconds(10000)));
  std::vector<Sample> all;
  SampleRing::Cursor c = remote.samples().cursor(false);
  remote.samples().read(c, all);
  std::uint64_t resends = 0;
  const std::vector<Sample> got = without_resends(all, resends);
  EXPECT_EQ(resends, bridge.stats().resent);
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) expect_same(sent[i], got[i]);
  EXPECT_TRUE(remote.state_writer_matched());
  EXPECT_EQ(bridge.stats().published, sent.size());
  EXPECT_EQ(bridge.stats().lost, 0u);
}

TEST(DdsPubSub, PublishEveryZeroIsAnErrorNotOne) {
  DdsOptions o;
  o.domain = test::unique_domain(5);
  o.publish_every = 0;
  SampleRing ring(4);
  EXPECT_THROW(SimBridge(ring, o), std::runtime_error);
}

TEST(DdsPubSub, PublishEveryNthStep) {
  DdsOptions o;
  o.domain = test::unique_domain(2);
  o.vehicle_id = test::unique_vehicle("every");
  o.publish_every = 10;
  o.hold_for_readers = 1;  // every sample: the bridge writes once the reader has matched
  SampleRing ring(256);
  for (std::uint64_t i = 0; i < 100; ++i) {
    Sample x = distinctive_sample(i);
    x.kind = SampleKind::Step;  // status updates are always published; steps every 10th
    ring.push(x);
  }
  ring.flush();
  RemoteVehicle remote(o);
  SimBridge bridge(ring, o);
  ASSERT_TRUE(test::wait_until([&] { return remote.received() >= 10; }, milliseconds(10000)));
  bridge.finish();
  ASSERT_TRUE(test::wait_until([&] { return remote.received() >= 10 + bridge.stats().resent; }, milliseconds(10000)));
  std::vector<Sample> all;
  SampleRing::Cursor c = remote.samples().cursor(false);
  remote.samples().read(c, all);
  std::uint64_t resends = 0;
  const std::vector<Sample> got = without_resends(all, resends);
  EXPECT_EQ(resends, bridge.stats().resent);
  ASSERT_EQ(got.size(), 10u);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].seq, 10 * i);
}

TEST(DdsPubSub, ReliableSubscriberLosesNothingAt1kHz) {
  DdsOptions o;
  o.domain = test::unique_domain(3);
  o.vehicle_id = test::unique_vehicle("rate");
  o.hold_for_readers = 1;  // every sample: the bridge writes once the reader has matched
  Scenario s = load_scenario("orbit");
  RunnerOptions ro;
  ro.realtime = true;  // paced at dt = 1 ms: 1 kHz
  Runner runner(s, ro);
  RemoteVehicle remote(o);
  SimBridge bridge(runner, o);
  runner.start();
  constexpr std::uint64_t kSteps = 3000;  // 3 s at 1 kHz
  ASSERT_TRUE(test::wait_until([&] { return runner.steps() >= kSteps; }, milliseconds(30000)));
  runner.stop();
  bridge.finish();
  const BridgeStats st = bridge.stats();
  EXPECT_GE(st.published, kSteps + 1);  // sample 0 + every step
  EXPECT_EQ(st.lost, 0u);
  // Plus the bridge's resends (see without_resends).
  const std::uint64_t expected = st.published + st.resent;
  ASSERT_TRUE(test::wait_until([&] { return remote.received() >= expected; }, milliseconds(10000)))
      << remote.received() << " of " << expected;
  std::vector<Sample> all;
  SampleRing::Cursor c = remote.samples().cursor(false);
  remote.samples().read(c, all);
  EXPECT_EQ(c.lost, 0u);
  ASSERT_EQ(all.size(), expected);
  std::uint64_t resends = 0;
  const std::vector<Sample> got = without_resends(all, resends);
  EXPECT_EQ(resends, st.resent);
  ASSERT_EQ(got.size(), st.published);
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].seq, i) << "gap or reorder at " << i;
    ASSERT_TRUE(got[i].regular());
  }
}

// Bug: batch --dds lost most samples to a reader that could not keep up, and exited 0. In batch
// mode the sim now waits for its reliable readers: a slow one still gets every sample.
TEST(DdsPubSub, BatchModeDeliversEverySampleToASlowReliableReader) {
  DdsOptions o;
  o.domain = test::unique_domain(4);
  o.vehicle_id = test::unique_vehicle("batch");
  o.hold_for_readers = 1;  // sample 0 waits for the reader too
  Scenario s = load_scenario("orbit");
  s.sim.dt = 0.0002;
  s.sim.duration = 3.0;  // 15001 samples, published as fast as the readers take them
  RunnerOptions ro;
  ro.realtime = false;
  ro.stop_at_duration = true;
  Runner runner(s, ro);
  RemoteVehicle remote(o);
  SampleRing::Cursor c = remote.samples().lossless_cursor();
  SimBridge bridge(runner, o);
  ASSERT_TRUE(bridge.wait_for_readers(1, milliseconds(10000)));
  runner.start();
  std::vector<Sample> got, chunk;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (got.size() < 15001 && std::chrono::steady_clock::now() < deadline) {
    chunk.clear();
    remote.samples().read(c, chunk, 500);
    got.insert(got.end(), chunk.begin(), chunk.end());
    std::this_thread::sleep_for(milliseconds(2));  // a slow reader: ~250 samples per ms at most
  }
  runner.wait_finished();
  bridge.finish();
  remote.samples().release(c);
  EXPECT_EQ(bridge.stats().lost, 0u);
  EXPECT_EQ(c.lost, 0u);
  std::uint64_t resends = 0;
  got = without_resends(got, resends);
  EXPECT_LE(resends, bridge.stats().resent);
  ASSERT_EQ(got.size(), 15001u);
  for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].seq, i) << "gap or reorder";
}

// --- joining a running sim -------------------------------------------------------------------

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return std::int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// A real-time sim that has flown for 1.2 s: its writer holds a full second of history.
struct FlyingSim {
  explicit FlyingSim(const DdsOptions& o, bool paused = false) {
    RunnerOptions ro;
    ro.realtime = true;
    ro.start_paused = paused;
    runner = std::make_unique<Runner>(load_scenario("orbit"), ro);
    bridge = std::make_unique<SimBridge>(*runner, o);
    runner->start();
  }
  ~FlyingSim() {
    runner->stop();
    bridge->finish();
  }
  std::unique_ptr<Runner> runner;
  std::unique_ptr<SimBridge> bridge;
};

TEST(DdsLateJoiner, ALiveClientStartsWithTheCurrentStateAHistoryClientWithTheLastSecond) {
  DdsOptions o;
  o.domain = test::unique_domain(8);
  o.vehicle_id = test::unique_vehicle("late");
  FlyingSim sim(o);
  ASSERT_TRUE(test::wait_until([&] { return sim.runner->steps() >= 1200; }, milliseconds(30000)));
  for (const bool history : {false, true}) {
    DdsOptions c = o;
    c.state_history = history;
    const std::int64_t joined_ns = realtime_ns();
    const std::uint64_t joined_seq = sim.runner->steps();
    RemoteVehicle client(c);
    ASSERT_TRUE(test::wait_until([&] { return client.first().has_value(); }, milliseconds(20000)));
    const Sample first = *client.first();
    const std::uint64_t seq_now = sim.runner->steps();
    const std::int64_t now_ns = realtime_ns();
    if (history) {
      // The oldest of the writer's 1000 when the reader matched: about a second older than the
      // stream when it arrives, however long matching took (over a second under ThreadSanitizer
      // on a loaded machine: measured against the join, the window had moved past it, CI of this
      // stop). A live client's first sample is milliseconds old.
      EXPECT_LT(first.seq + 500, seq_now) << "history starts with the last second (joined at " << joined_seq << ")";
      EXPECT_LT(first.stamp_ns, now_ns - 500'000'000);
      ASSERT_TRUE(test::wait_until([&] { return client.received() >= 1000; }, milliseconds(20000)));
    } else {
      // A sample of the live stream: produced after the client was created.
      EXPECT_GE(first.seq, joined_seq) << "a live client got history";
      EXPECT_GE(first.stamp_ns, joined_ns);
    }
  }
}

TEST(DdsLateJoiner, APausedSimSendsItsStateToAReaderThatJoins) {
  DdsOptions o;
  o.domain = test::unique_domain(9);
  o.vehicle_id = test::unique_vehicle("paused");
  FlyingSim sim(o, /*paused=*/true);
  std::this_thread::sleep_for(milliseconds(300));  // (nothing to wait for: a paused sim publishes nothing new)
  RemoteVehicle client(o);  // live: no history
  ASSERT_TRUE(client.wait_for_state(milliseconds(20000))) << "a paused sim's state never reached a live reader";
  const Sample s = *client.latest();
  EXPECT_TRUE(s.paused);
  EXPECT_EQ(s.kind, SampleKind::Update) << "sent again, as the same state as the sample before";
  EXPECT_EQ(s.seq, 0u);
}

TEST(DdsLateJoiner, AFollowerHearsOnlyItsVehicleAWatcherHearsTheFleet) {
  DdsOptions a, b;
  a.domain = b.domain = test::unique_domain(11);
  // Routing is under test, not throughput: at 1000 samples/s from each of three sims the
  // watcher's receive thread fell behind under ThreadSanitizer, and one sim's endpoint
  // announcement waited behind the data for over 20 s (CI, stop 22). 100/s each.
  a.publish_every = b.publish_every = 10;
  a.vehicle_id = test::unique_vehicle("part-a");
  b.vehicle_id = test::unique_vehicle("part-b*");  // a partition name is a pattern: '*' must be literal
  DdsOptions near_a = a;
  near_a.vehicle_id = test::unique_vehicle("part-ab");  // would match "part-a*" were '*' a wildcard
  FlyingSim sa(a), sb(b), sab(near_a);
  DdsOptions watch = b;
  watch.watch_fleet = true;
  RemoteVehicle follower(b), watcher(watch);
  // Another test process may share the domain (unique_domain is a hash of the pid): the watcher
  // must hear our three vehicles, and may hear others.
  const auto ours_heard = [&] {
    int n = 0;
    for (const FleetMember& m : watcher.fleet())
      n += m.vehicle_id == a.vehicle_id || m.vehicle_id == b.vehicle_id || m.vehicle_id == near_a.vehicle_id;
    return n;
  };
  const auto heard_ids = [&] {
    std::string ids;
    for (const FleetMember& m : watcher.fleet()) ids += " " + m.vehicle_id;
    return ids;
  };
  ASSERT_TRUE(test::wait_until([&] { return follower.received() > 20 && ours_heard() == 3; }, milliseconds(30000)))
      << "follower " << follower.received() << ", watcher hears " << ours_heard() << " of ours, "
      << watcher.fleet().size() << " in all:" << heard_ids();
  const std::vector<FleetMember> heard = follower.fleet();
  ASSERT_EQ(heard.size(), 1u) << "a follower of one vehicle was sent another's samples";
  EXPECT_EQ(heard[0].vehicle_id, b.vehicle_id);
  EXPECT_EQ(vehicle_partition("a*b c"), "sightline.vehicle.a%2Ab%20c");
}

}  // namespace
}  // namespace sightline::net
