// The fleet against the scalar path: every vehicle of a random fleet, tiled or not, ends where
// summarize_scenario's Simulation ends, with the same figures, bit for bit over 10 s. Each tiled
// law is one source for both paths (core/laws/*.hpp); the plant's derivative, the rotors and the
// estimate are written in the lane loops of core/batch/fleet.cpp in Eigen's order of operations.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <utility>
#include <random>
#include <vector>

#include "tests/core/test_support.hpp"
#include "core/batch/fleet.hpp"
#include "core/run/simulation.hpp"
#include "core/laws/vnhc_station.hpp"

namespace sightline {
namespace {

double relative(double a, double b) {
  if (a == b) return 0;  // also equal infinities
  return std::abs(a - b) / std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

double state_distance(const State& a, const State& b) {
  double d = 0;
  const auto vec = [&](const auto& x, const auto& y) {
    for (int i = 0; i < int(x.size()); ++i) d = std::max(d, relative(x(i), y(i)));
  };
  vec(a.p, b.p), vec(a.v, b.v), vec(a.q.coeffs(), b.q.coeffs()), vec(a.omega, b.omega);
  return d;
}

// A vehicle with random gains, placement, wind, gusts and (sometimes) a wrong mass in its law,
// the Crazyflie's rotors (with or without motor lag, with a lower top speed so some saturate), or
// an estimate: noise on every channel with its own seed, a gyro bias, a delay of a few steps.
// Kicks up to 3 m/s and yaw offsets to 60 degrees make some of them leave the regular set.
Scenario random_vehicle(LawKind law, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scenario s = builtin_scenario("orbit");
  choose_law(s, law);
  if (u(rng) < 0.4) {
    apply_vehicle_preset(s, "crazyflie");
    s.actuators.time_constant = u(rng) < 0.5 ? 0.0 : 0.01 + 0.07 * u(rng);
    s.actuators.speed_max = 2000 + 1000 * u(rng);
    // vnhc-station saturates the Crazyflie's rotors in most of these runs (its yaw and roll
    // torques), where a change of 1 ulp moves the end by up to 100 %: only bit-for-bit equality
    // can be asked there, and it is.
  }
  OrbitPlacement o;
  o.radius = 0.5 + u(rng);
  o.angle_deg = 60 * u(rng);
  o.vertical_speed = 3 * u(rng) * u(rng);
  o.yaw_offset_deg = 120 * (u(rng) - 0.5) * u(rng);
  o.altitude_offset = 0.4 * (u(rng) - 0.5);
  if (law == LawKind::LeeSe3 && u(rng) < 0.3) {  // lee-se3 recovers from the kicks above: harder ones
    o.vertical_speed = 4 + 8 * u(rng);
    o.yaw_offset_deg = 120 + 60 * u(rng);
  }
  s.initial = o;
  s.gains.k_z = 8 * u(rng);
  s.gains.k_yaw = 8 * u(rng);
  s.gains.k_pitch = 8 * u(rng);
  s.gains.k_roll = 1 + 8 * u(rng);
  s.gains.lambda_roll = 1 + 8 * u(rng);
  s.gains.lambda_z = 0.2 + 4 * u(rng);
  s.gains.lambda_yaw = 0.2 + 4 * u(rng);
  s.gains.lambda_pitch = 0.2 + 4 * u(rng);
  s.gains.k_position = 1 + 7 * u(rng);
  s.gains.k_velocity = 2 + 6 * u(rng);
  s.gains.k_attitude = 16 + 84 * u(rng);
  s.gains.k_rate = 8 + 12 * u(rng);
  if (law == LawKind::VnhcStation) {  // about its own tuning: its radius loop and observer are tuned together
    const Gains tuned = station_gains();
    const auto near = [&](double v) { return v * (0.8 + 0.45 * u(rng)); };
    s.gains.k_z = near(tuned.k_z), s.gains.k_yaw = near(tuned.k_yaw), s.gains.k_pitch = near(tuned.k_pitch);
    s.gains.k_roll = near(tuned.k_roll), s.gains.lambda_z = near(tuned.lambda_z);
    s.gains.lambda_yaw = near(tuned.lambda_yaw), s.gains.lambda_pitch = near(tuned.lambda_pitch);
    s.gains.lambda_roll = near(tuned.lambda_roll), s.gains.radius_bandwidth = near(tuned.radius_bandwidth);
  }
  // Up to 2 % of the paper's vehicle's weight; the Crazyflie's in proportion to its mass.
  const double scale = s.vehicle.mass / builtin_scenario("orbit").vehicle.mass;
  s.disturbance.wind = scale * Vec3(0.4 * (u(rng) - 0.5), 0.4 * (u(rng) - 0.5), 0.2 * (u(rng) - 0.5));
  if (u(rng) < 0.3) s.disturbance.gust_amplitude = scale * Vec3(0.2 * u(rng), 0, 0.1 * u(rng));
  if (u(rng) < 0.3) s.law_model.mass = s.vehicle.mass * (0.9 + 0.2 * u(rng));
  if (u(rng) < 0.4) {
    const double k = u(rng);
    s.estimate = EstimateModel{.seed = rng(), .position_noise = 1e-3 * k, .velocity_noise = 1e-3 * k,
                               .attitude_noise = 1e-3 * k, .rate_noise = 1e-3 * k,
                               .gyro_bias = Vec3(1e-3, -2e-3, 5e-4) * u(rng)};
    if (u(rng) < 0.5) s.estimate = EstimateModel{};
    if (u(rng) < 0.6) s.estimate.delay = double(1 + int(8 * u(rng))) * s.sim.dt;
  }
  s.sim.duration = 10.0;
  validate(s);
  return s;
}

constexpr std::array kTiledLaws{LawKind::Vnhc, LawKind::VnhcLevel, LawKind::VnhcAttract, LawKind::LeeSe3,
                                 LawKind::VnhcStation};

FleetOptions two_threads() {
  FleetOptions o;
  o.threads = 2;
  return o;
}

struct Tally {
  int tiled = 0, exited = 0, stayed = 0;
  int rotors = 0, lagging = 0, saturated = 0;  // vehicles on rotors, with motor lag, that saturated
  int noisy = 0, delayed = 0;                  // vehicles whose law sees noise, a delayed state
  double worst = 0;         // the largest relative state difference seen
};

// Under the sanitizers the tiles are neither cloned for AVX2 nor fast (the full fleet takes
// 400 s under ASan, beside the GUI tests): there a fifth of it checks memory and the same
// arithmetic; the Release build flies all of it.
constexpr int kPerLaw = test::kUnderSanitizer ? 14 : 70;

// The summary figures compared (the settle time is a sample's time: compared apart).
std::vector<std::pair<double, double>> figures(const RunSummary& g, const RunSummary& w) {
  return {{g.duration, w.duration},       {g.max_e_pt, w.max_e_pt},     {g.rms_e_pt, w.rms_e_pt},
          {g.max_e_z, w.max_e_z},         {g.rms_e_z, w.rms_e_z},       {g.min_abs_s3, w.min_abs_s3},
          {g.min_radius, w.min_radius},   {g.max_radius, w.max_radius}, {g.peak_thrust, w.peak_thrust},
          {g.peak_torque, w.peak_torque}, {g.saturated_time, w.saturated_time}};
}
Tally expect_fleet_matches_scalar(const std::vector<Scenario>& runs) {
  const std::vector<FleetResult> fleet = fly_fleet(runs, two_threads());
  Tally tally;
  EXPECT_EQ(fleet.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    State end;
    std::uint64_t steps = 0;
    const RunSummary want = summarize_scenario(runs[i], RunOptions{}, &end, &steps);
    const FleetResult& got = fleet[i];
    const RunSummary& g = got.summary;
    SCOPED_TRACE(testing::Message() << "vehicle " << i << " (" << law_name(runs[i].sim.law) << ")");
    EXPECT_EQ(got.tiled, fleet_scalar_reason(runs[i]).empty());
    EXPECT_EQ(got.steps, steps);
    EXPECT_EQ(g.stayed_regular, want.stayed_regular);
    EXPECT_EQ(g.exit_flags, want.exit_flags);
    const double distance = state_distance(got.final_state, end);
    tally.worst = std::max(tally.worst, distance);
    EXPECT_EQ(distance, 0.0) << "a tile rounds as the scalar path does";
    EXPECT_EQ(g.left_because, want.left_because);
    for (const auto& [a, b] : figures(g, want)) EXPECT_EQ(a, b);
    EXPECT_EQ(g.settle_time, want.settle_time);  // equal, or both never (infinite)
    tally.tiled += got.tiled;
    tally.rotors += runs[i].actuators.model == ActuatorModel::Rotors;
    tally.lagging += runs[i].actuators.model == ActuatorModel::Rotors && runs[i].actuators.time_constant > 0;
    tally.saturated += want.saturated_time > 0;
    tally.noisy += runs[i].estimate.noisy();
    tally.delayed += runs[i].estimate.delay > 0;
    (g.stayed_regular ? tally.stayed : tally.exited) += 1;
  }
  return tally;
}

TEST(Fleet, TiledLawsMatchTheScalarPathIncludingVehiclesThatExit) {
  std::mt19937_64 rng(20261221);
  std::vector<Scenario> runs;
  // 70 of each: a full tile, and one of 6 (the rest of its lanes padding).
  for (LawKind law : kTiledLaws)
    for (int i = 0; i < kPerLaw; ++i) runs.push_back(random_vehicle(law, rng));
  const Tally t = expect_fleet_matches_scalar(runs);
  EXPECT_EQ(t.tiled, kPerLaw * int(kTiledLaws.size()));
  // The counts below are of the full fleet, scaled to the one flown.
  const auto at_least = [](int full) { return full * kPerLaw / 70; };
  for (LawKind law : kTiledLaws) {
    std::vector<Scenario> one;
    for (const Scenario& s : runs)
      if (s.sim.law == law) one.push_back(s);
    int exited = 0;
    for (const FleetResult& r : fly_fleet(one)) exited += !r.summary.stayed_regular;
    EXPECT_GE(exited, kPerLaw == 70 ? 3 : 1) << law_name(law) << ": too few exits to test freezing";
    std::printf("%s: %d of %zu exited\n", std::string(law_name(law)).c_str(), exited, one.size());
  }
  // The test means something only if both kinds of vehicle are in it.
  EXPECT_GE(t.exited, at_least(25));
  EXPECT_GE(t.stayed, at_least(25));
  // Rotors with and without lag, some saturating, are in it too.
  EXPECT_GE(t.rotors - t.lagging, at_least(30));
  EXPECT_GE(t.lagging, at_least(30));
  EXPECT_GE(t.saturated, at_least(10));
  EXPECT_GE(t.noisy, at_least(30));
  EXPECT_GE(t.delayed, at_least(30));
  std::printf("fleet vs scalar: %d exited, %d stayed, %d on rotors (%d lagging, %d saturated), %d noisy, %d delayed, "
              "largest relative difference %.3g\n",
              t.exited, t.stayed, t.rotors, t.lagging, t.saturated, t.noisy, t.delayed, t.worst);
}

TEST(Fleet, EveryOtherLawFliesTheScalarPathAndSaysWhy) {
  std::mt19937_64 rng(7);
  std::vector<Scenario> runs;
  for (LawKind law : kAllLaws) {
    if (tiled_law(law)) continue;
    for (int i = 0; i < 3; ++i) {
      Scenario s = random_vehicle(law, rng);
      s.sim.duration = 2.0;
      runs.push_back(s);
    }
  }
  // A tiled law that needs the scalar path for a long delay or a held input.
  Scenario noisy = builtin_scenario("orbit");
  noisy.estimate = kRobustnessNoise;
  noisy.estimate.delay = double(kFleetMaxDelaySteps + 1) * noisy.sim.dt;
  Scenario held = builtin_scenario("orbit");
  held.sim.control_period = 0.01;
  for (Scenario* s : {&noisy, &held}) {
    s->sim.duration = 2.0;
    validate(*s);
    runs.push_back(*s);
  }
  EXPECT_NE(fleet_scalar_reason(runs[0]).find("no closed form"), std::string::npos) << fleet_scalar_reason(runs[0]);
  EXPECT_NE(fleet_scalar_reason(noisy).find("delay"), std::string::npos) << fleet_scalar_reason(noisy);
  EXPECT_NE(fleet_scalar_reason(held).find("control_period"), std::string::npos);
  EXPECT_EQ(expect_fleet_matches_scalar(runs).tiled, 0);
}

TEST(Fleet, MixedSettingsAreGroupedIntoTilesThatShareThem) {
  // Two dt and two durations in one fleet: each vehicle flies its own, tiled with its like.
  std::mt19937_64 rng(3);
  std::vector<Scenario> runs;
  for (int i = 0; i < 20; ++i) {
    Scenario s = random_vehicle(i % 2 ? LawKind::Vnhc : LawKind::VnhcLevel, rng);
    s.sim.dt = i % 3 ? 1e-3 : 2e-3;
    s.sim.duration = i % 4 ? 3.0 : 1.5;
    validate(s);
    runs.push_back(s);
  }
  EXPECT_EQ(expect_fleet_matches_scalar(runs).tiled, 20);
}

TEST(Fleet, AVehicleThatExitsAtOnceIsFrozenThereAndNeverWritesNaN) {
  Scenario s = builtin_scenario("orbit");
  s.sim.duration = 1.0;
  Scenario bad = s;
  bad.limits.min_abs_s3 = 1.1;  // |s3| <= 1 everywhere: outside the regular set at t = 0
  std::vector<Scenario> runs{s, bad};
  // Same tile only if the limits are the same: give both the strict limits, and a kick to one.
  runs[0].limits = bad.limits;
  const std::vector<FleetResult> r = fly_fleet(runs);
  for (const FleetResult& x : r) {
    EXPECT_EQ(x.steps, 0u);
    EXPECT_FALSE(x.summary.stayed_regular);
    EXPECT_EQ(x.summary.exit_flags, std::uint32_t(kS3Low));
    EXPECT_EQ(x.summary.duration, 0.0);
    EXPECT_TRUE(std::isfinite(x.summary.max_e_pt));
    EXPECT_TRUE(x.final_state.p.allFinite());
    EXPECT_NE(x.summary.left_because.find("e3'b3"), std::string::npos) << x.summary.left_because;
  }
}

TEST(Fleet, CancelStopsEveryVehicleWithPartialFigures) {
  std::vector<Scenario> runs(3, builtin_scenario("orbit"));
  for (Scenario& s : runs) s.sim.duration = 100.0;
  std::atomic<bool> cancel{true};  // set before it starts: each stops at its first check
  FleetOptions o;
  o.cancel = &cancel;
  const std::vector<FleetResult> r = fly_fleet(runs, o);
  for (const FleetResult& x : r) {
    EXPECT_TRUE(x.summary.cancelled);
    EXPECT_EQ(x.steps, 1024u);
  }
}

}  // namespace
}  // namespace sightline
