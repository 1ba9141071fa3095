// The laws beyond the paper (DESIGN.md Sec. 2a, docs/laws.md): vnhc-level, vnhc-attract and
// lee-se3. Each claim is checked against an independent computation (finite differences along
// the flow, the generic solver against the closed form) or a number from the design notes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "tests/core/test_support.hpp"
#include "core/batch/comparison.hpp"
#include "core/laws/lee_se3.hpp"
#include "core/laws/pointing_task.hpp"
#include "core/run/simulation.hpp"
#include "core/laws/vc_solver.hpp"

namespace sightline {
namespace {

// A state near the orbit: the orbit placement plus random perturbations of every component.
KinematicState<double> near_orbit(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scenario s;
  OrbitPlacement o;
  o.radius = 0.6 + 0.5 * (u(rng) + 1);
  o.angle_deg = 180 * u(rng);
  State x = orbit_state(s.vehicle, s.task, o);
  x.p += spread * Vec3(u(rng), u(rng), u(rng));
  x.v += spread * Vec3(u(rng), u(rng), u(rng));
  x.omega += spread * Vec3(u(rng), u(rng), u(rng));
  x.q = (x.q * Quat(Eigen::AngleAxisd(spread, Vec3(u(rng), u(rng), u(rng)).normalized()))).normalized();
  return to_kinematic(x);
}

// x advanced by h along the vector field with inputs u (Euler: enough for a central difference).
KinematicState<double> moved(const KinematicState<double>& x, const Inputs& u, const VehicleParams& vp, double h) {
  const KinematicState<double> d = vector_field<double>(x, vp, u.f, u.tau);
  return {x.p + h * d.p, x.v + h * d.v, x.R + h * d.R, x.omega + h * d.omega};
}

TEST(LevelLaw, ClosedFormEqualsTheGenericSolver) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> gain(0.0, 20.0);
  double worst = 0;
  for (int i = 0; i < 500; ++i) {
    const KinematicState<double> x = near_orbit(rng, 0.2);
    Gains g;
    g.k_z = gain(rng), g.k_yaw = gain(rng), g.k_pitch = gain(rng), g.k_roll = gain(rng), g.lambda_roll = gain(rng);
    const LawContext c{Scenario{}.vehicle, Task{}, g};
    const Inputs a = vnhc_level_closed_form(x, c), b = vnhc_level_generic(x, c);
    const double scale = 1.0 + std::abs(a.f) + a.tau.norm();
    worst = std::max({worst, std::abs(a.f - b.f) / scale, (a.tau - b.tau).norm() / scale});
    // The paper's three inputs are untouched by the fourth residual.
    const Inputs paper = vnhc_closed_form(x, c);
    EXPECT_EQ(a.f, paper.f);
    EXPECT_EQ(a.tau.y(), paper.tau.y());
    EXPECT_EQ(a.tau.z(), paper.tau.z());
  }
  EXPECT_LT(worst, 1e-10);
}

// Under each VNHC law, d/dt mu = -k mu along the closed loop, checked by a central difference
// of the residuals (not by the solver's own G + A u).
// vnhc-attract flies its closed form (core/laws/vnhc_attract.hpp); the Sec. II.C solver on
// AttractivePointingTask is its independent check: random regular states, a real vehicle's
// inertia, random gains, both near the orbit and anywhere in the regular set.
TEST(AttractLaw, ClosedFormEqualsTheGenericSolver) {
  std::mt19937 rng(11);
  std::mt19937_64 rng64(12);
  std::uniform_real_distribution<double> gain(0.0, 20.0);
  const VehicleParams crazyflie_like{0.027, 9.81, Vec3(1.4e-5, 1.4e-5, 2.2e-5)};
  const Task far_target{Vec3(0.3, -0.2, 0.1), 1.0};
  double worst = 0;
  int solved = 0;
  for (int i = 0; i < 2000; ++i) {
    const bool near = i % 2 == 0;
    const KinematicState<double> x = near ? near_orbit(rng, 0.3) : to_kinematic(test::random_regular_state(rng64, far_target));
    Gains g;
    g.k_z = gain(rng), g.k_yaw = gain(rng), g.k_pitch = gain(rng), g.k_roll = gain(rng);
    g.lambda_z = gain(rng), g.lambda_yaw = gain(rng), g.lambda_pitch = gain(rng), g.lambda_roll = gain(rng);
    const LawContext c{i % 4 < 2 ? Scenario{}.vehicle : crazyflie_like, near ? Task{} : far_target, g};
    const Inputs a = vnhc_attract_closed_form(x, c), b = vnhc_attract(x, c);
    ASSERT_EQ(std::isfinite(a.f), std::isfinite(b.f)) << "the closed form and the solver disagree on solvability";
    if (!std::isfinite(b.f)) continue;
    ++solved;
    // In natural units (f/m, tau/J): the inputs of a 27 g vehicle are 1e-5 of the paper's.
    const Vec3 J = c.vehicle.inertia;
    const double fa = a.f / c.vehicle.mass, fb = b.f / c.vehicle.mass;
    const Vec3 ta = a.tau.cwiseQuotient(J), tb = b.tau.cwiseQuotient(J);
    const double scale = 1.0 + std::abs(fa) + ta.norm();
    worst = std::max({worst, std::abs(fa - fb) / scale, (ta - tb).norm() / scale});
  }
  EXPECT_GT(solved, 1900);
  EXPECT_LT(worst, 1e-12);
  std::printf("vnhc-attract, closed form against the solver: largest relative difference %.3g over %d states\n", worst,
              solved);
}

TEST(LevelAndAttractLaws, ResidualsDecayAtTheirGains) {
  std::mt19937 rng(11);
  const VehicleParams vp;
  const Task task;
  Gains g = default_gains(LawKind::VnhcAttract);
  g.k_z = 1.5, g.k_yaw = 2.5, g.k_pitch = 3.5, g.k_roll = 4.5;
  g.lambda_z = 0.5, g.lambda_yaw = 1.0, g.lambda_pitch = 2.0, g.lambda_roll = 3.0;
  const Eigen::Vector4d k(g.k_z, g.k_yaw, g.k_pitch, g.k_roll);
  const LevelPointingTask level{task, g.lambda_roll};
  const AttractivePointingTask attract{task, Eigen::Vector4d(g.lambda_z, g.lambda_yaw, g.lambda_pitch, g.lambda_roll)};
  const double h = 1e-6;
  for (int i = 0; i < 50; ++i) {
    const KinematicState<double> x = near_orbit(rng, 0.1);
    const LawContext c{vp, task, g};
    for (const bool use_attract : {false, true}) {
      const Inputs u = use_attract ? vnhc_attract(x, c) : vnhc_level_closed_form(x, c);
      const auto mu = [&](const KinematicState<double>& y) {
        return use_attract ? attract.residuals(y) : level.residuals(y);
      };
      const Eigen::Vector4d rate = (mu(moved(x, u, vp, h)) - mu(moved(x, u, vp, -h))) / (2 * h);
      const Eigen::Vector4d expected = -k.cwiseProduct(mu(x));
      EXPECT_LT((rate - expected).norm(), 1e-6 * (1 + expected.norm())) << (use_attract ? "attract" : "level") << " " << i;
    }
  }
}

// vnhc-attract's residuals are y' + lambda y with y its outputs: with lambda = 0 they are the
// time derivatives of the outputs, at any state and under any input.
TEST(AttractLaw, ResidualsWithZeroLambdaAreTheOutputRates) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const VehicleParams vp;
  const AttractivePointingTask task{Task{}, Eigen::Vector4d::Zero()};
  const double h = 1e-6;
  for (int i = 0; i < 100; ++i) {
    const KinematicState<double> x = near_orbit(rng, 0.3);
    const Inputs in{10 + u(rng), Vec3(u(rng), u(rng), u(rng))};
    const Eigen::Vector4d y_dot =
        (task.outputs(moved(x, in, vp, h)) - task.outputs(moved(x, in, vp, -h))) / (2 * h);
    EXPECT_LT((task.residuals(x) - y_dot).norm(), 1e-7) << i;
  }
}

