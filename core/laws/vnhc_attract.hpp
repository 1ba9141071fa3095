// vnhc-attract in closed form: the one source that the scalar path (vnhc_attract_closed_form,
// core/laws/laws.cpp), the fleet's tiles (core/batch/fleet.cpp) and vnhc-station's inner loop in
// a tile fly. vnhc_attract() (AttractivePointingTask through the Sec. II.C solver) stays the
// independent check of it (tests/core/flight_laws_test.cpp, to 1e-13).
//
// The residuals mu = y' + lambda y (core/laws/pointing_task.hpp) are linear in v and Omega, so
// A's columns are their gradients along the input directions (b3/m for thrust, e_i/J_i for
// tau_i); in natural units (f/m, tau_i/J_i), with c_i = b_i . p_hat and s_i = e3 . b_i, rows
// (z, yaw, pitch, roll):
//   S = [[s3, 0, 0, 0], [-c2 c3/rho, c3, 0, -c1], [-(1 - c3^2)/rho, c2, -c1, 0], [0, s3, 0, -s1]]
// G = mu' along the drift comes from forward-mode differentiation of mu. S z = -G - k mu is
// solved by substitution (z0 from row z; z1, z3 from rows yaw and roll; z2 from pitch), and the
// solver's own regularity test (cond_1(S) finite and at most 1/epsilon, else NaN inputs) is kept.
//
// vnhc-station adds (Station) the estimated force per unit mass a_est to the drift's v', and
// subtracts its roll command's terms from the roll residual (d_mu) and its rate (d_rate).
#pragma once

#include <cfloat>

#include "core/vehicle/values.hpp"

