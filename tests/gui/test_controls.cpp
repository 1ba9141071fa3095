// The UI-to-command seam: widgets edit a shadow copy; only changes become Commands; the link
// validates them; a refused value snaps back and its reason is shown. No GL needed.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app/gui/app.hpp"
#include "app/gui/controls.hpp"
#include "core/run/simulation.hpp"
#include "app/gui/history.hpp"
#include "app/gui/local_link.hpp"
#include "app/gui/ui_context.hpp"

#include <imgui.h>

using namespace sightline;
using namespace sightline::gui;

TEST(CommandsForEdits, NothingChangedSendsNothing) {
  LiveSettings a;
  EXPECT_TRUE(commands_for_edits(a, a).empty());
}

TEST(CommandsForEdits, EachChangedGroupBecomesOneCommandInOrder) {
  LiveSettings a, b;
  b.gains.k_z = 5;
  b.gains.k_pitch = 2;
  b.task.altitude = 0.7;
  b.speed = 2;
  b.paused = true;
  const auto cmds = commands_for_edits(a, b);
  ASSERT_EQ(cmds.size(), 4u);
  const auto* g = std::get_if<SetGains>(&cmds[0]);
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->gains.k_z, 5);
  EXPECT_EQ(g->gains.k_yaw, 0);
  EXPECT_EQ(g->gains.k_pitch, 2);
  ASSERT_NE(std::get_if<SetTask>(&cmds[1]), nullptr);
  EXPECT_EQ(std::get<SetTask>(cmds[1]).task.altitude, 0.7);
  ASSERT_NE(std::get_if<SetSpeed>(&cmds[2]), nullptr);
  EXPECT_NE(std::get_if<Pause>(&cmds[3]), nullptr);
  b.paused = false;
  a.paused = true;
  EXPECT_NE(std::get_if<Resume>(&commands_for_edits(a, b).back()), nullptr);
}

// Bug: the sliders ended at k = 50 and speed 0.05-20 while validation takes k dt <= 0.5 and
// speed 0.01-1000: whole accepted ranges were out of reach. Now each end is accepted, and
// just past it is refused.
TEST(SliderRanges, EndsAreTheLimitsValidationAccepts) {
  int checked = 0;
  for (double step : {1e-4, 1e-3, 0.004, 0.05})
    for (const GainSpec& spec : kGainSpecs)
      for (LawKind law : kAllLaws) {
        if (!law_uses(law, spec)) continue;
        const SliderRange k = gain_slider_range(spec, step);
        const auto with = [&](double v) {
          Gains g;
          for (const GainSpec& other : kGainSpecs) g.*other.field = 0.0;
          g.*spec.field = v;
          return SetGains{g};
        };
        SimSettings sim;
        sim.dt = step;
        sim.law = law;
        EXPECT_FALSE(command_problem(with(k.max), sim)) << spec.key << " " << step;
        EXPECT_FALSE(command_problem(with(k.min), sim)) << spec.key << " " << step;
        EXPECT_TRUE(command_problem(with(k.max * (1 + 1e-9)), sim)) << spec.key << " " << step;
        EXPECT_TRUE(command_problem(with(-1e-12), sim)) << spec.key << " " << step;
        ++checked;
      }
  EXPECT_EQ(checked, 4 * 39);  // 4 steps x 39 (gain, law) pairs in use
  const SliderRange sp = speed_slider_range();
  const SimSettings sim;
  EXPECT_FALSE(command_problem(SetSpeed{sp.min}, sim));
  EXPECT_FALSE(command_problem(SetSpeed{sp.max}, sim));
  EXPECT_TRUE(command_problem(SetSpeed{sp.min * (1 - 1e-9)}, sim));
  EXPECT_TRUE(command_problem(SetSpeed{sp.max * (1 + 1e-9)}, sim));
}

TEST(MakeKick, VerticalSpeedAndNudgeAboutTheChosenAxis) {
  const Kick k = make_kick(0.3, 90.0, 1);
  EXPECT_EQ(k.delta_v, Vec3(0, 0, 0.3));
  EXPECT_NEAR(k.delta_angle.y(), 1.5707963267948966, 1e-15);
  EXPECT_EQ(k.delta_angle.x(), 0);
  EXPECT_EQ(k.delta_angle.z(), 0);
}