// On the task manifold (b1 = -p_hat) lambda = 0 gives back the velocity-level constraints of
// vnhc-level; off it, they differ.
TEST(AttractLaw, ZeroLambdaRecoversTheVelocityConstraintsOnTheManifold) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Task task;
  const AttractivePointingTask attract{task, Eigen::Vector4d::Zero()};
  const LevelPointingTask level{task, 0.0};
  Scenario s;
  for (int i = 0; i < 100; ++i) {
    OrbitPlacement o;
    o.radius = 0.5 + (u(rng) + 1);
    o.angle_deg = 180 * u(rng);
    State x = orbit_state(s.vehicle, task, o);
    x.v += Vec3(u(rng), u(rng), u(rng));  // any velocity: the identity is on configurations
    x.omega += Vec3(u(rng), u(rng), u(rng));
    const KinematicState<double> k = to_kinematic(x);
    // y_z' = mu_z exactly; yaw and pitch agree on the manifold; the roll rows are the same.
    EXPECT_LT((attract.residuals(k) - level.residuals(k)).norm(), 1e-12) << i;
  }
  State off = orbit_state(s.vehicle, task, OrbitPlacement{.yaw_offset_deg = 10.0});
  off.v += Vec3(0.3, -0.2, 0.1);
  const KinematicState<double> k = to_kinematic(off);
  EXPECT_GT((attract.residuals(k) - level.residuals(k)).norm(), 1e-3);
}

