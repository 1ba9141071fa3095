// --connect: RemoteLink against an in-process sim published over DDS (SimBridge + Runner), on a
// domain of its own. Samples arrive through the link; the ControlSeam's gain edits travel as
// commands; a refused one comes back with its reason and the widget snaps back. Waits are
// bounded by iteration counts.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <memory>
#include <thread>

#include "app/gui/controls.hpp"
#include "app/gui/remote_link.hpp"
#include "dds/sim_bridge.hpp"

using namespace sightline;
using namespace sightline::gui;

namespace {
// A domain of this process's own, so concurrent test runs never cross-talk ([10, 230)).
int test_domain(int offset) { return 10 + int((unsigned(getpid()) * 7u + 101u + unsigned(offset)) % 220u); }

template <class Pred>
bool wait_for(Pred pred, int max_iterations = 3000) {  // up to ~30 s on a loaded machine
  for (int i = 0; i < max_iterations; ++i) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}
}  // namespace

TEST(RemoteLink, ShowsARemoteSimAndSendsValidatedGainCommands) {
  const Scenario s = load_scenario("orbit");
  RunnerOptions ro;
  ro.realtime = true;
  Runner runner(s, ro);
  net::DdsOptions sim_side;
  sim_side.domain = test_domain(0);
  sim_side.vehicle_id = "gui-remote-" + std::to_string(getpid());
  sim_side.allow_remote_commands = true;
  net::SimBridge bridge(runner, sim_side);
  runner.start();

  net::DdsOptions gui_side;
  gui_side.domain = sim_side.domain;
  gui_side.vehicle_id = sim_side.vehicle_id;
  RemoteLink link(gui_side);
  ControlSeam seam({s.gains, s.task, s.sim.law, 1.0, false});
  std::vector<Sample> fresh;
  std::optional<Sample> latest;
  ASSERT_TRUE(wait_for([&] {
    latest = link.poll(fresh);
    return fresh.size() > 10;
  })) << "no samples over DDS";
  EXPECT_TRUE(link.status().connected);
  seam.observe(*latest);

  seam.edited.gains.k_z = 4.0;
  seam.sync(link);
  ASSERT_TRUE(wait_for([&] {
    seam.sync(link);  // processes acknowledgements as they arrive
    latest = link.poll(fresh);
    return latest->gains.k_z == 4.0;
  })) << "the gain command did not reach the remote sim";
  EXPECT_FALSE(seam.notice().has_value());

  seam.edited.gains.k_z = -1.0;
  seam.sync(link);
  ASSERT_TRUE(wait_for([&] {
    seam.sync(link);
    return seam.notice().has_value();
  })) << "no acknowledgement for the refused command";
  EXPECT_TRUE(seam.notice()->error);
  EXPECT_EQ(seam.edited.gains.k_z, 4.0);
  latest = link.poll(fresh);
  EXPECT_EQ(latest->gains.k_z, 4.0);

  // Pause: the remote sim's own state says paused (not what the GUI sent).
  seam.edited.paused = true;
  seam.sync(link);
  ASSERT_TRUE(wait_for([&] {
    seam.sync(link);
    latest = link.poll(fresh);
    if (latest) seam.observe(*latest);
    return latest->paused;
  })) << "the remote never reported paused";
  EXPECT_TRUE(seam.applied().paused);
  runner.stop();
}

// Bug: a refused Pause left the status line "PAUSED" forever. The sample is the truth now.
TEST(RemoteLink, ARefusedPauseLeavesTheRemoteRunningAndTheGuiSaysSo) {
  RunnerOptions ro;
  ro.realtime = true;
  Runner runner(load_scenario("orbit"), ro);
  net::DdsOptions sim_side;
  sim_side.domain = test_domain(1);
  sim_side.vehicle_id = "gui-refuse-" + std::to_string(getpid());
  sim_side.allow_remote_commands = false;  // every command is refused
  net::SimBridge bridge(runner, sim_side);
  runner.start();
  RemoteLink link(sim_side);
  ControlSeam seam;
  std::vector<Sample> fresh;
  std::optional<Sample> latest;
  ASSERT_TRUE(wait_for([&] { return (latest = link.poll(fresh)).has_value(); }));
  seam.observe(*latest);
  seam.edited.paused = true;
  seam.sync(link);
  ASSERT_TRUE(wait_for([&] {
    seam.sync(link);
    return seam.notice().has_value();
  }));
  EXPECT_NE(seam.notice()->text.find("--allow-remote-commands"), std::string::npos) << seam.notice()->text;
  const std::uint64_t seq = link.poll(fresh)->seq;
  ASSERT_TRUE(wait_for([&] {
    latest = link.poll(fresh);
    seam.observe(*latest);
    return latest->seq > seq + 50;
  }));
  EXPECT_FALSE(latest->paused);
  EXPECT_FALSE(seam.edited.paused) << "the widget shows the remote's truth";
  runner.stop();
}