// The GUI's first minute: the kick panel's default kick, under the law the GUI opens on, is
// one the law recovers from: e_pt and e_z back below 1e-6 within about 6 s, and staying there.
// The paper's law, given the same kick, leaves the regular set.
TEST(MakeKick, TheDefaultKickIsRecoverableByTheDefaultLaw) {
  const PanelState panel;
  const Kick kick = make_kick(panel.kick_vz, panel.kick_deg, panel.kick_axis);
  EXPECT_GT(kick.delta_v.norm(), 0.1);  // a kick worth watching
  const auto fly = [&](LawKind law, double* settled_after) {
    Scenario s = builtin_scenario("orbit");
    choose_law(s, law);
    Simulation sim(s);
    for (int i = 0; i < 2000; ++i)
      if (!sim.step()) return false;
    sim.apply_kick(kick);
    const double t_kick = sim.time();
    double last_unsettled = t_kick;
    while (sim.time() < t_kick + 30.0) {
      if (!sim.step()) return false;
      if (!(sim.sample().m.e_pt < 1e-6 && sim.sample().m.e_z < 1e-6)) last_unsettled = sim.time();
    }
    *settled_after = last_unsettled - t_kick;
    return true;
  };
  double settled = 0;
  ASSERT_TRUE(fly(kGuiDefaultLaw, &settled));
  EXPECT_GT(settled, 1.0);
  EXPECT_LT(settled, 6.5);
  EXPECT_FALSE(fly(LawKind::Vnhc, &settled));
}

namespace {
LiveSettings settings_of(const Scenario& s) { return {s.gains, s.task, s.sim.law, 1.0, false, {}}; }

// One GUI frame as GuiApp runs it: advance, poll, adopt the sim's settings, send the edits.
Sample frame(VehicleLink& link, ControlSeam& seam) {
  link.advance_frame();
  std::vector<Sample> fresh;
  const Sample latest = *link.poll(fresh);
  seam.observe(latest);
  seam.sync(link);
  return latest;
}

const Gains& sim_gains(const SteppedLink& link) { return link.session().simulation().scenario().gains; }

// A remote sim that never applies or answers anything.
struct SilentLink final : VehicleLink {
  std::uint64_t next = 1;
  std::optional<Sample> poll(std::vector<Sample>&) override { return Sample{}; }
  LinkStatus status() const override { return {}; }
  std::uint64_t submit(const CommandBody&) override { return next++; }
  std::vector<CommandAck> take_acks() override { return {}; }
};
}  // namespace

TEST(ControlSeam, AcceptedGainEditReachesTheSimulation) {
  const Scenario s = load_scenario("orbit");
  SteppedLink link(s, 1.0 / 60);
  ControlSeam seam(settings_of(s));
  seam.edited.gains.k_z = 5.0;
  seam.sync(link);
  const Sample next = frame(link, seam);  // applied at the start of the next frame
  EXPECT_EQ(sim_gains(link).k_z, 5.0);
  EXPECT_EQ(next.gains.k_z, 5.0);
  EXPECT_EQ(seam.applied().gains.k_z, 5.0);
  EXPECT_EQ(seam.edited.gains.k_z, 5.0);
  EXPECT_FALSE(seam.notice().has_value());
}

TEST(ControlSeam, RefusedGainSnapsBackWithTheReason) {
  const Scenario s = load_scenario("orbit");
  SteppedLink link(s, 1.0 / 60);
  ControlSeam seam(settings_of(s));
  seam.edited.gains.k_z = 5.0;
  seam.sync(link);
  frame(link, seam);

  seam.edited.gains.k_z = -1.0;  // negative damping: refused by core validation
  seam.sync(link);
  frame(link, seam);
  EXPECT_EQ(sim_gains(link).k_z, 5.0);
  EXPECT_EQ(seam.edited.gains.k_z, 5.0);
  EXPECT_EQ(seam.applied().gains.k_z, 5.0);
  ASSERT_TRUE(seam.notice().has_value());
  EXPECT_TRUE(seam.notice()->error);
  EXPECT_NE(seam.notice()->text.find("refused"), std::string::npos);
  EXPECT_NE(seam.notice()->text.find("k_z"), std::string::npos) << seam.notice()->text;

  // Too stiff for dt: k dt > kMaxGainTimesDt.
  seam.edited.gains.k_yaw = 2.0 * kMaxGainTimesDt / s.sim.dt;
  seam.sync(link);
  frame(link, seam);
  EXPECT_EQ(sim_gains(link).k_yaw, 0.0);
  EXPECT_EQ(seam.edited.gains.k_yaw, 0.0);
  ASSERT_TRUE(seam.notice().has_value());

  // The next accepted edit clears the message.
  seam.edited.gains.k_yaw = 1.0;
  seam.sync(link);
  frame(link, seam);
  frame(link, seam);
  EXPECT_EQ(sim_gains(link).k_yaw, 1.0);
  EXPECT_FALSE(seam.notice().has_value());
}