// DESIGN.md Sec. 2a: the paper's law leaves the regular set 2.071 s after the vertical kick
// (k_z = 0); a level horizon keeps the same run regular for 600 s with the radius in
// [0.84, 0.91] m and e_z settling at mu_z(0)/k_z = 0.2/5 = 0.04.
TEST(LevelLaw, HoldsTheVerticalKickFor600Seconds) {
  const RunSummary paper = summarize_run(builtin_scenario("vertical-kick"), LawKind::Vnhc, 10.0);
  EXPECT_FALSE(paper.stayed_regular);
  EXPECT_NEAR(paper.duration, 2.071, 0.002);

  const RunSummary r = summarize_run(builtin_scenario("vertical-kick"), LawKind::VnhcLevel, 600.0);
  EXPECT_TRUE(r.stayed_regular) << r.left_because;
  EXPECT_NEAR(r.duration, 600.0, 1e-9);
  EXPECT_GT(r.min_abs_s3, 0.75);
  EXPECT_GT(r.min_radius, 0.8);
  EXPECT_LT(r.max_radius, 0.95);
  EXPECT_LT(r.max_e_pt, 1e-9);
  Scenario end = builtin_scenario("vertical-kick");
  choose_law(end, LawKind::VnhcLevel);
  end.sim.duration = 30.0;
  Simulation sim(end);
  while (sim.steps() < sim.total_steps()) ASSERT_TRUE(sim.step());
  EXPECT_NEAR(sim.sample().m.e_z, 0.2 / 5.0, 1e-4);
}

// The acceptance: from 10 deg of yaw off the line of sight plus 0.1 m above z0,
// vnhc-attract with its defaults brings e_pt and e_z below 1e-6 within 6 s and keeps them there.
TEST(AttractLaw, RecoversFromAYawOffsetWithin6Seconds) {
  Scenario s = builtin_scenario("yaw-offset");
  const State x0 = initial_state(s);
  const Metrics m0 = evaluate_metrics(to_kinematic(x0), s.vehicle, s.task);
  EXPECT_NEAR(m0.e_z, 0.1, 1e-12);
  // Independently: b1 on the orbit's line of sight turned 10 deg about e3, against the line of
  // sight from the raised position.
  const State on = orbit_state(s.vehicle, s.task, OrbitPlacement{});
  const Vec3 b1 = Eigen::AngleAxisd(10.0 * M_PI / 180.0, Vec3::UnitZ()) * on.q.toRotationMatrix().col(0);
  const Vec3 raised = on.p + Vec3(0, 0, 0.1) - s.task.target;
  EXPECT_NEAR(m0.e_pt, (b1 + raised.normalized()).norm(), 1e-12);
  EXPECT_GT(m0.e_pt, 0.15);
  const RunSummary r = summarize_run(s, LawKind::VnhcAttract, 30.0);
  EXPECT_TRUE(r.stayed_regular) << r.left_because;
  EXPECT_LT(r.settle_time, 6.0);
  EXPECT_GT(r.settle_time, 1.0);  // it is a recovery, not a start on the manifold
  // Without configuration-level residuals the errors stay.
  const RunSummary level = summarize_run(s, LawKind::VnhcLevel, 30.0);
  EXPECT_TRUE(std::isinf(level.settle_time));
}

// Every new law, with its defaults, holds every built-in scenario for 600 s (60 s under a
// sanitizer, where the twelve flights took 500 s of the ASan pass).
class NewLawHolds : public ::testing::TestWithParam<std::tuple<LawKind, std::string_view>> {};

