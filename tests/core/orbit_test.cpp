// The line-of-sight orbit is a relative equilibrium of the closed loop (DESIGN.md Sec. 2):
// starting on the manifold with k = 0, the task stays satisfied to round-off.
#include <gtest/gtest.h>

#include <cmath>

#include "core/laws/metrics.hpp"
#include "core/run/scenario.hpp"
#include "tests/core/test_support.hpp"

namespace sightline {
namespace {

TEST(Orbit, PlacementSatisfiesTheTaskAndTheEquilibriumConditions) {
  const Scenario s = builtin_scenario("orbit");
  const State x = initial_state(s);
  const KinematicState<double> k = to_kinematic(x);
  const Metrics m = evaluate_metrics(k, s.vehicle, s.task);
  EXPECT_LT(m.e_pt, 1e-15);
  EXPECT_LT(m.e_z, 1e-15);
  EXPECT_LT(std::abs(m.mu_z), 1e-15);
  EXPECT_LT(std::abs(m.mu_yaw), 1e-14);
  EXPECT_LT(std::abs(m.mu_pitch), 1e-14);
  EXPECT_NEAR(std::hypot(x.p.x(), x.p.y()), 0.9, 1e-15);
  EXPECT_NEAR(std::atan2(x.p.y(), x.p.x()), 20.0 * M_PI / 180.0, 1e-15);
  EXPECT_LT(std::abs(k.R.col(1).z()), 1e-15) << "b2 horizontal";
  const double speed = std::sqrt(9.8 * 0.58);
  EXPECT_NEAR(x.v.norm(), speed, 1e-14);
  // Body rate is the orbit's angular velocity omega e3 expressed in the body frame.
  const Vec3 world_rate = k.R * x.omega;
  EXPECT_NEAR(world_rate.z(), speed / 0.9, 1e-13);
  EXPECT_LT(world_rate.head<2>().norm(), 1e-13);
  // The thrust the law asks for is exactly the centripetal + gravity balance.
  const Inputs u = vnhc_closed_form(k, {s.vehicle, s.task, s.gains});
  const Vec3 accel = k.R.col(2) * u.f / s.vehicle.mass - Vec3(0, 0, 9.8);
  const Vec3 centripetal = -speed * speed / 0.9 * Vec3(x.p.x(), x.p.y(), 0).normalized();
  EXPECT_LT((accel - centripetal).norm(), 1e-12);
}

class OrbitRun : public ::testing::TestWithParam<LawKind> {};

TEST_P(OrbitRun, StaysOnTheManifoldForTenSeconds) {
  Scenario s = builtin_scenario("orbit");
  s.sim.law = GetParam();
  Simulation sim(s);
  double max_e_pt = 0, max_e_z = 0, max_mu = 0, max_dr = 0;
  std::uint64_t n = 0;
  test::run(sim, [&](const Sample& x) {
    ++n;
    max_e_pt = std::max(max_e_pt, x.m.e_pt);
    max_e_z = std::max(max_e_z, x.m.e_z);
    max_mu = std::max({max_mu, std::abs(x.m.mu_z), std::abs(x.m.mu_yaw), std::abs(x.m.mu_pitch)});
    max_dr = std::max(max_dr, std::abs(std::hypot(x.x.p.x(), x.x.p.y()) - 0.9));
  });
  EXPECT_EQ(n, 10001u);
  EXPECT_DOUBLE_EQ(sim.time(), 10.0);
  EXPECT_LT(max_e_pt, 1e-10);
  EXPECT_LT(max_mu, 1e-10);
  EXPECT_LT(max_e_z, 1e-12);
  EXPECT_LT(max_dr, 1e-6);  // see ZeroDynamicsAreUnstable: truncation error grows ~1.5/s
  // It did go around: ~4.4 revolutions at 2.65 rad/s.
  const double angle = std::atan2(sim.state().p.y(), sim.state().p.x());
  const double expected = 20.0 * M_PI / 180.0 + 10.0 * std::sqrt(9.8 * 0.58) / 0.9;
  EXPECT_NEAR(std::remainder(angle - expected, 2 * M_PI), 0.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(BothLaws, OrbitRun, ::testing::Values(LawKind::Vnhc, LawKind::VnhcGeneric),
                         [](const auto& info) { return info.param == LawKind::Vnhc ? "vnhc" : "generic"; });

// The law makes the task manifold invariant; the motion *on* it (horizontal position, roll
// about b1) is left to itself, and the orbit is an unstable relative equilibrium of those
// zero dynamics. Integration error seeds the unstable mode: it grows ~20x every 2 s while
// the pointing stays exact. This pins the finding down (see docs/laws.md, "What the law does not do").
TEST(Orbit, ZeroDynamicsAreUnstableWhileThePointingStaysExact) {
  Scenario s = builtin_scenario("orbit");
  s.sim.duration = 12.0;
  Simulation sim(s);
  double dr6 = 0, dr10 = 0, max_e_pt = 0;
  test::run(sim, [&](const Sample& x) {
    const double dr = std::abs(std::hypot(x.x.p.x(), x.x.p.y()) - 0.9);
    if (std::abs(x.t - 6.0) < 1e-9) dr6 = dr;
    if (std::abs(x.t - 10.0) < 1e-9) dr10 = dr;
    max_e_pt = std::max(max_e_pt, x.m.e_pt);
  });
  const double growth_rate = std::log(dr10 / dr6) / 4.0;
  EXPECT_GT(growth_rate, 1.0);
  EXPECT_LT(growth_rate, 2.0);
  EXPECT_LT(max_e_pt, 1e-10);
}

TEST(Orbit, BelowTheTargetIsAnError) {
  Scenario s = builtin_scenario("orbit");
  s.task.altitude = -0.2;
  try {
    validate(s);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.altitude"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-0.2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sightline
