// The rigid body's vector field on the 13 components the integrators carry, written once for
// the scalar path (detail::plant_derivative and rk4_step in core/vehicle/integrator.hpp) and the
// fleet's lane loops (core/batch/fleet.cpp), over plain members of one scalar type. The order of
// every sum is Eigen's (two-wide packets where Eigen vectorises), which the scalar path used to
// get from Eigen itself; a tile lane rounds as it does.
#pragma once

#include <cmath>

#include "core/vehicle/values.hpp"

namespace sightline::plant {

using kin::Rot;
using kin::Wrench;

// p, v (world), the attitude quaternion q = (w, x, y, z), not necessarily of unit norm at an RK4
// stage, and Omega (body); also their time derivatives.
template <class S>
struct Rigid {
  S px, py, pz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz;
};

// The airframe the plant integrates (the true vehicle, not what a law believes).
template <class S>
struct Airframe {
  S mass, gravity, j1, j2, j3;
};

// Eigen's squaredNorm of (x, y, z, w) in two-wide packets: (x^2 + z^2) + (y^2 + w^2).
template <class S>
inline S quat_squared_norm(const Rigid<S>& s) {
  return (s.qx * s.qx + s.qz * s.qz) + (s.qy * s.qy + s.qw * s.qw);
}

// R of the normalised quaternion (Quaternion::normalized().toRotationMatrix()).
template <class S>
[[gnu::always_inline]] inline Rot<S> rotation(const Rigid<S>& s) {
  using std::sqrt;
  const S n = sqrt(quat_squared_norm(s));
  const S qw = s.qw / n, qx = s.qx / n, qy = s.qy / n, qz = s.qz / n;
  const S tx = S(2) * qx, ty = S(2) * qy, tz = S(2) * qz;
  const S twx = tx * qw, twy = ty * qw, twz = tz * qw;
  const S txx = tx * qx, txy = ty * qx, txz = tz * qx;
  const S tyy = ty * qy, tyz = tz * qy, tzz = tz * qz;
  return {S(1) - (tyy + tzz), txy - twz, txz + twy, txy + twz, S(1) - (txx + tzz),
          tyz - twx,          txz - twy, tyz + twx, S(1) - (txx + tyy)};
}

// x' for the wrench u the airframe feels and a world-frame force (fx, fy, fz) it does not see:
//   p' = v,  m v' = f b3 - m g e3 + force,  q' = q (x) (0, Omega) / 2,  J Omega' = tau - Omega x J Omega.
template <class S>
[[gnu::always_inline]] inline Rigid<S> derivative(const Rigid<S>& x, const Rot<S>& R, const Wrench<S>& u, S fx, S fy,
                                                  S fz, const Airframe<S>& P) {
  const S m = P.mass;
  const S fm = u.f / m;
  Rigid<S> d;
  d.px = x.vx, d.py = x.vy, d.pz = x.vz;
  d.vx = (R.r02 * fm - S(0)) + fx / m;
  d.vy = (R.r12 * fm - S(0)) + fy / m;
  d.vz = (R.r22 * fm - P.gravity) + fz / m;
  // The quaternion product in the order of Eigen's two-wide one (Geometry_SIMD.h), with its
  // zero terms.
  const S w = x.qw, a = x.qx, b = x.qy, c = x.qz;
  const S o1 = x.wx, o2 = x.wy, o3 = x.wz;
  d.qw = S(0.5) * (-(b * o2) - (c * o3 + a * o1));
  d.qx = S(0.5) * ((w * o1 + b * o3) - c * o2);
  d.qy = S(0.5) * (w * o2 + (c * o1 - a * o3));
  d.qz = S(0.5) * ((w * o3 - b * o1) + a * o2);
  const S J1 = P.j1, J2 = P.j2, J3 = P.j3;
  const S h1 = J1 * o1, h2 = J2 * o2, h3 = J3 * o3;
  d.wx = (u.t1 - (o2 * h3 - o3 * h2)) / J1;
  d.wy = (u.t2 - (o3 * h1 - o1 * h3)) / J2;
  d.wz = (u.t3 - (o1 * h2 - o2 * h1)) / J3;
  return d;
}

}  // namespace sightline::plant
