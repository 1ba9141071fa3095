// --connect: RemoteLink against an in-process sim published over DDS (SimBridge + Runner), on a
// domain of its own. Samples arrive through the link; the ControlSeam's gain edits travel as
// commands; a refused one comes back with its reason and the widget snaps back. Waits are
// bounded by iteration counts.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app/gui/controls.hpp"
#include "app/gui/remote_link.hpp"
#include "dds/sim_bridge.hpp"

using namespace sightline;
using namespace sightline::gui;

namespace {
constexpr int kDomain = 73;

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
  sim_side.domain = kDomain;
  sim_side.allow_remote_commands = true;
  net::SimBridge bridge(runner.samples(), &runner, sim_side);
  runner.start();

  net::DdsOptions gui_side;
  gui_side.domain = kDomain;
  RemoteLink link(gui_side);
  ControlSeam seam({s.gains, s.task, s.sim.law, 1.0, false});
  std::vector<Sample> fresh;
  std::optional<Sample> latest;
  ASSERT_TRUE(wait_for([&] {
    latest = link.poll(fresh);
    return fresh.size() > 10;
  })) << "no samples over DDS";
  EXPECT_TRUE(link.status().connected);
  seam.observe(*latest, link.status());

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
  runner.stop();
}