// The panel's Vehicle section: the airframe combo restarts the run on the Crazyflie, a motor
// lag and a noise edit reach the sim, a rotor limit below the hover thrust is refused with its
// key and snaps back.
TEST(ControlSeam, TheAirframeRotorsAndEstimateEditsReachTheSimulation) {
  const Scenario s = load_scenario("orbit");
  SteppedLink link(s, 1.0 / 60);
  ControlSeam seam(settings_of(s));
  frame(link, seam);
  seam.edited.preset = "crazyflie";
  seam.sync(link);
  Sample latest = frame(link, seam);
  latest = frame(link, seam);
  const Scenario& flown = link.session().simulation().scenario();
  EXPECT_EQ(flown.vehicle.mass, 0.03);
  EXPECT_EQ(latest.vehicle_preset, "crazyflie");
  EXPECT_EQ(seam.applied().preset, "crazyflie");
  EXPECT_EQ(seam.edited.actuators.model, ActuatorModel::Rotors) << "the preset's rotors adopted from its sample";

  seam.edited.actuators.time_constant = 0.03;
  seam.edited.estimate.attitude_noise = 0.002;
  seam.sync(link);
  frame(link, seam);
  latest = frame(link, seam);
  EXPECT_EQ(link.session().simulation().scenario().actuators.time_constant, 0.03);
  EXPECT_EQ(latest.estimate.attitude_noise, 0.002);
  EXPECT_NE(latest.seen.q.coeffs(), latest.x.q.coeffs()) << "the law sees a noisy attitude";

  seam.edited.actuators.speed_max = 1700;  // 4 x 2.3e-8 x 1700^2 < 0.03 x 9.8
  seam.sync(link);
  frame(link, seam);
  frame(link, seam);
  EXPECT_EQ(link.session().simulation().scenario().actuators.speed_max, 2500);
  EXPECT_EQ(seam.edited.actuators.speed_max, 2500) << "the refused edit snaps back";
  ASSERT_TRUE(seam.notice().has_value());
  EXPECT_NE(seam.notice()->text.find("actuators.speed_max"), std::string::npos) << seam.notice()->text;
}

TEST(ControlSeam, RefusedSpeedAndKickCarryReasons) {
  const Scenario s = load_scenario("orbit");
  SteppedLink link(s, 1.0 / 60);
  ControlSeam seam(settings_of(s));
  seam.edited.speed = 1e6;
  seam.sync(link);
  const Sample after = frame(link, seam);
  EXPECT_EQ(after.speed, 1.0);
  EXPECT_EQ(seam.edited.speed, 1.0);
  ASSERT_TRUE(seam.notice().has_value());

  seam.send(link, ApplyKick{make_kick(1e3, 0, 1)});  // far above kMaxKickSpeed
  ASSERT_TRUE(seam.notice().has_value());
  EXPECT_NE(seam.notice()->text.find("refused"), std::string::npos);
}

TEST(ControlSeam, AdoptsChangesMadeOnTheSimSide) {
  Scenario s = load_scenario("orbit");
  SteppedLink link(s, 1.0 / 60);
  ControlSeam seam(settings_of(s));
  frame(link, seam);
  // Someone else (a reset to a scenario with other gains) changes the sim.
  Scenario other = s;
  other.gains.k_z = 3.0;
  link.submit(ResetScenario{other});
  frame(link, seam);
  EXPECT_EQ(seam.edited.gains.k_z, 3.0);
  EXPECT_TRUE(commands_for_edits(seam.applied(), seam.edited).empty());
}