// A fleet: three sims on one domain, each with its own k_z. The link lists all three, follows
// the one picked (its samples only from then on), and a gain edit reaches only that one.
TEST(RemoteLink, ListsTheFleetFollowsThePickedVehicleAndCommandsOnlyIt) {
  const int domain = test_domain(2);
  const std::string base = "fleet-" + std::to_string(getpid()) + "-";
  struct Sim {
    std::unique_ptr<Runner> runner;
    std::unique_ptr<net::SimBridge> bridge;
  };
  std::vector<Sim> sims;
  for (int i = 0; i < 3; ++i) {
    Scenario s = load_scenario("orbit");
    choose_law(s, LawKind::VnhcLevel);
    s.gains.k_z = 1.0 + i;  // a: 1, b: 2, c: 3
    RunnerOptions ro;
    ro.realtime = true;
    net::DdsOptions o;
    o.domain = domain;
    o.vehicle_id = base + char('a' + i);
    o.allow_remote_commands = true;
    Sim sim;
    sim.runner = std::make_unique<Runner>(s, ro);
    sim.bridge = std::make_unique<net::SimBridge>(*sim.runner, o);
    sim.runner->start();
    sims.push_back(std::move(sim));
  }
  net::DdsOptions gui_side;
  gui_side.domain = domain;
  gui_side.vehicle_id = base + "a";
  RemoteLink link(gui_side);
  std::vector<Sample> fresh;
  ASSERT_TRUE(wait_for([&] {
    link.poll(fresh);
    return link.fleet().size() == 3;
  })) << "the link did not hear all three vehicles";
  const std::vector<FleetEntry> fleet = link.fleet();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(fleet[i].vehicle_id, base + char('a' + i)) << "sorted by id";
    EXPECT_EQ(fleet[i].latest.gains.k_z, 1.0 + i);
  }

  link.follow(base + "b");
  EXPECT_EQ(link.followed(), base + "b");
  fresh.clear();
  ASSERT_TRUE(wait_for([&] {
    link.poll(fresh);
    return fresh.size() > 50;
  }));
  for (const Sample& s : fresh) ASSERT_EQ(s.gains.k_z, 2.0) << "a sample of another vehicle after follow()";

  ControlSeam seam;
  seam.observe(fresh.back());
  seam.edited.gains.k_z = 6.5;
  seam.sync(link);
  ASSERT_TRUE(wait_for([&] {
    seam.sync(link);
    fresh.clear();
    const std::optional<Sample> latest = link.poll(fresh);
    return latest && latest->gains.k_z == 6.5;
  })) << "the edit did not reach the followed vehicle";
  EXPECT_FALSE(seam.notice().has_value());
  // The others keep their own k_z (their newest samples, after b's change was seen).
  wait_for([&] { return false; }, 20);  // 0.2 s of further samples
  for (const FleetEntry& f : link.fleet()) {
    if (f.vehicle_id == base + "a") {
      EXPECT_EQ(f.latest.gains.k_z, 1.0);
    }
    if (f.vehicle_id == base + "b") {
      EXPECT_EQ(f.latest.gains.k_z, 6.5);
    }
    if (f.vehicle_id == base + "c") {
      EXPECT_EQ(f.latest.gains.k_z, 3.0);
    }
  }
  // The other vehicles' trails are built from their samples, not one point per frame: a at 1 kHz
  // hands out about 10 points per 10 ms call, contiguous in seq (each fleet() call drains them).
  // Counted per call, not per wall time: under ASan beside the fleet test the sims run slower.
  link.fleet();
  std::vector<TrailPoint> points;
  int calls = 0;
  ASSERT_TRUE(wait_for([&] {
    ++calls;
    for (FleetEntry& f : link.fleet())
      if (f.vehicle_id == base + "a") points.insert(points.end(), f.recent.begin(), f.recent.end());
    return points.size() > 150;
  })) << points.size() << " points in " << calls << " calls";
  EXPECT_GE(points.size(), 2u * unsigned(calls)) << "one point per call, not per sample";
  SeqGaps gaps;
  for (const TrailPoint& p : points) gaps(p.kind, p.seq);
  EXPECT_EQ(gaps.missed(), 0u);
  for (Sim& s : sims) s.runner->stop();
}