TEST_P(NewLawHolds, EveryBuiltinFor600Seconds) {
  const auto [law, name] = GetParam();
  const RunSummary r = summarize_run(builtin_scenario(std::string(name)), law, test::kUnderSanitizer ? 60.0 : 600.0);
  EXPECT_TRUE(r.stayed_regular) << law_name(law) << " on " << name << ": " << r.left_because << " at " << r.duration;
  EXPECT_GT(r.min_abs_s3, 0.5);
  EXPECT_LT(r.max_radius, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Laws, NewLawHolds,
                         ::testing::Combine(::testing::Values(LawKind::VnhcLevel, LawKind::VnhcLevelGeneric,
                                                              LawKind::VnhcAttract, LawKind::LeeSe3),
                                            ::testing::ValuesIn(kBuiltinScenarios)));

// On the nominal orbit the tilt that makes the centripetal force equals the line-of-sight
// depression: lee-se3's desired frame is the orbit's own, and b1 stays on the target.
TEST(LeeSe3, OnTheNominalOrbitB1StaysOnTheLineOfSight) {
  const Scenario s = builtin_scenario("orbit");
  const State x0 = initial_state(s);
  const OrbitReference ref = orbit_reference_through(x0, s.task);
  EXPECT_NEAR(ref.radius, 0.9, 1e-12);
  EXPECT_NEAR(ref.rate, orbit_speed(s.vehicle, s.task) / 0.9, 1e-12);
  AttitudeReference d;
  const KinematicState<double> k = to_kinematic(x0);
  const Inputs u = lee_se3(k, s.vehicle, s.task, default_gains(LawKind::LeeSe3), ref, 0.0, &d);
  EXPECT_LT((d.R - k.R).norm(), 1e-12);
  EXPECT_LT((d.omega - x0.omega).norm(), 1e-12);
  EXPECT_LT(d.omega_dot.norm(), 1e-12);  // a relative equilibrium: constant body rates
  EXPECT_NEAR(u.f, vnhc_closed_form(k, {s.vehicle, s.task, Gains{}}).f, 1e-12);
  const RunSummary r = summarize_run(s, LawKind::LeeSe3, 20.0);
  EXPECT_LT(r.max_e_pt, 1e-9);
  EXPECT_LT(r.max_e_z, 1e-9);
  EXPECT_NEAR(r.min_radius, 0.9, 1e-9);
  EXPECT_NEAR(r.max_radius, 0.9, 1e-9);
}

// Off the orbit, Omega_d and Omega_d' are the exact body rates of the desired frame along the
// closed loop: compare with central differences of R_d(t) and Omega_d(t) along the trajectory.
TEST(LeeSe3, DesiredRatesAreTheDerivativesOfTheDesiredFrame) {
  Scenario s = builtin_scenario("vertical-kick");
  choose_law(s, LawKind::LeeSe3);
  Simulation sim(s);
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(sim.step());  // off the orbit, mid-recovery
  const OrbitReference ref = orbit_reference_through(initial_state(s), s.task);
  const Gains g = s.gains;
  const auto law = [&](const KinematicState<double>& k, double t) {
    return lee_se3(k, s.vehicle, s.task, g, ref, t);
  };
  const auto none = [](double) { return Vec3::Zero().eval(); };
  const double t = sim.time(), h = 1e-4;
  State plus = sim.state(), minus = sim.state();
  ASSERT_TRUE(rk4_step(plus, t, h, s.vehicle, law, none));
  ASSERT_TRUE(rk4_step(minus, t, -h, s.vehicle, law, none));
  AttitudeReference d0, dp, dm;
  lee_se3(to_kinematic(sim.state()), s.vehicle, s.task, g, ref, t, &d0);
  lee_se3(to_kinematic(plus), s.vehicle, s.task, g, ref, t + h, &dp);
  lee_se3(to_kinematic(minus), s.vehicle, s.task, g, ref, t - h, &dm);
  const Mat3 Rd_dot = (dp.R - dm.R) / (2 * h);
  const Mat3 W = d0.R.transpose() * Rd_dot;
  const Vec3 omega_fd(W(2, 1), W(0, 2), W(1, 0));
  EXPECT_GT(d0.omega.norm(), 0.1);
  EXPECT_LT((omega_fd - d0.omega).norm(), 1e-6 * d0.omega.norm());
  const Vec3 omega_dot_fd = (dp.omega - dm.omega) / (2 * h);
  EXPECT_GT(d0.omega_dot.norm(), 1e-3);
  EXPECT_LT((omega_dot_fd - d0.omega_dot).norm(), 1e-5 * (1 + d0.omega_dot.norm()));
}

// A wind the law does not see: with the input held over a step (sampled-data mode, the same
// state in both runs, so the same input), a constant force F adds exactly F/m dt to v and
// F/(2m) dt^2 to p in one step.
TEST(Disturbance, AConstantWindAddsItsImpulse) {
  Scenario calm = builtin_scenario("orbit");
  calm.sim.control_period = calm.sim.dt;
  Scenario windy = calm;
  windy.disturbance.wind = Vec3(0.3, -0.2, 0.1);
  windy.vehicle.mass = calm.vehicle.mass = 2.0;
  Simulation a(calm), b(windy);
  EXPECT_EQ(a.sample().u.f, b.sample().u.f);  // the law does not see the wind
  EXPECT_EQ(a.sample().u.tau, b.sample().u.tau);
  ASSERT_TRUE(a.step());
  ASSERT_TRUE(b.step());
  const double dt = calm.sim.dt;
  const Vec3 acc = windy.disturbance.wind / 2.0;
  EXPECT_LT((b.state().v - a.state().v - acc * dt).norm(), 1e-15);
  EXPECT_LT((b.state().p - a.state().p - 0.5 * acc * dt * dt).norm(), 1e-15);
  EXPECT_EQ(b.sample().disturbance, windy.disturbance);
}

TEST(Disturbance, AGustIsASineInSimTime) {
  Disturbance d;
  d.wind = Vec3(0.1, 0, 0);
  d.gust_amplitude = Vec3(0, 0.4, 0);
  d.gust_period = 4.0;
  EXPECT_LT((d.at(0.0) - Vec3(0.1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((d.at(1.0) - Vec3(0.1, 0.4, 0)).norm(), 1e-15);  // a quarter period
  EXPECT_LT((d.at(3.0) - Vec3(0.1, -0.4, 0)).norm(), 1e-15);
  EXPECT_FALSE(d.none());
  EXPECT_TRUE(Disturbance{}.none());
}

TEST(Disturbance, BadValuesAreRefusedByName) {
  Disturbance d;
  d.wind = Vec3(std::nan(""), 0, 0);
  EXPECT_NE(disturbance_problem(d, 1e-3).value_or("").find("disturbance.wind must be finite"), std::string::npos);
  d = Disturbance{};
  d.gust_amplitude = Vec3(0, INFINITY, 0);
  EXPECT_NE(disturbance_problem(d, 1e-3).value_or("").find("disturbance.gust_amplitude"), std::string::npos);
  d = Disturbance{};
  d.gust_period = -1;
  EXPECT_NE(disturbance_problem(d, 1e-3).value_or("").find("disturbance.gust_period must be a positive"), std::string::npos);
  d.gust_period = 0.0099;  // fewer than 10 steps of 1 ms
  EXPECT_NE(disturbance_problem(d, 1e-3).value_or("").find("too short"), std::string::npos);
  d.gust_period = 0.01;
  EXPECT_FALSE(disturbance_problem(d, 1e-3));
}

// The wind pushes every law; lee-se3 regulates the position, the VNHC laws do not (their
// horizontal motion is zero dynamics), which the comparison table shows.
TEST(Disturbance, LeeHoldsTheRadiusInWindWhereTheVnhcLawsDrift) {
  Scenario s = builtin_scenario("orbit");
  s.disturbance.wind = Vec3(0.3, 0, 0);
  const RunSummary lee = summarize_run(s, LawKind::LeeSe3, 120.0);
  const RunSummary level = summarize_run(s, LawKind::VnhcLevel, 120.0);
  EXPECT_TRUE(lee.stayed_regular);
  EXPECT_TRUE(level.stayed_regular);
  // lee-se3 keeps the orbit's size (0.9 m) to well under half of it; vnhc-level's radius swings
  // by more than the orbit itself, and keeps growing (measured 0.28 and 1.40 m).
  EXPECT_LT(lee.max_radius - lee.min_radius, 0.45);
  EXPECT_GT(level.max_radius - level.min_radius, 0.9);
}

}  // namespace
}  // namespace sightline
