// The small value types the laws and the plant are written over: one vehicle's kinematic state
// as its laws read it, the rotation, a 3-vector and the wrench a law asks for. Plain members of
// one scalar type S, so that the same function runs in the scalar path (S = double, from Eigen's
// types) and inside the fleet's lane loops (S = double per lane, which GCC vectorises across
// vehicles), and every lane rounds exactly as the scalar path does.
#pragma once

#include <cmath>

#include "core/vehicle/model.hpp"

namespace sightline::kin {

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

// A 3-vector (products and sums written out, so a loop of them vectorises across vehicles).
template <class S>
struct V3 {
  S x, y, z;
};
template <class S>
inline V3<S> operator+(const V3<S>& a, const V3<S>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class S>
inline V3<S> operator-(const V3<S>& a, const V3<S>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class S>
inline V3<S> operator-(const V3<S>& a) { return {-a.x, -a.y, -a.z}; }
template <class S>
inline V3<S> operator*(S k, const V3<S>& a) { return {k * a.x, k * a.y, k * a.z}; }
template <class S>
inline V3<S> operator/(const V3<S>& a, S k) { return {a.x / k, a.y / k, a.z / k}; }
template <class S>
inline S dot(const V3<S>& a, const V3<S>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class S>
inline V3<S> cross(const V3<S>& a, const V3<S>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class S>
inline V3<S> times(const V3<S>& a, const V3<S>& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }  // cwiseProduct

// R E, summed as Eigen's 3 x 3 product sums it: rows 0 and 1 in a packet, left to right; row 2
// on its own, the last two terms first (what the law sees of a rotation through an attitude
// error E: the scalar path's seen_at and the fleet's noisy lanes).
template <class S>
[[gnu::always_inline]] inline Rot<S> times(const Rot<S>& R, const Rot<S>& E) {
  const auto row01 = [](S a0, S a1, S a2, S b0, S b1, S b2) { return (a0 * b0 + a1 * b1) + a2 * b2; };
  const auto row2 = [](S a0, S a1, S a2, S b0, S b1, S b2) { return a0 * b0 + (a1 * b1 + a2 * b2); };
  return {row01(R.r00, R.r01, R.r02, E.r00, E.r10, E.r20), row01(R.r00, R.r01, R.r02, E.r01, E.r11, E.r21),
          row01(R.r00, R.r01, R.r02, E.r02, E.r12, E.r22), row01(R.r10, R.r11, R.r12, E.r00, E.r10, E.r20),
          row01(R.r10, R.r11, R.r12, E.r01, E.r11, E.r21), row01(R.r10, R.r11, R.r12, E.r02, E.r12, E.r22),
          row2(R.r20, R.r21, R.r22, E.r00, E.r10, E.r20),  row2(R.r20, R.r21, R.r22, E.r01, E.r11, E.r21),
          row2(R.r20, R.r21, R.r22, E.r02, E.r12, E.r22)};
}

// From and to the scalar path's Eigen types.
inline Body<double> body_of(const KinematicState<double>& x) {
  return {x.p.x(), x.p.y(), x.p.z(), x.v.x(), x.v.y(), x.v.z(), x.omega.x(), x.omega.y(), x.omega.z()};
}
inline Rot<double> rot_of(const Mat3& R) {
  return {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)};
}
inline Mat3 mat_of(const Rot<double>& R) {
  Mat3 m;
  m << R.r00, R.r01, R.r02, R.r10, R.r11, R.r12, R.r20, R.r21, R.r22;
  return m;
}
// R E of two Eigen rotations, through times() above.
inline Mat3 times(const Mat3& R, const Mat3& E) { return mat_of(times(rot_of(R), rot_of(E))); }
inline Vec3 vec_of(const V3<double>& a) { return {a.x, a.y, a.z}; }
inline Inputs inputs_of(const Wrench<double>& u) { return {u.f, Vec3(u.t1, u.t2, u.t3)}; }

}  // namespace sightline::kin
