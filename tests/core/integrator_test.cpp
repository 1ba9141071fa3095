// RK4 with the law at every stage: R stays on SO(3), invariants of the free rigid body are
// kept, the closed loop converges at fourth order, and sampled-data is a different model.
#include <gtest/gtest.h>

#include <cmath>

#include "core/vehicle/integrator.hpp"
#include "core/run/scenario.hpp"
#include "core/run/simulation.hpp"

namespace sightline {
namespace {

double orthogonality_error(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return (R.transpose() * R - Mat3::Identity()).norm();
}

TEST(Integrator, RotationStaysOnSO3OverAMillionSteps) {
  // A tumbling free body with a fast, precessing rate and thrust along a wandering b3.
  const VehicleParams vp;
  State x;
  x.omega = Vec3(3.0, -2.0, 5.0);
  const auto law = [](const KinematicState<double>&) { return Inputs{9.8, Vec3::Zero()}; };
  const auto energy = [&](const State& s) { return 0.5 * s.omega.dot(vp.inertia.cwiseProduct(s.omega)); };
  const auto momentum = [&](const State& s) {
    return Vec3(s.q.toRotationMatrix() * vp.inertia.cwiseProduct(s.omega));
  };
  const double e0 = energy(x);
  const Vec3 h0 = momentum(x);
  double worst = 0;
  for (int i = 1; i <= 1000000; ++i) {
    ASSERT_TRUE(rk4_step(x, 1e-3, vp, law));
    if (i % 1000 == 0) worst = std::max(worst, orthogonality_error(x.q));
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_NEAR(x.q.norm(), 1.0, 1e-15);
  // 4th-order RK at |Omega| dt = 6e-3 keeps the torque-free invariants to ~1e-9 over 1000 s.
  EXPECT_NEAR(energy(x), e0, 1e-8 * e0);
  EXPECT_LT((momentum(x) - h0).norm(), 1e-8 * h0.norm());
}

double final_position_error(double dt, double control_period) {
  // Off the manifold with damping, so the law's feedback matters; compared with dt/16.
  const auto run = [](double h, double period) {
    Scenario s = builtin_scenario("vertical-kick");
    s.gains = {3.0, 2.0, 2.0};
    s.sim.dt = h;
    s.sim.duration = 0.5;
    s.sim.control_period = period;
    Simulation sim(s);
    while (sim.steps() < sim.total_steps()) EXPECT_TRUE(sim.step());
    return sim.state().p;
  };
  const Vec3 reference = run(dt / 16, control_period > 0 ? dt / 16 : 0.0);
  return (run(dt, control_period) - reference).norm();
}

TEST(Integrator, ClosedLoopIsFourthOrderAccurate) {
  const double e1 = final_position_error(0.004, 0.0), e2 = final_position_error(0.002, 0.0);
  EXPECT_GT(e1 / e2, 12.0);  // 2^4 = 16
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(Integrator, SampledDataIsADifferentFirstOrderModel) {
  // Holding the input for a step is a zero-order hold: the gap to continuous feedback
  // shrinks only linearly in the controller period.
  const double e1 = final_position_error(0.004, 0.004), e2 = final_position_error(0.002, 0.002);
  EXPECT_GT(e1 / e2, 1.6);
  EXPECT_LT(e1 / e2, 2.5);
  EXPECT_GT(e1, 100 * final_position_error(0.004, 0.0));
}

TEST(Integrator, NonFiniteStageLeavesTheStateUntouched) {
  const VehicleParams vp;
  State x;
  x.p = Vec3(1, 2, 3);
  const State before = x;
  const bool ok = rk4_step(x, 1e-3, vp, [](const KinematicState<double>&) {
    return Inputs{std::numeric_limits<double>::quiet_NaN(), Vec3::Zero()};
  });
  EXPECT_FALSE(ok);
  EXPECT_EQ(x.p, before.p);
  EXPECT_TRUE(x.q.coeffs().allFinite());
}

// A body rate of 1e48 rad/s makes q's components overflow their squared norm (finite, but past
// 1e154): normalising would leave q zero and R the identity. The step is refused instead.
TEST(Integrator, AnOverflowingQuaternionIsRefusedNotNormalisedToZero) {
  const VehicleParams vp;
  State x;
  x.omega = Vec3(1e48, 0, 0);
  const State before = x;
  const bool ok = rk4_step(x, 1e-3, vp, [](const KinematicState<double>&) { return Inputs{0.0, Vec3::Zero()}; });
  EXPECT_FALSE(ok);
  EXPECT_EQ(x.q.coeffs(), before.q.coeffs());
  EXPECT_EQ(x.omega, before.omega);
}

}  // namespace
}  // namespace sightline
