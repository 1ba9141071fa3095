// Geometric tracking on SE(3) (T. Lee, M. Leok, N. H. McClamroch, "Geometric tracking control
// of a quadrotor UAV on SE(3)", CDC 2010), written for e3 up and with gains per unit mass and
// inertia. It tracks the orbit reference as a position trajectory and takes the line of sight
// l = -p_hat as the desired heading b1d:
//   A   = -k_position e_x - k_velocity e_v + g e3 + a_d         (e_x = p - p_d, e_v = v - v_d)
//   f   = m A'b3,   b3d = A/|A|,   b2d = b3d x l / |b3d x l|,   b1c = b2d x b3d
//   e_R = vee(R_d'R - R'R_d)/2,    e_Omega = Omega - R'R_d Omega_d
//   tau = J (-k_attitude e_R - k_rate e_Omega) + Omega x J Omega
//         - J (hat(Omega) R'R_d Omega_d - R'R_d Omega_d')
// Omega_d and Omega_d' are exact: R_d is differentiated twice in time through its
// construction, with the vehicle's own acceleration and jerk under this law (the law does
// not see a disturbance). On the nominal orbit the tilt that makes the centripetal force equals
// the line-of-sight depression, so b3d is normal to l and b1 lands exactly on the target.
#pragma once

#include "core/vehicle/values.hpp"
#include "core/vehicle/model.hpp"