// Samples that predate our last command do not undo the edit (the old heuristic list of sent
// values is gone: last_command_id tells).
TEST(ControlSeam, IgnoresSamplesOlderThanItsLastCommand) {
  Scenario s = load_scenario("orbit");
  SteppedLink link(s, 1.0 / 60);
  ControlSeam seam(settings_of(s));
  std::vector<Sample> fresh;
  const Sample before = *link.poll(fresh);
  seam.edited.gains.k_pitch = 2.0;
  seam.sync(link);
  seam.observe(before);  // an old sample: k_pitch 0
  EXPECT_EQ(seam.edited.gains.k_pitch, 2.0);
  const Sample after = frame(link, seam);
  EXPECT_EQ(after.gains.k_pitch, 2.0);
  EXPECT_EQ(seam.edited.gains.k_pitch, 2.0);
  EXPECT_EQ(seam.pending(), 0u);
}

TEST(ControlSeam, ASimThatNeverAnswersIsBelievedAgainAfterAWhile) {
  SilentLink link;
  ControlSeam seam;
  seam.edited.gains.k_z = 7.0;
  seam.sync(link);
  Sample truth;  // the sim still reports k_z = 0 and never applies or answers
  for (int i = 0; i < ControlSeam::kAwaitWithoutAck; ++i) seam.observe(truth);
  EXPECT_EQ(seam.edited.gains.k_z, 7.0) << "still waiting for our command";
  seam.observe(truth);
  EXPECT_EQ(seam.edited.gains.k_z, 0.0) << "the sim's report wins in the end";
}

TEST(ControlSeam, PendingCommandsStayBoundedWhenNoAckComes) {
  SilentLink link;
  ControlSeam seam;
  for (int i = 0; i < 10000; ++i) seam.send(link, StepOnce{1});
  EXPECT_EQ(seam.pending(), ControlSeam::kMaxPending);
}

