// The GUI/Runner hand-off under ThreadSanitizer: the GUI thread (this one) reads the snapshot
// and drains the ring through RunnerLink while the Runner steps on its own thread, and sends
// gain commands meanwhile. Bounded by sample counts, not by time.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app/gui/controls.hpp"
#include "app/gui/history.hpp"
#include "app/gui/local_link.hpp"

using namespace sightline;
using namespace sightline::gui;

TEST(GuiRunnerHandoff, ReadsSnapshotAndRingWhileTheSimRuns) {
  Scenario s = load_scenario("orbit");
  s.gains = Gains{1, 1, 1};
  RunnerLink link(s, /*speed=*/20.0);
  ControlSeam seam({s.gains, s.task, s.sim.law, 20.0, false});
  History history(60000);
  std::vector<Sample> fresh;
  std::uint64_t received = 0, last_seq = 0;
  bool ordered = true;
  for (int frame = 0; frame < 20000 && received < 4000; ++frame) {
    fresh.clear();
    const auto latest = link.poll(fresh);
    ASSERT_TRUE(latest.has_value());
    seam.observe(*latest);
    for (const Sample& x : fresh) {
      if (!x.logged()) continue;  // status updates repeat the step they follow
      if (received > 0 && x.seq <= last_seq) ordered = false;
      last_seq = x.seq;
      history.push(x);
      ++received;
    }
    if (frame % 50 == 0) {
      seam.edited.gains.k_z = 1.0 + double(frame % 400) / 100.0;
      seam.sync(link);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  EXPECT_GE(received, 4000u);
  EXPECT_TRUE(ordered);
  EXPECT_EQ(history.size(), std::min<std::size_t>(received, 60000));
  EXPECT_FALSE(seam.notice().has_value());
  EXPECT_EQ(link.poll(fresh)->speed, 20.0);  // the sim's own report of its pacing
}
