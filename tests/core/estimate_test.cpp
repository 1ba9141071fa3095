// What the law sees (core/vehicle/estimate.hpp): the generator's numbers and statistics, the delay
// line, and a Simulation whose law computes from a noisy, delayed state.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/vehicle/estimate.hpp"
#include "core/run/simulation.hpp"
#include "tests/core/test_support.hpp"

namespace sightline {
namespace {

TEST(Estimate, Splitmix64IsTheReferenceGenerator) {
  // The first outputs of Vigna's splitmix64.c from state 0 (its next() adds the increment first).
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ull), 0x6E789E6AA1B965F4ull);
}

TEST(Estimate, TheZigguratDrawsStandardNormalsIndependently) {
  const int n = 400000;
  NormalStream g(42);
  double sum = 0, sum2 = 0, sum4 = 0, lag = 0, prev = 0;
  int beyond_196 = 0, beyond_35 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = g.next();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    lag += prev * x;
    prev = x;
    beyond_196 += std::abs(x) > 1.959964;
    beyond_35 += std::abs(x) > 3.5;  // past the base strip's r = 3.44: the tail algorithm's
  }
  EXPECT_NEAR(sum / n, 0.0, 5 * std::sqrt(1.0 / n));
  EXPECT_NEAR(sum2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5 * std::sqrt(96.0 / n)) << "the fourth moment of a normal";
  EXPECT_NEAR(lag / n, 0.0, 5 * std::sqrt(1.0 / n)) << "consecutive draws are uncorrelated";
  EXPECT_NEAR(beyond_196 / double(n), 0.05, 5 * std::sqrt(0.05 * 0.95 / n)) << "5 % beyond 1.96 sigma";
  const double p35 = 4.6525e-4;  // 2 (1 - Phi(3.5))
  EXPECT_NEAR(beyond_35, p35 * n, 5 * std::sqrt(p35 * n));
  // A step's stream is a pure function of (seed, step, quantity).
  NormalStream a = step_stream(7, 100, 2), b = step_stream(7, 100, 2), c = step_stream(7, 101, 2),
               d = step_stream(8, 100, 2);
  const double x = a.next();
  EXPECT_EQ(x, b.next());
  EXPECT_NE(x, c.next());
  EXPECT_NE(x, d.next());
}

TEST(Estimate, SettingsAreCheckedByKeyAndValue) {
  const auto problem = [](EstimateModel e) { return estimate_problem(e, 1e-3).value_or(""); };
  EXPECT_EQ(problem({}), "");
  EXPECT_NE(problem({.position_noise = std::nan("")}).find("estimate.position_noise"), std::string::npos);
  EXPECT_NE(problem({.rate_noise = -1}).find("estimate.rate_noise"), std::string::npos);
  EXPECT_NE(problem({.gyro_bias = Vec3(0, INFINITY, 0)}).find("estimate.gyro_bias"), std::string::npos);
  const std::string half = problem({.delay = 0.0025});
  EXPECT_NE(half.find("estimate.delay"), std::string::npos) << half;
  EXPECT_NE(half.find("whole number of steps"), std::string::npos) << half;
  EXPECT_EQ(problem({.delay = 0.003}), "");
}

TEST(Estimate, WithNothingOnTheLawSeesTheTruthBitForBit) {
  Scenario a = builtin_scenario("vertical-kick");
  choose_law(a, LawKind::VnhcStation);
  a.sim.duration = 2;
  Scenario b = a;
  b.estimate.seed = 99;  // a seed alone changes nothing
  b.law_model = {.mass = a.vehicle.mass, .inertia = a.vehicle.inertia};  // the truth, said again
  Simulation sa(a), sb(b);
  while (sa.steps() < sa.total_steps()) {
    ASSERT_TRUE(sa.step());
    ASSERT_TRUE(sb.step());
  }
  EXPECT_EQ(sa.state().p, sb.state().p);
  EXPECT_EQ(sa.state().q.coeffs(), sb.state().q.coeffs());
  EXPECT_EQ(sa.sample().u.tau, sb.sample().u.tau);
  EXPECT_EQ(sa.sample().seen.p, sa.state().p);
}

