// vnhc (the paper's law) and vnhc-level in closed form: the one source that both the scalar
// path (vnhc_closed_form, vnhc_level_closed_form in core/laws/laws.cpp) and the fleet's tiles
// (core/batch/fleet.cpp) fly. The generic solver (vnhc-generic, vnhc-level-generic) stays the
// independent check of these formulas (tests/core/generic_solver_test.cpp, flight_laws_test.cpp).
//
// Derivation (v_i = b_i'v, s_i = e3'b_i, rho = |p - p*|, rho' = p_hat'v, b_i' = (R Omega) x b_i):
//   v2' = Omega1 v3 - Omega3 v1 - g s2
//   v3' = Omega2 v1 - Omega1 v2 + f/m - g s3
//   J2 Omega2' = tau2 - (J1 - J3) Omega1 Omega3,  J3 Omega3' = tau3 - (J2 - J1) Omega1 Omega2
//   mu_z'     = f s3 / m - g
//   mu_yaw'   = Omega3' + v2'/rho - v2 rho'/rho^2
//   mu_pitch' = Omega2' - v3'/rho + v3 rho'/rho^2
// Setting each to -k mu and solving for (f, tau2, tau3) gives the law below. The paper's
// printed torques have the opposite sign on every 1/rho term (they hold b1 = +p_hat).
//
// vnhc-level adds tau1 from the roll residual mu_roll = s2' + lambda_roll s2
// (core/laws/pointing_task.hpp). The paper's three residuals do not involve tau1 (their rows of
// A have a zero tau1 column), so (f, tau2, tau3) are the paper's; then, with s_i' = e3'b_i',
//   s1' = Omega3 s2 - Omega2 s3,  s2' = Omega1 s3 - Omega3 s1,  s3' = Omega2 s1 - Omega1 s2,
//   mu_roll' = Omega1' s3 + Omega1 s3' - Omega3' s1 - Omega3 s1' + lambda_roll s2'
// with J1 Omega1' = tau1 - (J3 - J2) Omega2 Omega3 and Omega3' from the tau3 just found.
// Setting mu_roll' = -k_roll mu_roll gives tau1 (s3 != 0 on the regular set).
#pragma once

#include "core/laws/pointing_task.hpp"
#include "core/vehicle/values.hpp"

namespace sightline::law {

using kin::Body, kin::Rot, kin::V3, kin::Wrench;

// What the law believes of the vehicle (law_vehicle()), the task and the gains.
template <class S>
struct VnhcParams {
  S mass, gravity, j1, j2, j3;
  S tx, ty, tz;  // the target
  S k_z, k_yaw, k_pitch, k_roll, lambda_roll;
};

inline VnhcParams<double> vnhc_params(const VehicleParams& vp, const Task& task, const Gains& g) {
  return {vp.mass,     vp.gravity,    vp.inertia.x(), vp.inertia.y(), vp.inertia.z(), task.target.x(),
          task.target.y(), task.target.z(), g.k_z,     g.k_yaw,        g.k_pitch,      g.k_roll,
          g.lambda_roll};
}

// Level: vnhc-level (tau1 from the roll residual); otherwise the paper's tau1 = 0.
template <bool Level, class S>
[[gnu::always_inline]] inline Wrench<S> vnhc_wrench(const Body<S>& x, const Rot<S>& R, const VnhcParams<S>& P) {
  const S m = P.mass, g = P.gravity;
  const S J1 = P.j1, J2 = P.j2, J3 = P.j3;
  const PointingResiduals<S> pr = pointing_residuals(x, R, P.tx, P.ty, P.tz);
  const S inv_rho = S(1) / pr.rho;  // one division, reused below
  const S rho_dot_over_rho2 = (pr.dx * x.vx + pr.dy * x.vy + pr.dz * x.vz) * inv_rho * inv_rho * inv_rho;  // rho'/rho^2
  const S v1 = pr.v1, v2 = pr.v2, v3 = pr.v3;
  const S s2 = R.r21, s3 = R.r22;
  const S w1 = x.wx, w2 = x.wy, w3 = x.wz;
  const S mu_z = pr.mu_z, mu_yaw = pr.mu_yaw, mu_pitch = pr.mu_pitch;
  Wrench<S> u;
  u.f = m * (g - P.k_z * mu_z) / s3;
  u.t1 = S(0);
  u.t2 = (J1 - J3) * w1 * w3 +
         J2 * (-P.k_pitch * mu_pitch + (w2 * v1 - w1 * v2 + u.f / m - g * s3) * inv_rho - v3 * rho_dot_over_rho2);
  u.t3 = (J2 - J1) * w1 * w2 +
         J3 * (-P.k_yaw * mu_yaw - (w1 * v3 - w3 * v1 - g * s2) * inv_rho + v2 * rho_dot_over_rho2);
  if constexpr (Level) {  // mu_roll' = -k_roll mu_roll solved for tau1
    const S s1 = R.r20;
    const S s1_dot = w3 * s2 - w2 * s3, s2_dot = w1 * s3 - w3 * s1, s3_dot = w2 * s1 - w1 * s2;
    const S w3_dot = (u.t3 - (J2 - J1) * w1 * w2) / J3;
    const S mu_roll = s2_dot + P.lambda_roll * s2;
    const S w1_dot = (-P.k_roll * mu_roll - w1 * s3_dot + w3_dot * s1 + w3 * s1_dot - P.lambda_roll * s2_dot) / s3;
    u.t1 = J1 * w1_dot + (J3 - J2) * w2 * w3;
  }
  return u;
}

}  // namespace sightline::law
