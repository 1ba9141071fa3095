// With damping gains each residual obeys mu' = -k mu (DESIGN.md Sec. 2, paper Prop. 2).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/run/scenario.hpp"
#include "tests/core/test_support.hpp"

namespace sightline {
namespace {

// Orbit placement with all three residuals perturbed.
Scenario perturbed(const Gains& g, LawKind law) {
  Scenario s = builtin_scenario("orbit");
  State x = orbit_state(s.vehicle, s.task, OrbitPlacement{});
  x.v.z() += 0.1;          // mu_z(0) = 0.1 (+ shifts the others slightly)
  x.omega.z() += 0.05;     // mu_yaw
  x.omega.y() -= 0.03;     // mu_pitch
  s.initial = x;
  s.gains = g;
  s.sim.law = law;
  s.sim.duration = 1.0;
  return s;
}

// Least-squares slope of log|mu| against t.
double decay_rate(const std::vector<double>& t, const std::vector<double>& mu) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double n = double(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double y = std::log(std::abs(mu[i]));
    st += t[i], sy += y, stt += t[i] * t[i], sty += t[i] * y;
  }
  return -(n * sty - st * sy) / (n * stt - st * st);
}

class Damping : public ::testing::TestWithParam<LawKind> {};

TEST_P(Damping, EachResidualDecaysAtItsOwnRate) {
  const Gains g{2.0, 3.0, 4.0};
  Simulation sim(perturbed(g, GetParam()));
  const Metrics m0 = sim.sample().m;
  ASSERT_GT(std::abs(m0.mu_z), 0.05);
  ASSERT_GT(std::abs(m0.mu_yaw), 0.02);
  ASSERT_GT(std::abs(m0.mu_pitch), 0.02);
  std::vector<double> t, z, yaw, pitch;
  double worst = 0;
  test::run(sim, [&](const Sample& s) {
    t.push_back(s.t);
    z.push_back(s.m.mu_z);
    yaw.push_back(s.m.mu_yaw);
    pitch.push_back(s.m.mu_pitch);
    // Pointwise against the exact solution mu0 exp(-k t).
    worst = std::max({worst, std::abs(s.m.mu_z - m0.mu_z * std::exp(-g.k_z * s.t)),
                      std::abs(s.m.mu_yaw - m0.mu_yaw * std::exp(-g.k_yaw * s.t)),
                      std::abs(s.m.mu_pitch - m0.mu_pitch * std::exp(-g.k_pitch * s.t))});
  });
  ASSERT_EQ(t.size(), 1001u);
  EXPECT_NEAR(decay_rate(t, z), g.k_z, 0.01 * g.k_z);
  EXPECT_NEAR(decay_rate(t, yaw), g.k_yaw, 0.01 * g.k_yaw);
  EXPECT_NEAR(decay_rate(t, pitch), g.k_pitch, 0.01 * g.k_pitch);
  EXPECT_LT(worst, 1e-9);
}

TEST_P(Damping, ZeroGainsConserveTheResiduals) {
  Simulation sim(perturbed({}, GetParam()));
  const Metrics m0 = sim.sample().m;
  double worst = 0;
  test::run(sim, [&](const Sample& s) {
    worst = std::max({worst, std::abs(s.m.mu_z - m0.mu_z), std::abs(s.m.mu_yaw - m0.mu_yaw),
                      std::abs(s.m.mu_pitch - m0.mu_pitch)});
  });
  EXPECT_LT(worst, 1e-10);
}

INSTANTIATE_TEST_SUITE_P(BothLaws, Damping, ::testing::Values(LawKind::Vnhc, LawKind::VnhcGeneric),
                         [](const auto& info) { return info.param == LawKind::Vnhc ? "vnhc" : "generic"; });

TEST(VerticalKick, WithoutDampingTheAltitudeDriftsLinearly) {
  Simulation sim(builtin_scenario("vertical-kick"));
  ASSERT_DOUBLE_EQ(sim.sample().m.mu_z, 0.2);
  double worst = 0;
  std::uint64_t n = 0;
  test::run(sim, [&](const Sample& s) {
    if (s.t > 1.5 + 1e-9) return;
    ++n;
    worst = std::max(worst, std::abs(s.x.p.z() - (0.58 + 0.2 * s.t)));
    EXPECT_LT(s.m.e_pt, 1e-9) << "t = " << s.t;
  });
  EXPECT_EQ(n, 1501u);
  EXPECT_LT(worst, 1e-12);
}

TEST(VerticalKick, WithKz5TheAltitudeSettlesAtMuOverK) {
  Scenario s = builtin_scenario("vertical-kick");
  s.gains.k_z = 5.0;
  Simulation sim(s);
  double e_z_at_2 = -1, max_e_z = 0;
  test::run(sim, [&](const Sample& x) {
    max_e_z = std::max(max_e_z, x.m.e_z);
    if (std::abs(x.t - 2.0) < 1e-9) e_z_at_2 = x.m.e_z;
    if (x.t <= 2.0) {
      EXPECT_NEAR(x.m.e_z, 0.04 * (1 - std::exp(-5.0 * x.t)), 1e-10) << "t = " << x.t;
    }
  });
  EXPECT_NEAR(e_z_at_2, 0.2 / 5.0, 5e-6);  // 0.04 (1 - e^-10)
  EXPECT_LT(max_e_z, 0.04 + 1e-9);
}

}  // namespace
}  // namespace sightline
