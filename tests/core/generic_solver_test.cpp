// The Sec. II.C solver: its G and A are exact derivatives, it agrees with the closed form to
// round-off, it detects the loss of transversality, and it serves other tasks unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/laws/laws.hpp"
#include "core/laws/metrics.hpp"
#include "core/laws/pointing_task.hpp"
#include "core/laws/vc_solver.hpp"
#include "tests/core/test_support.hpp"

namespace sightline {
namespace {

TEST(GenericSolver, AgreesWithTheClosedFormOnRandomStates) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> gain(0.0, 20.0);
  const VehicleParams vp{1.3, 9.81, Vec3(0.02, 0.025, 0.04)};
  const Task task{Vec3(0.3, -0.2, 0.1), 1.0};
  double worst = 0, worst_cond = 0;
  for (int i = 0; i < 2000; ++i) {
    const State x = test::random_regular_state(rng, task);
    const LawContext c{vp, task, Gains{gain(rng), gain(rng), gain(rng)}};
    const KinematicState<double> k = to_kinematic(x);
    const Inputs a = vnhc_closed_form(k, c);
    double cond = 0;
    const Inputs b = vnhc_generic(k, c, &cond);
    const double scale = 1.0 + std::abs(a.f) + a.tau.norm();
    worst = std::max({worst, std::abs(a.f - b.f) / scale, (a.tau - b.tau).norm() / scale});
    EXPECT_EQ(b.tau.x(), 0.0);
    const double cond_closed = evaluate_metrics(k, vp, task).cond;
    worst_cond = std::max(worst_cond, std::abs(cond - cond_closed) / cond_closed);
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_LT(worst_cond, 1e-12);
}

// Central finite differences of mu along the closed-loop vector field, as an independent
// check of the AutoDiff derivatives: mu'(x; u) must equal G + A u.
TEST(GenericSolver, GAndAMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  const VehicleParams vp;
  const Task task;
  const PointingAltitudeTask t{task};
  for (int i = 0; i < 50; ++i) {
    const KinematicState<double> x = to_kinematic(test::random_regular_state(rng, task));
    const auto s = solve_virtual_constraint(t, x, vp, Vec3::Zero());
    const Vec3 u(7.0, -0.4, 0.9);  // arbitrary (f, tau2, tau3)
    const auto d = vector_field<double>(x, vp, u(0), Vec3(0, u(1), u(2)));
    const auto shifted = [&](double h) {
      return KinematicState<double>{x.p + h * d.p, x.v + h * d.v, x.R + h * d.R, x.omega + h * d.omega};
    };
    const double h = 1e-6;
    const Vec3 fd = (t.residuals(shifted(h)) - t.residuals(shifted(-h))) / (2 * h);
    EXPECT_LT((fd - (s.G + s.A * u)).norm(), 1e-6 * (1 + fd.norm())) << "state " << i;
  }
}

TEST(GenericSolver, ReportsLossOfTransversalityWhenTheThrustAxisIsHorizontal) {
  const VehicleParams vp;
  const Task task;
  KinematicState<double> x{Vec3(1, 0, 0.58), Vec3(0, 1, 0), Mat3::Identity(), Vec3::Zero()};
  // b3 = e1 horizontal (90 deg about e2, written exactly so that e3'b3 is exactly 0).
  x.R << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  const auto s = solve_virtual_constraint(PointingAltitudeTask{task}, x, vp, Vec3::Zero());
  EXPECT_FALSE(s.solvable());
  EXPECT_TRUE(std::isinf(s.cond));
  // No silent zero thrust: unsolvable means NaN inputs, which the Simulation refuses to fly.
  EXPECT_TRUE(std::isnan(s.u.f) && std::isnan(s.u.tau.y()) && std::isnan(s.u.tau.z()));
  // Near the singularity the condition number blows up like 1/|s3|.
  x.R = Eigen::AngleAxisd(M_PI / 2 - 1e-4, Vec3::UnitY()).toRotationMatrix();
  const auto near = solve_virtual_constraint(PointingAltitudeTask{task}, x, vp, Vec3::Zero());
  EXPECT_TRUE(near.solvable());
  EXPECT_GT(near.cond, 1e4);
}

// The solvability decision is scale-free: a vehicle in tiny units is as solvable as the paper's.
TEST(GenericSolver, SolvabilityDoesNotDependOnUnits) {
  VehicleParams tiny;
  tiny.mass = 1e-110;
  tiny.inertia = Vec3(1e-110, 1e-110, 3e-110);
  const Task task;
  std::mt19937_64 rng(11);
  const KinematicState<double> x = to_kinematic(test::random_regular_state(rng, task));
  const LawContext c{tiny, task, Gains{1, 2, 3}};
  double cond = 0;
  const Inputs g = vnhc_generic(x, c, &cond);
  const Inputs closed = vnhc_closed_form(x, c);
  ASSERT_TRUE(std::isfinite(cond));
  EXPECT_NEAR(g.f / closed.f, 1.0, 1e-12);
  EXPECT_NEAR(g.tau.y() / closed.tau.y(), 1.0, 1e-10);
  EXPECT_NEAR(g.tau.z() / closed.tau.z(), 1.0, 1e-10);
}

// A second task written only against the solver's interface: hold altitude and stop all
// rotation, with all four inputs. mu = (e3'v, Omega), so mu' = -k mu is easy to check exactly.
struct AltitudeAndRateHold {
  static constexpr int kResiduals = 4;
  static constexpr std::array<InputChannel, 4> kInputs = {InputChannel::Thrust, InputChannel::Tau1,
                                                          InputChannel::Tau2, InputChannel::Tau3};
  template <class S>
  Eigen::Matrix<S, 4, 1> residuals(const KinematicState<S>& x) const {
    return {x.v.z(), x.omega.x(), x.omega.y(), x.omega.z()};
  }
};

TEST(GenericSolver, ServesAnotherTaskWithoutChanges) {
  const VehicleParams vp;
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20; ++i) {
    const KinematicState<double> x = to_kinematic(test::random_regular_state(rng, Task{}));
    const Eigen::Vector4d k(1.0, 2.0, 3.0, 4.0);
    const auto s = solve_virtual_constraint(AltitudeAndRateHold{}, x, vp, k);
    ASSERT_TRUE(s.solvable());
    const auto d = vector_field<double>(x, vp, s.u.f, s.u.tau);
    const Eigen::Vector4d mu_dot(d.v.z(), d.omega.x(), d.omega.y(), d.omega.z());
    EXPECT_LT((mu_dot + k.cwiseProduct(s.mu)).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace sightline
