// Documents the paper's sign erratum (DESIGN.md Sec. 2). The laws below are transcribed
// literally from the paper, here and nowhere else: they hold b1 = +p_hat, so from the
// line-of-sight orbit they turn b1 away from the target within a second, while the
// corrected law keeps it locked.
#include <gtest/gtest.h>

#include "core/vehicle/integrator.hpp"
#include "core/laws/laws.hpp"
#include "core/laws/metrics.hpp"
#include "core/run/scenario.hpp"

namespace sightline {
namespace {

struct Parts {
  double m, g, J1, J2, J3, rho, rho_dot, v1, v2, v3, s2, s3, w1, w2, w3;
};

Parts parts(const KinematicState<double>& x, const VehicleParams& vp, const Task& task) {
  const Vec3 d = x.p - task.target;
  const double rho = d.norm();
  return {vp.mass, vp.gravity, vp.inertia.x(), vp.inertia.y(), vp.inertia.z(), rho,
          d.dot(x.v) / rho, x.R.col(0).dot(x.v), x.R.col(1).dot(x.v), x.R.col(2).dot(x.v),
          x.R(2, 1), x.R(2, 2), x.omega.x(), x.omega.y(), x.omega.z()};
}

// Paper, Theorem 1 (eq. tau23-laws).
Inputs paper_theorem_law(const KinematicState<double>& x, const VehicleParams& vp, const Task& task) {
  const Parts p = parts(x, vp, task);
  Inputs u;
  u.f = p.m * p.g / p.s3;
  u.tau.y() = p.J2 * (p.w1 * p.w3 + (1 / p.rho) * (-u.f / p.m + p.g * p.s3)) + (p.J1 - p.J3) * p.w1 * p.w3;
  u.tau.z() = p.J3 * (-p.w1 * p.w2 - p.g / p.rho * p.s2) + (p.J2 - p.J1) * p.w1 * p.w2;
  return u;
}

// Paper, Sec. III-D stabilised law (eqs. f_stab, tau2_stab, tau3_stab) with k = 0.
Inputs paper_stabilised_law(const KinematicState<double>& x, const VehicleParams& vp, const Task& task) {
  const Parts p = parts(x, vp, task);
  Inputs u;
  u.f = p.m * p.g / p.s3;
  u.tau.y() = p.J2 * (-(p.J3 - p.J1) / p.J2 * p.w3 * p.w1 -
                      (p.w2 * p.v1 - p.w1 * p.v2 + u.f / p.m - p.g * p.s3) / p.rho +
                      p.v3 * p.rho_dot / (p.rho * p.rho));
  u.tau.z() = p.J3 * (-(p.J1 - p.J2) / p.J3 * p.w1 * p.w2 +
                      (p.w1 * p.v3 - p.w3 * p.v1 - p.g * p.s2) / p.rho -
                      p.v2 * p.rho_dot / (p.rho * p.rho));
  return u;
}

// Max pointing error over the first second from `scenario` under `law`.
template <class Law>
double max_pointing_error_first_second(Law law, const char* scenario = "orbit") {
  const Scenario s = builtin_scenario(scenario);
  State x = initial_state(s);
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    if (!rk4_step(x, 1e-3, s.vehicle, [&](const KinematicState<double>& k) { return law(k, s); })) break;
    worst = std::max(worst, evaluate_metrics(to_kinematic(x), s.vehicle, s.task).e_pt);
  }
  return worst;
}

TEST(Erratum, PrintedTheoremLawLosesThePointingWithinASecond) {
  const double e = max_pointing_error_first_second(
      [](const KinematicState<double>& k, const Scenario& s) { return paper_theorem_law(k, s.vehicle, s.task); });
  EXPECT_GT(e, 0.1);
}

// On the exact orbit every 1/rho term of the stabilised law vanishes (v1 = v3 = s2 = 0 and
// Omega1 v2 = f/m - g s3), so its sign error shows only once the state is off the orbit:
// the vertical kick (mu_z(0) = 0.2, mu_yaw = mu_pitch = 0) is enough.
TEST(Erratum, PrintedStabilisedLawLosesThePointingWithinASecondOfAVerticalKick) {
  const double e = max_pointing_error_first_second(
      [](const KinematicState<double>& k, const Scenario& s) { return paper_stabilised_law(k, s.vehicle, s.task); },
      "vertical-kick");
  EXPECT_GT(e, 0.1);
  const double ours = max_pointing_error_first_second(
      [](const KinematicState<double>& k, const Scenario& s) { return vnhc_closed_form(k, {s.vehicle, s.task, s.gains}); },
      "vertical-kick");
  EXPECT_LT(ours, 1e-11);
}

TEST(Erratum, CorrectedLawKeepsIt) {
  const double e = max_pointing_error_first_second([](const KinematicState<double>& k, const Scenario& s) {
    return vnhc_closed_form(k, {s.vehicle, s.task, s.gains});
  });
  EXPECT_LT(e, 1e-11);
}

// The printed law is the corrected one for the mirrored task b1 = +p_hat: flipping the sign
// of every 1/rho term maps one onto the other. Check that the only difference is that sign.
TEST(Erratum, PrintedLawDiffersOnlyInTheSignOfTheLineOfSightTerms) {
  const Scenario s = builtin_scenario("vertical-kick");
  const KinematicState<double> k = to_kinematic(initial_state(s));
  const Inputs ours = vnhc_closed_form(k, {s.vehicle, s.task, s.gains});
  const Inputs paper = paper_stabilised_law(k, s.vehicle, s.task);
  const Parts p = parts(k, s.vehicle, s.task);
  const double gyro2 = (p.J1 - p.J3) * p.w1 * p.w3, gyro3 = (p.J2 - p.J1) * p.w1 * p.w2;
  EXPECT_NEAR(ours.f, paper.f, 1e-14);
  EXPECT_NEAR(ours.tau.y() - gyro2, -(paper.tau.y() - gyro2), 1e-12);
  EXPECT_NEAR(ours.tau.z() - gyro3, -(paper.tau.z() - gyro3), 1e-12);
  EXPECT_GT(std::abs(ours.tau.y() - paper.tau.y()), 0.1);  // and it matters off the orbit
}

}  // namespace
}  // namespace sightline