TEST(ControlSeam, RunnerLinkValidatesToo) {
  const Scenario s = load_scenario("orbit");
  RunnerLink link(s, 1.0, /*start_paused=*/true);
  ControlSeam seam(settings_of(s));
  seam.edited.gains.k_pitch = -3.0;
  seam.sync(link);
  EXPECT_EQ(seam.edited.gains.k_pitch, 0.0);
  ASSERT_TRUE(seam.notice().has_value());
  seam.edited.gains.k_pitch = 4.0;
  seam.sync(link);
  // The sim thread applies it between steps; wait (bounded) until a sample shows it.
  std::vector<Sample> fresh;
  bool seen = false;
  for (int i = 0; i < 2000 && !seen; ++i) {
    seen = link.poll(fresh)->gains.k_pitch == 4.0;
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(seen);
  for (int i = 0; i < 2000 && seam.notice(); ++i) {
    seam.sync(link);  // the ack arrives after the sim thread applied it
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_FALSE(seam.notice().has_value());
}

TEST(SteppedLink, AdvancesAFixedNumberOfStepsPerFrame) {
  const Scenario s = load_scenario("orbit");
  SteppedLink link(s, 1.0 / 60);
  for (int i = 0; i < 60; ++i) link.advance_frame();
  EXPECT_EQ(link.session().steps(), 1000u);  // 60 frames of 1/60 s at dt = 1 ms
  std::vector<Sample> fresh;
  link.poll(fresh);
  EXPECT_EQ(fresh.size(), 1001u);  // the initial sample and one per step
  link.submit(Pause{});
  link.advance_frame();
  EXPECT_EQ(link.session().steps(), 1000u);
  link.submit(StepOnce{7});
  link.advance_frame();
  EXPECT_EQ(link.session().steps(), 1007u);
  fresh.clear();
  EXPECT_TRUE(link.poll(fresh)->paused);
}

// Bug: a missing font quietly fell back to ImGui's own, changing every layout and golden.
TEST(UiContext, AMissingFontIsAnErrorThatNamesIt) {
  try {
    UiContext ui(nullptr, 13.0f, "/nonexistent/DejaVuSans.ttf");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/DejaVuSans.ttf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fonts-dejavu-core"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ImGui::GetCurrentContext(), nullptr) << "nothing left behind";
}

TEST(History, BoundedAndOrdered) {
  History h(100, 1.0);  // 10 ms resolution
  Sample s;
  for (int i = 0; i < 250; ++i) {
    s.t = 0.01 * i;
    s.m.rho = i;
    h.push(s);
  }
  EXPECT_EQ(h.size(), 100u);
  EXPECT_DOUBLE_EQ(h.time(0), 1.5);
  EXPECT_EQ(h.value(kRho, 99), 249.0f);
  EXPECT_EQ(h.lower_bound(2.0), 50u);
  EXPECT_EQ(h.lower_bound(100.0), 100u);
  EXPECT_EQ(h.lower_bound(-1.0), 0u);
  h.clear();
  EXPECT_EQ(h.size(), 0u);
}

// Bug: the history's capacity was fixed from the initial dt; a reset to a finer dt shrank the
// 60 s window. It now keeps 60 s at any dt by skipping samples finer than 1 ms.
TEST(History, KeepsItsSpanAtAFinerStep) {
  History h(600, 60.0);  // 0.1 s resolution
  Sample s;
  for (int i = 0; i <= 60000; ++i) {  // 60 s at dt = 1 ms
    s.t = 0.001 * i;
    h.push(s);
  }
  EXPECT_EQ(h.size(), 600u);
  EXPECT_NEAR(h.last_time() - h.time(0), 59.9, 1e-9);
}

TEST(History, StoresAbsoluteS3AndTheTwoTorques) {
  History h(4);
  Sample s;
  s.m.s3 = -0.5;
  s.u.tau = Vec3(1, 2, 3);
  s.u.f = 9.8f;
  h.push(s);
  EXPECT_EQ(h.value(kS3, 0), 0.5f);
  EXPECT_EQ(h.value(kTau2, 0), 2.0f);
  EXPECT_EQ(h.value(kTau3, 0), 3.0f);
  EXPECT_FLOAT_EQ(h.value(kThrust, 0), 9.8f);
}

// Picking a law in the panel loads its defaults clamped to the step: the switch is accepted at
// any dt, where keeping the gains (k_rate 16 at dt 0.05 for lee-se3) would be refused.
TEST(LawSwitch, TheNewLawsDefaultsClampedToTheStepAreAccepted) {
  for (double step : {1e-3, 0.05, 0.1})
    for (LawKind law : kAllLaws) {
      const Gains g = gains_for_switch(law, step);
      EXPECT_FALSE(gains_problem(g, step, law)) << law_name(law) << " " << step;
      if (step == 1e-3) {
        EXPECT_EQ(g, default_gains(law)) << law_name(law);  // nothing to clamp
      }
    }
  EXPECT_DOUBLE_EQ(gains_for_switch(LawKind::LeeSe3, 0.05).k_rate, 10.0);  // 0.5 / 0.05
  // In a session at dt 0.05: switching with the old gains is refused, with the new ones accepted.
  Scenario s = builtin_scenario("orbit");
  s.sim.dt = 0.05;
  SteppedLink link(s, 0.05);
  ControlSeam seam(settings_of(s));
  seam.edited.law = LawKind::LeeSe3;  // as the combo would without loading the defaults
  seam.sync(link);
  frame(link, seam);
  frame(link, seam);
  EXPECT_EQ(link.session().simulation().scenario().sim.law, LawKind::Vnhc);
  ASSERT_TRUE(seam.notice().has_value());
  EXPECT_NE(seam.notice()->text.find("gains.k_rate"), std::string::npos) << seam.notice()->text;
  seam.edited.law = LawKind::LeeSe3;
  seam.edited.gains = gains_for_switch(LawKind::LeeSe3, 0.05);
  seam.sync(link);
  frame(link, seam);
  frame(link, seam);
  EXPECT_EQ(link.session().simulation().scenario().sim.law, LawKind::LeeSe3);
  EXPECT_EQ(sim_gains(link).k_rate, 10.0);
}

// A scenario picked in the panel keeps the user's law and gains, and brings its own wind.
TEST(LawSwitch, APickedScenarioKeepsTheTuningAndItsOwnWind) {
  LiveSettings live;
  live.law = LawKind::VnhcLevel;
  live.gains = default_gains(LawKind::VnhcLevel);
  live.gains.k_roll = 2.5;
  live.wind.wind = Vec3(0.9, 0, 0);  // the wind flying now
  Scenario windy = builtin_scenario("orbit");
  windy.disturbance.wind = Vec3(0.3, 0, 0);
  const Scenario s = keep_tuning(windy, live);
  EXPECT_EQ(s.sim.law, LawKind::VnhcLevel);
  EXPECT_EQ(s.gains.k_roll, 2.5);
  EXPECT_EQ(s.disturbance.wind, Vec3(0.3, 0, 0));
  EXPECT_NO_THROW(validate(s));
}
