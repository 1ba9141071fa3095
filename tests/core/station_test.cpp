// vnhc-station (core/laws/vnhc_station.hpp): the goals of its issue over 600 s at dt = 1 ms, the
// observer's estimate against the true wind, the roll command's exact derivatives, its limits,
// and the law state's life cycle in Simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <string>
#include <tuple>

#include "core/laws/lee_se3.hpp"
#include "core/laws/pointing_task.hpp"
#include "core/laws/vc_solver.hpp"
#include "core/run/simulation.hpp"
#include "core/laws/vnhc_station.hpp"
#include "tests/core/test_support.hpp"

namespace sightline {
namespace {

double horizontal_radius(const Sample& s) { return (s.x.p - s.task.target).head<2>().norm(); }

Scenario station_in(const std::string& name, double wind_scale = 1.0) {
  Scenario s = load_scenario(name);
  choose_law(s, LawKind::VnhcStation);
  s.disturbance.wind *= wind_scale;
  s.disturbance.gust_amplitude *= wind_scale;
  s.sim.dt = 1e-3;
  s.sim.duration = 600;
  return s;
}
std::string wind_yaml() { return std::string(SIGHTLINE_SOURCE_DIR) + "/scenarios/wind.yaml"; }

struct Flight {
  bool completed = false;
  double e_pt = 0, e_z = 0;        // max after 5 s
  double r_min = 1e9, r_max = 0;   // whole run
  double r_dev_late = 0;           // max |r - r0| after 30 s
  double peak_torque = 0;          // max |tau|
  double estimate_error = 0;       // max |w_hat - w(t)| after 5 s
  double max_estimate = 0;         // max |w_hat|, whole run
  std::uint32_t limits_late = 0;   // law limits hit after 5 s
};

Flight fly(const Scenario& sc) {
  Simulation sim(sc);
  const double r0 = horizontal_radius(sim.sample());
  Flight f;
  test::run(sim, [&](const Sample& s) {
    const double r = horizontal_radius(s);
    f.r_min = std::min(f.r_min, r);
    f.r_max = std::max(f.r_max, r);
    f.peak_torque = std::max(f.peak_torque, s.u.tau.norm());
    f.max_estimate = std::max(f.max_estimate, s.wind_estimate.norm());
    if (s.t > 5) {
      f.e_pt = std::max(f.e_pt, s.m.e_pt);
      f.e_z = std::max(f.e_z, s.m.e_z);
      f.estimate_error = std::max(f.estimate_error, (s.wind_estimate - s.disturbance.at(s.t)).norm());
      f.limits_late |= s.law_limits;
    }
    if (s.t > 30) f.r_dev_late = std::max(f.r_dev_late, std::abs(r - r0));
  });
  f.completed = sim.steps() == sim.total_steps();
  return f;
}

// What the orbit alone needs: |tau| on the unperturbed line-of-sight orbit.
double orbit_torque() { return Simulation(station_in("orbit")).sample().u.tau.norm(); }

TEST(VnhcStation, TheOrbitAloneNeedsTheTorqueDesignQuotes) { EXPECT_NEAR(orbit_torque(), 12.78, 0.01); }

TEST(VnhcStation, HoldsPointingAltitudeAndRadiusInTheReadmesWind) {
  const Flight f = fly(station_in(wind_yaml()));
  ASSERT_TRUE(f.completed);
  EXPECT_LE(f.e_pt, 1e-6);
  EXPECT_LE(f.e_z, 1e-6);
  EXPECT_GE(f.r_min, 0.85);
  EXPECT_LE(f.r_max, 0.95);
  EXPECT_LE(f.r_dev_late, 0.01);
  EXPECT_LE(f.peak_torque, 1.5 * orbit_torque());
  EXPECT_LE(f.estimate_error, 1e-5) << "the estimate meets the true wind";
  EXPECT_EQ(f.limits_late, kLawWithinLimits);
}

TEST(VnhcStation, HoldsThemInTwiceThatWind) {
  const Flight f = fly(station_in(wind_yaml(), 2.0));
  ASSERT_TRUE(f.completed);
  EXPECT_LE(f.e_pt, 1e-6);
  EXPECT_LE(f.e_z, 1e-6);
  EXPECT_GE(f.r_min, 0.8);
  EXPECT_LE(f.r_max, 1.0);
  EXPECT_LE(f.peak_torque, 1.5 * orbit_torque());
  EXPECT_LE(f.estimate_error, 2e-5);
  EXPECT_LE(f.r_dev_late, 0.01);
}

TEST(VnhcStation, RecoversFromTheVerticalKick) {
  const Flight f = fly(station_in("vertical-kick"));
  ASSERT_TRUE(f.completed);
  EXPECT_LE(f.e_pt, 1e-8);
  EXPECT_LE(f.e_z, 1e-6);
  EXPECT_GE(f.r_min, 0.85);
  EXPECT_LE(f.r_max, 0.95);
  EXPECT_LE(f.max_estimate, 1e-12) << "no wind, no estimate: the kick is in the initial state";
}

TEST(VnhcStation, KeepsTheCalmOrbitToRoundOff) {
  const Flight f = fly(station_in("orbit"));
  ASSERT_TRUE(f.completed);
  EXPECT_LE(f.e_pt, 1e-10);
  EXPECT_LE(f.e_z, 1e-12);
  EXPECT_LE(0.9 - f.r_min, 1e-6);
  EXPECT_LE(f.r_max - 0.9, 1e-6);
}

TEST(VnhcStation, TheEstimateFindsAConstantForceOnEveryAxis) {
  Scenario sc = station_in("orbit");
  sc.disturbance.wind = Vec3(0.2, -0.15, 0.1);
  sc.sim.duration = 5;
  Simulation sim(sc);
  test::run(sim, [](const Sample&) {});
  ASSERT_EQ(sim.steps(), sim.total_steps());
  EXPECT_LE((sim.sample().wind_estimate - sc.disturbance.wind).norm(), 1e-9);
  EXPECT_LE(sim.sample().m.e_pt, 1e-8);
  EXPECT_LE(sim.sample().m.e_z, 1e-8);
}

// Without the estimate (observer bandwidth 0) the wind reaches the pointing error, as DESIGN.md
// Sec. 2b says any state-only law must let it: e_pt ~ |w|/(m rho k_p).
TEST(VnhcStation, WithoutItsObserverTheWindReachesThePointingError) {
  Scenario sc = station_in(wind_yaml());
  sc.gains.observer_bandwidth = 0;
  sc.sim.duration = 20;
  const Flight f = fly(sc);
  EXPECT_GT(f.e_pt, 1e-4);
  EXPECT_EQ(f.max_estimate, 0.0) << "the estimate stays 0";
  EXPECT_GE(f.estimate_error, 0.3);
}

// The estimated flow of DESIGN.md Sec. 2b, written here from its equations: thrust from the
// altitude row, the estimate as the force, the observer's own equations, xi' = r - r0, the body
// rates held (sigma_c'' does not depend on Omega').
struct EstimatedFlow {
  Vec3 p, v;
  LawState z;
};
EstimatedFlow estimated_rate(const EstimatedFlow& s, const Mat3& R, const LawContext& c) {
  const Gains& g = c.gains;
  const double m = c.vehicle.mass, lam = g.observer_bandwidth;
  const double l[5] = {5 * lam, 10 * std::pow(lam, 2), 10 * std::pow(lam, 3), 5 * std::pow(lam, 4), std::pow(lam, 5)};
  const auto w = [&](int k) { return s.z.segment<3>(StationState::kForce + 3 * k).eval(); };
  const double nu_z = -(g.k_z + g.lambda_z) * s.v.z() - g.k_z * g.lambda_z * (s.p.z() - c.task.altitude);
  const double f = (m * (c.vehicle.gravity + nu_z) - w(0).z()) / R(2, 2);
  const Vec3 a = (f * R.col(2) + w(0)) / m - Vec3(0, 0, c.vehicle.gravity);
  const Vec3 e = m * (s.v - s.z.head<3>());
  EstimatedFlow d{s.v, a, LawState::Zero()};
  d.z.head<3>() = a + l[0] * (s.v - s.z.head<3>());
  for (int k = 0; k < 3; ++k) d.z.segment<3>(StationState::kForce + 3 * k) = w(k + 1) + l[k + 1] * e;
  d.z.segment<3>(StationState::kForce + 9) = l[4] * e;
  d.z(StationState::kRadiusIntegral) = (s.p - c.task.target).head<2>().norm() - c.reference.radius;
  return d;
}

// sigma_c, with the state carried along the estimated flow for time t (RK4 in n steps; R
// turns exactly at the held body rate).
double sigma_along_flow(const KinematicState<double>& x0, const LawState& z0, const LawContext& c, double t) {
  const int n = 8;
  const double h = t / n;
  const auto R_at = [&](double s) {
    const double angle = x0.omega.norm() * s;
    return Mat3(x0.R * Eigen::AngleAxisd(angle, x0.omega.normalized()).toRotationMatrix());
  };
  const auto plus = [](const EstimatedFlow& a, const EstimatedFlow& d, double k) {
    return EstimatedFlow{a.p + k * d.p, a.v + k * d.v, a.z + k * d.z};
  };
  EstimatedFlow s{x0.p, x0.v, z0};
  for (int i = 0; i < n; ++i) {
    const double ti = i * h;
    const EstimatedFlow k1 = estimated_rate(s, R_at(ti), c);
    const EstimatedFlow k2 = estimated_rate(plus(s, k1, h / 2), R_at(ti + h / 2), c);
    const EstimatedFlow k3 = estimated_rate(plus(s, k2, h / 2), R_at(ti + h / 2), c);
    const EstimatedFlow k4 = estimated_rate(plus(s, k3, h), R_at(ti + h), c);
    s = EstimatedFlow{s.p + h / 6 * (k1.p + 2 * k2.p + 2 * k3.p + k4.p), s.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v),
                      s.z + h / 6 * (k1.z + 2 * k2.z + 2 * k3.z + k4.z)};
  }
  return station_roll_command({s.p, s.v, R_at(t), x0.omega}, s.z, c).sigma;
}

// sigma_c' and sigma_c'' are exact derivatives along the estimated flow (second-order forward
// AutoDiff): a central difference of sigma_c along that flow converges to them as h^2, at states
// along a flight in the README's wind. (A lagging or approximate derivative would stop
// converging at its own error.) Below h ~ 0.3 ms round-off takes over: the observer multiplies
// the small difference v - v_hat by l1 = 16000 1/s^2.
TEST(VnhcStation, TheRollCommandsDerivativesAreExactAlongTheEstimatedFlow) {
  Scenario sc = station_in(wind_yaml());
  Simulation sim(sc);
  const LawContext c{sc.vehicle, sc.task, sc.gains, orbit_reference_through(initial_state(sc), sc.task)};
  struct Worst {
    double rate = 0, accel = 0;
  } coarse, fine;  // h = 1 ms and 0.3 ms
  int checked = 0;
  for (int i = 0; i < 40; ++i) {  // every 0.25 s over 10 s
    for (int k = 0; k < 250; ++k) ASSERT_TRUE(sim.step());
    const KinematicState<double> x = to_kinematic(sim.state());
    const RollCommandJet jet = station_roll_command(x, sim.law_state(), c);
    if (jet.limits != kLawWithinLimits || jet.jet_clipped) continue;  // a clipped value has no derivative to check
    for (auto [h, worst] : {std::pair{1e-3, &coarse}, std::pair{3e-4, &fine}}) {
      const double minus = sigma_along_flow(x, sim.law_state(), c, -h), plus = sigma_along_flow(x, sim.law_state(), c, h);
      worst->rate = std::max(worst->rate, std::abs((plus - minus) / (2 * h) - jet.sigma_dot));
      worst->accel = std::max(worst->accel, std::abs((plus - 2 * jet.sigma + minus) / (h * h) - jet.sigma_ddot));
    }
    ++checked;
  }
  EXPECT_GE(checked, 35);
  std::printf("worst |difference - jet| at h = 1 ms: sigma' %.3g, sigma'' %.3g; at 0.3 ms: %.3g, %.3g\n",
              coarse.rate, coarse.accel, fine.rate, fine.accel);
  EXPECT_LE(fine.rate, coarse.rate / 5) << "(1/0.3)^2 = 11 for an exact derivative";
  EXPECT_LE(fine.accel, coarse.accel / 5);
  EXPECT_LE(fine.rate, 1e-5);  // |sigma_c'| reaches 0.13 1/s here
  EXPECT_LE(fine.accel, 5e-5);  // |sigma_c''| reaches 0.4 1/s^2
}

// The flown law (core/laws/vnhc_station.hpp: Jet2 roll command, vnhc-attract's closed form)
// against its independent construction: the roll command by Eigen's second-order AutoDiff
// (station_roll_command) and the Sec. II.C solver on AttractivePointingTask with the estimate in
// the drift. Along flights in the README's wind and in a wind too strong to hold (clipping,
// saturation and the momentum floor all reached), at every 50 ms.
TEST(VnhcStation, TheFlownLawEqualsTheSolverWithTheAutoDiffRollCommand) {
  double worst_input = 0;
  int checked = 0;
  std::uint32_t limits_seen = 0;
  for (const auto& [scenario, wind, seconds] : {std::tuple{wind_yaml(), 0.0, 10.0}, std::tuple{std::string("orbit"), 7.0, 3.0}}) {
    Scenario sc = station_in(scenario);
    if (wind > 0) sc.disturbance.wind = Vec3(wind, 0, 0);
    Simulation sim(sc);
    const LawContext c{sc.vehicle, sc.task, sc.gains, orbit_reference_through(initial_state(sc), sc.task)};
    const Gains& g = sc.gains;
    for (int i = 0; i < int(seconds / 0.05); ++i) {
      for (int k = 0; k < 50; ++k) ASSERT_TRUE(sim.step());
      const KinematicState<double> x = to_kinematic(sim.state());
      LawReport report;
      const Inputs flown = vnhc_station(x, sim.law_state(), c, 0.0, &report);
      const RollCommandJet roll = station_roll_command(x, sim.law_state(), c);
      const AttractivePointingTask task{c.task, Eigen::Vector4d(g.lambda_z, g.lambda_yaw, g.lambda_pitch, g.lambda_roll)};
      const Vec3 a_est = roll.force / c.vehicle.mass;
      VcSolution<4> s = linearize_virtual_constraint(task, x, c.vehicle, &a_est);
      s.mu(3) -= roll.sigma_dot + g.lambda_roll * roll.sigma;
      s.G(3) -= roll.sigma_ddot + g.lambda_roll * roll.sigma_dot;
      solve_linearized<AttractivePointingTask>(s, c.vehicle, Eigen::Vector4d(g.k_z, g.k_yaw, g.k_pitch, g.k_roll));
      EXPECT_EQ(report.limits, roll.limits) << "t = " << sim.time();
      EXPECT_EQ(report.wind_estimate, roll.force);
      limits_seen |= roll.limits;
      // In natural units (f/m, tau/J).
      const Vec3 J = c.vehicle.inertia;
      const Vec3 ta = flown.tau.cwiseQuotient(J), tb = s.u.tau.cwiseQuotient(J);
      const double fa = flown.f / c.vehicle.mass, fb = s.u.f / c.vehicle.mass;
      worst_input = std::max({worst_input, std::abs(fa - fb) / (1 + std::abs(fb)), (ta - tb).norm() / (1 + tb.norm())});
      ++checked;
    }
  }
  EXPECT_EQ(checked, 260);
  EXPECT_NE(limits_seen & kEstimateClipped, 0u);
  EXPECT_NE(limits_seen & (kRollSaturated | kMomentumFloor), 0u);
  std::printf("vnhc-station, the flown law against the solver and AutoDiff: largest relative difference %.3g over %d states\n",
              worst_input, checked);
  EXPECT_LT(worst_input, 1e-12);
}

TEST(VnhcStation, AWindTooStrongToHoldIsSaid) {
  // 7 N: past the observer's bound and the outward wind of m g z0/r0 = 6.3 N.
  Scenario sc = station_in("orbit");
  sc.disturbance.wind = Vec3(7.0, 0, 0);
  sc.sim.duration = 3;
  Simulation sim(sc);
  std::uint32_t seen = 0;
  test::run(sim, [&](const Sample& s) { seen |= s.law_limits; });
  EXPECT_NE(seen & kEstimateClipped, 0u);
  EXPECT_NE(seen & (kRollSaturated | kMomentumFloor), 0u);
  EXPECT_NE(describe_law_limits(seen).find("too strong"), std::string::npos);
  EXPECT_EQ(describe_law_limits(kLawWithinLimits), "");
}

// A kick in flight is, to the observer, a force impulse: the estimate answers and settles, the
// pointing returns to its level in wind, and the orbit holds.
TEST(VnhcStation, AKickInFlightIsAbsorbed) {
  Scenario sc = station_in(wind_yaml());
  sc.sim.duration = 30;
  Simulation sim(sc);
  while (sim.time() < 10.0) ASSERT_TRUE(sim.step());
  const LawState before = sim.law_state();
  sim.apply_kick(Kick{Vec3(0, 0, 0.2), Vec3::Zero()});
  EXPECT_EQ(sim.law_state(), before) << "a kick keeps the law's state";
  double e_pt_late = 0, r_min = 1e9, r_max = 0, estimate_error_late = 0;
  while (sim.steps() < sim.total_steps()) {
    ASSERT_TRUE(sim.step()) << "t = " << sim.time();
    const Sample& s = sim.sample();
    r_min = std::min(r_min, horizontal_radius(s));
    r_max = std::max(r_max, horizontal_radius(s));
    if (s.t > 15) {
      e_pt_late = std::max(e_pt_late, s.m.e_pt);
      estimate_error_late = std::max(estimate_error_late, (s.wind_estimate - s.disturbance.at(s.t)).norm());
    }
  }
  EXPECT_LE(e_pt_late, 1e-6);
  EXPECT_LE(estimate_error_late, 1e-5);
  EXPECT_GE(r_min, 0.8);
  EXPECT_LE(r_max, 1.0);
}

TEST(LawState, StartsAtTheVehicleResetsWithTheScenarioAndRestartsOnASwitch) {
  Scenario sc = station_in(wind_yaml());
  Simulation sim(sc);
  const auto fresh = [&] {
    LawState z = LawState::Zero();
    z.head<3>() = sim.state().v;  // v_hat = v, w = 0, xi = 0
    return z;
  };
  EXPECT_EQ(sim.law_state(), fresh());
  EXPECT_EQ(sim.sample().law_state, sim.law_state());
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(sim.step());
  EXPECT_NEAR(sim.law_state()(StationState::kForce), 0.3, 1e-6);  // the estimate, carried in the state
  EXPECT_EQ(sim.sample().law_state, sim.law_state());
  EXPECT_EQ(sim.sample().wind_estimate, sim.law_state().segment<3>(StationState::kForce));
  EXPECT_NE(describe_law_state(LawKind::VnhcStation, sim.law_state()).find("w_hat (0.300, "), std::string::npos)
      << describe_law_state(LawKind::VnhcStation, sim.law_state());
  EXPECT_EQ(describe_law_state(LawKind::VnhcAttract, sim.law_state()), "");
  const LawState before = sim.law_state();
  Gains g = sim.scenario().gains;
  g.radius_bandwidth = 1.0;
  sim.set_gains(g);
  EXPECT_EQ(sim.law_state(), before) << "a gain edit keeps the estimate";
  sim.set_law(LawKind::VnhcStation);
  EXPECT_EQ(sim.law_state(), before) << "the same law again keeps its state";
  sim.set_law(LawKind::VnhcAttract);
  EXPECT_EQ(sim.law_state(), LawState::Zero()) << "a stateless law has none";
  EXPECT_EQ(sim.sample().wind_estimate, Vec3::Zero());
  sim.set_law(LawKind::VnhcStation);
  EXPECT_EQ(sim.law_state(), fresh()) << "a switch back starts the observer afresh";
  sim.reset(sc);
  EXPECT_EQ(sim.law_state(), fresh());
}

// The stateless laws do not see the law-state path: Simulation flies them exactly as a direct RK4
// loop over compute_inputs does, bit for bit.
TEST(LawState, StatelessLawsFlyBitIdenticalToTheDirectLoop) {
  for (LawKind law : kAllLaws) {
    if (law_has_state(law)) continue;
    Scenario sc = load_scenario(wind_yaml());
    choose_law(sc, law);
    Simulation sim(sc);
    State x = initial_state(sc);
    const LawContext c{sc.vehicle, sc.task, sc.gains, orbit_reference_through(x, sc.task)};
    for (int i = 0; i < 500; ++i) {
      const double t = i * sc.sim.dt;
      ASSERT_TRUE(rk4_step(
          x, t, sc.sim.dt, sc.vehicle,
          [&](const KinematicState<double>& k, double tk) { return compute_inputs(law, k, c, tk); },
          [&](double tk) { return sc.disturbance.at(tk); }));
      ASSERT_TRUE(sim.step());
    }
    EXPECT_EQ(sim.state().p, x.p) << law_name(law);
    EXPECT_EQ(sim.state().v, x.v) << law_name(law);
    EXPECT_EQ(sim.state().q.coeffs(), x.q.coeffs()) << law_name(law);
    EXPECT_EQ(sim.state().omega, x.omega) << law_name(law);
    EXPECT_EQ(sim.sample().wind_estimate, Vec3::Zero());
  }
}

TEST(LawState, SampledDataModeIntegratesTheObserverWithTheHeldInput) {
  Scenario sc = station_in(wind_yaml());
  sc.sim.control_period = 2e-3;
  sc.sim.duration = 20;
  const Flight f = fly(sc);
  ASSERT_TRUE(f.completed);
  EXPECT_LE(f.estimate_error, 1e-2);
  EXPECT_LE(f.e_pt, 1e-3);
  EXPECT_GE(f.r_min, 0.85);
  EXPECT_LE(f.r_max, 0.95);
}

}  // namespace
}  // namespace sightline
