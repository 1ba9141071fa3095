// The small value types a law is written over: one vehicle's kinematic state as its laws read
// it, the rotation, and the wrench a law asks for. Plain members of one scalar type S, so that
// the same law function runs in the scalar path (S = double, from Eigen's types) and inside the
// fleet's lane loops (S = double per lane, which GCC vectorises across vehicles), and every lane
// rounds exactly as the scalar path does. Always-inlined helpers: the lane loops vectorise only
// when no call is left in them.
#pragma once

#include <cmath>

#include "core/vehicle/model.hpp"

namespace sightline::law {

template <class S>
struct Body {  // p, v (world frame) and Omega (body frame)
  S px, py, pz, vx, vy, vz, wx, wy, wz;
};

template <class S>
struct Rot {  // R, body to world, row by row: r_ij = R(i, j)
  S r00, r01, r02, r10, r11, r12, r20, r21, r22;
};

template <class S>
struct Wrench {  // thrust along b3 and body torques
  S f, t1, t2, t3;
};

// From and to the scalar path's Eigen types.
inline Body<double> body_of(const KinematicState<double>& x) {
  return {x.p.x(), x.p.y(), x.p.z(), x.v.x(), x.v.y(), x.v.z(), x.omega.x(), x.omega.y(), x.omega.z()};
}
inline Rot<double> rot_of(const Mat3& R) {
  return {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
}
inline Inputs inputs_of(const Wrench<double>& u) { return {u.f, Vec3(u.t1, u.t2, u.t3)}; }

}  // namespace sightline::law