namespace sightline {

// A point of the reference and its first four time derivatives.
struct ReferencePoint {
  Vec3 p, v, a, jerk, snap;
};
ReferencePoint orbit_reference_at(const OrbitReference& r, const Task& task, double t);

// The reference that starts where the scenario's initial state is: radius and phase of its
// horizontal offset from the target, rate from its tangential speed.
OrbitReference orbit_reference_through(const State& x0, const Task& task);

// The desired attitude and its body rates; for tests and the GUI.
struct AttitudeReference {
  Mat3 R;
  Vec3 omega, omega_dot;
};

Inputs lee_se3(const KinematicState<double>& x, const VehicleParams& vp, const Task& task,
               const Gains& g, const OrbitReference& ref, double t,
               AttitudeReference* desired = nullptr);

namespace law {

using kin::Body, kin::Rot, kin::V3, kin::Wrench;

// The law itself, written once for the scalar path (lee_se3 above) and the fleet's tiles
// (core/batch/fleet.cpp): what it believes of the vehicle, the task, the gains and the orbit.
template <class S>
struct LeeParams {
  S mass, gravity, j1, j2, j3;
  S tx, ty, tz, altitude;
  S k_position, k_velocity, k_attitude, k_rate;
  S radius, rate;  // the orbit (OrbitReference); its angle's cos and sin come with each call
};

// A vector and its first two time derivatives.
template <class S>
struct Jet3 {
  V3<S> x, d1, d2;
};
template <class S>
[[gnu::always_inline]] inline Jet3<S> normalized(const Jet3<S>& j) {
  using std::sqrt;
  const S n = sqrt(dot(j.x, j.x));
  const V3<S> u = j.x / n;
  const S n_dot = dot(u, j.d1);
  const V3<S> u_dot = (j.d1 - n_dot * u) / n;
  const S n_ddot = dot(u_dot, j.d1) + dot(u, j.d2);
  const V3<S> u_ddot = (j.d2 - (S(2) * n_dot) * u_dot - n_ddot * u) / n;
  Jet3<S> out;  // member by member: GCC keeps scalars of it in registers, not an aggregate copy
  out.x.x = u.x, out.x.y = u.y, out.x.z = u.z;
  out.d1.x = u_dot.x, out.d1.y = u_dot.y, out.d1.z = u_dot.z;
  out.d2.x = u_ddot.x, out.d2.y = u_ddot.y, out.d2.z = u_ddot.z;
  return out;
}
template <class S>
[[gnu::always_inline]] inline Jet3<S> cross(const Jet3<S>& a, const Jet3<S>& b) {
  return {cross(a.x, b.x), cross(a.d1, b.x) + cross(a.x, b.d1),
          cross(a.d2, b.x) + S(2) * cross(a.d1, b.d1) + cross(a.x, b.d2)};
}

// The desired frame's columns b1d, b2d, b3d, its rate wd and wd' (lee_se3's AttitudeReference).
template <class S>
struct LeeDesired {
  V3<S> b1d, b2d, b3d, wd, wd_dot;
};

// c, s: cos and sin of the orbit's angle phase + rate t at this instant.
template <class S>
[[gnu::always_inline]] inline Wrench<S> lee_wrench(const Body<S>& x, const Rot<S>& R, const LeeParams<S>& P, S c, S s,
                                                   LeeDesired<S>* desired = nullptr) {
  const S m = P.mass, g = P.gravity;
  const S kp = P.k_position, kv = P.k_velocity, ka = P.k_attitude, kr = P.k_rate;
  const V3<S> p{x.px, x.py, x.pz}, v{x.vx, x.vy, x.vz}, w{x.wx, x.wy, x.wz};
  const V3<S> e3{S(0), S(0), S(1)};
  const V3<S> b3{R.r02, R.r12, R.r22};
  // The reference point and its derivatives (orbit_reference_at).
  const S radius = P.radius, rate = P.rate;
  const V3<S> e{c, s, S(0)}, n{-s, c, S(0)};
  const V3<S> centre{P.tx, P.ty, P.altitude};
  const V3<S> rp = centre + radius * e, rv = (radius * rate) * n, ra = (-radius * rate * rate) * e;
  const V3<S> rjerk = (-radius * rate * rate * rate) * n, rsnap = (radius * rate * rate * rate * rate) * e;

  // Thrust direction and magnitude.
  const V3<S> e_x = p - rp, e_v = v - rv;
  Jet3<S> A;
  A.x = ((-kp) * e_x - kv * e_v + g * e3) + ra;
  Wrench<S> u;
  u.f = m * dot(A.x, b3);
  // Its derivatives along the closed loop: the vehicle's acceleration and jerk under f.
  const V3<S> wxe3 = cross(w, e3);
  const V3<S> b3_dot{R.r00 * wxe3.x + R.r01 * wxe3.y + R.r02 * wxe3.z, R.r10 * wxe3.x + R.r11 * wxe3.y + R.r12 * wxe3.z,
                     R.r20 * wxe3.x + R.r21 * wxe3.y + R.r22 * wxe3.z};
  const V3<S> acc = (u.f / m) * b3 - g * e3;
  A.d1 = ((-kp) * e_v - kv * (acc - ra)) + rjerk;
  const S f_dot_over_m = dot(A.d1, b3) + dot(A.x, b3_dot);
  const V3<S> jerk = f_dot_over_m * b3 + (u.f / m) * b3_dot;
  A.d2 = ((-kp) * (acc - ra) - kv * (jerk - rjerk)) + rsnap;

  // Desired frame: b3d along A, b1d the line of sight projected normal to b3d.
  const V3<S> target{P.tx, P.ty, P.tz};
  const Jet3<S> b3d = normalized(A);
  const Jet3<S> los = normalized(Jet3<S>{target - p, -v, -acc});
  const Jet3<S> b2d = normalized(cross(b3d, los));
  const Jet3<S> b1d = cross(b2d, b3d);
  // wd = vee(Rd' Rd'), wd' = vee(Rd' (Rd'' - Rd' hat(wd))), Rd = [b1d b2d b3d]
  const V3<S> wd{dot(b3d.x, b2d.d1), dot(b1d.x, b3d.d1), dot(b2d.x, b1d.d1)};
  const V3<S> m0 = b1d.d2 - (wd.z * b2d.d1 - wd.y * b3d.d1);  // columns of Rd'' - Rd' hat(wd)
  const V3<S> m1 = b2d.d2 - (wd.x * b3d.d1 - wd.z * b1d.d1);
  const V3<S> m2 = b3d.d2 - (wd.y * b1d.d1 - wd.x * b2d.d1);
  const V3<S> wd_dot{dot(b3d.x, m1), dot(b1d.x, m2), dot(b2d.x, m0)};
  // R'Rd, column by column: (R'Rd)(i, j) = b_i . bd_j
  const V3<S> r0{R.r00, R.r10, R.r20}, r1{R.r01, R.r11, R.r21}, r2{R.r02, R.r12, R.r22};
  const V3<S> q1 = wd.x * b1d.x + wd.y * b2d.x + wd.z * b3d.x;  // Rd wd, then R' of it
  const V3<S> q2 = wd_dot.x * b1d.x + wd_dot.y * b2d.x + wd_dot.z * b3d.x;
  const V3<S> e_R = S(0.5) * V3<S>{dot(r1, b3d.x) - dot(r2, b2d.x), dot(r2, b1d.x) - dot(r0, b3d.x),
                                   dot(r0, b2d.x) - dot(r1, b1d.x)};  // vee(R_d'R - R'R_d) / 2
  const V3<S> RtRd_wd{dot(r0, q1), dot(r1, q1), dot(r2, q1)};
  const V3<S> e_w = w - RtRd_wd;
  // hat(Omega) R'Rd wd - R'Rd wd'
  const V3<S> feedforward = cross(w, RtRd_wd) - V3<S>{dot(r0, q2), dot(r1, q2), dot(r2, q2)};
  const V3<S> J{P.j1, P.j2, P.j3};
  const V3<S> tau = times(J, (-ka) * e_R - kr * e_w - feedforward) + cross(w, times(J, w));
  u.t1 = tau.x, u.t2 = tau.y, u.t3 = tau.z;
  if (desired) *desired = {b1d.x, b2d.x, b3d.x, wd, wd_dot};
  return u;
}

}  // namespace law
}  // namespace sightline