namespace sightline::law {

using kin::Body, kin::Rot, kin::V3, kin::Wrench;

// A value and its derivative along the drift (the vector field with zero inputs): forward-mode
// differentiation with one tangent, in plain scalars so a loop of them vectorises.
template <class S>
struct Dual {
  S v, d;
};
template <class S>
inline Dual<S> operator+(Dual<S> a, Dual<S> b) { return {a.v + b.v, a.d + b.d}; }
template <class S>
inline Dual<S> operator-(Dual<S> a, Dual<S> b) { return {a.v - b.v, a.d - b.d}; }
template <class S>
inline Dual<S> operator*(Dual<S> a, Dual<S> b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
template <class S>
inline Dual<S> operator*(S k, Dual<S> a) { return {k * a.v, k * a.d}; }
template <class S>
inline Dual<S> inverse(Dual<S> a) {
  const S i = S(1) / a.v;
  return {i, -a.d * i * i};
}
template <class S>
inline Dual<S> sqrt(Dual<S> a) {
  using std::sqrt;
  const S r = sqrt(a.v);
  return {r, a.d / (S(2) * r)};
}
template <class S>
inline Dual<S> dot3(Dual<S> a0, Dual<S> a1, Dual<S> a2, Dual<S> b0, Dual<S> b1, Dual<S> b2) {
  return a0 * b0 + a1 * b1 + a2 * b2;
}

// What the law believes of the vehicle (law_vehicle()), the task and the gains.
template <class S>
struct AttractParams {
  S mass, gravity, j1, j2, j3;
  S tx, ty, tz, altitude;
  S k_z, k_yaw, k_pitch, k_roll;
  S lambda_z, lambda_yaw, lambda_pitch, lambda_roll;
};

inline AttractParams<double> attract_params(const VehicleParams& vp, const Task& task, const Gains& g) {
  return {vp.mass,      vp.gravity, vp.inertia.x(), vp.inertia.y(), vp.inertia.z(), task.target.x(),
          task.target.y(), task.target.z(), task.altitude, g.k_z, g.k_yaw, g.k_pitch, g.k_roll,
          g.lambda_z,   g.lambda_yaw, g.lambda_pitch, g.lambda_roll};
}

// vnhc-station's additions (zero for vnhc-attract).
template <class S>
struct StationTerms {
  S ax, ay, az, d_mu, d_rate;
};

template <bool Station, class S>
[[gnu::always_inline]] inline Wrench<S> attract_wrench(const Body<S>& x, const Rot<S>& R, const AttractParams<S>& P,
                                                       const StationTerms<S>& st) {
  using std::abs;
  using std::sqrt;
  using D = Dual<S>;
  const S m = P.mass, g = P.gravity;
  const S J1 = P.j1, J2 = P.j2, J3 = P.j3;
  const S w1 = x.wx, w2 = x.wy, w3 = x.wz;
  // The state with its drift: p' = v, v' = -g e3, R' = R hat(Omega), J Omega' = -Omega x J Omega.
  const D px{x.px, x.vx}, py{x.py, x.vy}, pz{x.pz, x.vz};
  const D vx{x.vx, Station ? S(0) + st.ax : S(0)}, vy{x.vy, Station ? S(0) + st.ay : S(0)};
  const D vz{x.vz, Station ? -g + st.az : -g};
  // Columns b_i of R and b_i' = R (Omega x e_i): b1' = w3 b2 - w2 b3, b2' = w1 b3 - w3 b1, b3' = w2 b1 - w1 b2.
  const D b1x{R.r00, w3 * R.r01 - w2 * R.r02}, b1y{R.r10, w3 * R.r11 - w2 * R.r12}, b1z{R.r20, w3 * R.r21 - w2 * R.r22};
  const D b2x{R.r01, w1 * R.r02 - w3 * R.r00}, b2y{R.r11, w1 * R.r12 - w3 * R.r10}, b2z{R.r21, w1 * R.r22 - w3 * R.r20};
  const D b3x{R.r02, w2 * R.r00 - w1 * R.r01}, b3y{R.r12, w2 * R.r10 - w1 * R.r11}, b3z{R.r22, w2 * R.r20 - w1 * R.r21};
  const D o1{w1, -(w2 * (J3 * w3) - w3 * (J2 * w2)) / J1};
  const D o2{w2, -(w3 * (J1 * w1) - w1 * (J3 * w3)) / J2};
  const D o3{w3, -(w1 * (J2 * w2) - w2 * (J1 * w1)) / J3};

  const D dx = px - D{P.tx, S(0)}, dy = py - D{P.ty, S(0)}, dz = pz - D{P.tz, S(0)};
  const D inv_rho = inverse(sqrt(dot3(dx, dy, dz, dx, dy, dz)));
  const D hx = dx * inv_rho, hy = dy * inv_rho, hz = dz * inv_rho;  // p_hat
  const D hv = dot3(hx, hy, hz, vx, vy, vz);
  const D hdx = (vx - hx * hv) * inv_rho, hdy = (vy - hy * hv) * inv_rho, hdz = (vz - hz * hv) * inv_rho;
  const D c1 = dot3(b1x, b1y, b1z, hx, hy, hz), c2 = dot3(b2x, b2y, b2z, hx, hy, hz);
  const D c3 = dot3(b3x, b3y, b3z, hx, hy, hz);
  const D mu_z = vz + P.lambda_z * (pz - D{P.altitude, S(0)});
  const D mu_yaw = (o1 * c3 - o3 * c1) + dot3(b2x, b2y, b2z, hdx, hdy, hdz) + P.lambda_yaw * c2;
  const D mu_pitch = (o1 * c2 - o2 * c1) - dot3(b3x, b3y, b3z, hdx, hdy, hdz) - P.lambda_pitch * c3;
  D mu_roll = (o1 * b3z - o3 * b1z) + P.lambda_roll * b2z;
  if constexpr (Station) mu_roll = {mu_roll.v - st.d_mu, mu_roll.d - st.d_rate};

  // S in natural units and its inverse by the same substitution, for cond_1(S).
  const S C1 = c1.v, C2 = c2.v, C3 = c3.v, s1 = R.r20, s3 = R.r22, ir = inv_rho.v;
  const S alpha = C2 * C3 * ir, beta = (S(1) - C3 * C3) * ir;  // -S(1,0), -S(2,0)
  const S i3 = S(1) / s3, iD = S(1) / (C1 * s3 - C3 * s1), i1 = S(1) / C1;
  // max(a, b) in arithmetic: a select feeding a product stops GCC 12 vectorising the fleet's
  // loop. It rounds, but only decides cond against 1/epsilon; NaN and inf propagate to an
  // unsolvable S.
  const auto max2 = [](S a, S b) { return S(0.5) * ((a + b) + abs(a - b)); };
  const auto max4 = [&](S a, S b, S c, S d) { return max2(max2(a, b), max2(c, d)); };
  const S norm_s = max4(abs(s3) + abs(alpha) + abs(beta), abs(C3) + abs(C2) + abs(s3), abs(C1), abs(C1) + abs(s1));
  // Columns of S^-1: S^-1 e_j.
  const S e0z1 = -s1 * alpha * i3 * iD, e0z3 = -s3 * alpha * i3 * iD, e0z2 = (C2 * e0z1 - beta * i3) * i1;
  const S e1z1 = -s1 * iD, e1z3 = -s3 * iD, e1z2 = C2 * e1z1 * i1;
  const S e3z1 = C1 * iD, e3z3 = C3 * iD, e3z2 = C2 * e3z1 * i1;
  const S norm_inv = max4(abs(i3) + abs(e0z1) + abs(e0z2) + abs(e0z3), abs(e1z1) + abs(e1z2) + abs(e1z3), abs(i1),
                          abs(e3z1) + abs(e3z2) + abs(e3z3));
  // 0 if cond <= 1/epsilon, else NaN (cond NaN or inf too): added to each input, as a branch-free
  // form of the solver's NaN inputs on an unsolvable S.
  const S unsolvable = S(0) * sqrt(S(1) / S(DBL_EPSILON) - norm_s * norm_inv);

  // S z = r, r = -G - k mu
  const S r0 = -mu_z.d - P.k_z * mu_z.v, r1 = -mu_yaw.d - P.k_yaw * mu_yaw.v;
  const S r2 = -mu_pitch.d - P.k_pitch * mu_pitch.v, r3 = -mu_roll.d - P.k_roll * mu_roll.v;
  const S z0 = r0 * i3;
  const S a = r1 + alpha * z0, c = r2 + beta * z0;
  const S z1 = (C1 * r3 - s1 * a) * iD, z3 = (C3 * r3 - s3 * a) * iD;
  const S z2 = (C2 * z1 - c) * i1;
  return {m * z0 + unsolvable, J1 * z1 + unsolvable, J2 * z2 + unsolvable, J3 * z3 + unsolvable};
}

}  // namespace sightline::law