TEST(Estimate, ADelayedLawSeesTheStateThatManyStepsAgo) {
  Scenario s = builtin_scenario("vertical-kick");
  choose_law(s, LawKind::VnhcAttract);
  s.estimate.delay = 0.005;  // 5 steps
  Simulation sim(s);
  std::vector<State> truth{sim.state()};
  for (int i = 0; i < 300; ++i) {
    ASSERT_TRUE(sim.step());
    truth.push_back(sim.state());
    const State& seen = sim.sample().seen;
    const State& then = truth[std::size_t(std::max(0, int(truth.size()) - 1 - 5))];
    ASSERT_EQ(seen.p, then.p) << "step " << i + 1;
    ASSERT_EQ(seen.omega, then.omega);
  }
  // And its inputs are the law's at that state: the run differs from the undelayed one.
  Scenario prompt = s;
  prompt.estimate.delay = 0;
  Simulation p(prompt);
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(p.step());
  EXPECT_GT((p.state().p - sim.state().p).norm(), 1e-6);
}

TEST(Estimate, TheSameSeedGivesTheSameRunAndTheNoiseHasItsSize) {
  Scenario s = builtin_scenario("orbit");
  choose_law(s, LawKind::VnhcAttract);
  s.estimate = {.seed = 7, .position_noise = 1e-3, .velocity_noise = 2e-3, .attitude_noise = 1e-3,
                .rate_noise = 4e-3, .gyro_bias = Vec3(0.01, 0, 0)};
  Simulation a(s), b(s);
  double dp2 = 0, dw2 = 0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(a.step());
    ASSERT_TRUE(b.step());
    dp2 += (a.sample().seen.p - a.state().p).squaredNorm();
    dw2 += (a.sample().seen.omega - a.state().omega - s.estimate.gyro_bias).squaredNorm();
  }
  EXPECT_EQ(a.state().p, b.state().p);
  EXPECT_EQ(a.state().q.coeffs(), b.state().q.coeffs());
  EXPECT_NEAR(std::sqrt(dp2 / (3 * n)), 1e-3, 0.1e-3) << "position noise of 1 mm per axis";
  EXPECT_NEAR(std::sqrt(dw2 / (3 * n)), 4e-3, 0.4e-3) << "rate noise of 4 mrad/s per axis";
  s.estimate.seed = 8;
  Simulation c(s);
  for (int i = 0; i < n; ++i) ASSERT_TRUE(c.step());
  EXPECT_NE(c.state().p, a.state().p);
}

// The pointing error a noisy attitude leaves: in proportion to the noise (the closed loop is
// linear near the orbit), and well below the noise itself (the loop averages a fresh draw every
// millisecond over its ~0.25 s time constant).
TEST(Estimate, ThePointingErrorGrowsWithTheAttitudeNoise) {
  const auto rms_pointing = [](double sigma) {
    Scenario s = builtin_scenario("orbit");
    choose_law(s, LawKind::VnhcAttract);
    s.sim.duration = 10;
    s.estimate.attitude_noise = sigma;
    Simulation sim(s);
    double sum = 0;
    int n = 0;
    test::run(sim, [&](const Sample& x) {
      if (x.t >= 2) {
        sum += x.m.e_pt * x.m.e_pt;
        ++n;
      }
    });
    EXPECT_EQ(sim.steps(), sim.total_steps());
    return std::sqrt(sum / n);
  };
  const double small = rms_pointing(1e-3), large = rms_pointing(4e-3);
  EXPECT_GT(small, 1e-6);
  EXPECT_LT(small, 1e-3);
  EXPECT_NEAR(large / small, 4.0, 0.4);
}

}  // namespace
}  // namespace sightline
