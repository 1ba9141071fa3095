// The rotors' allocation, wrench and motor lag, written once for RotorSet (the scalar path,
// core/vehicle/actuators.cpp) and the fleet's lane loops (core/batch/fleet.cpp). The allocation's
// priorities are selects, not branches, so the lane loops vectorise; both paths compute the
// same operations in the same order.
#pragma once

#include <cmath>

#include "core/vehicle/values.hpp"

namespace sightline::plant {

using kin::Wrench;

// Four values, one per rotor, in plain scalars (an array indexed in a loop would reach the
// vectoriser as memory, and its selects as control flow).
template <class S>
struct Q4 {
  S a, b, c, d;
};
template <class S>
inline Q4<S> operator+(const Q4<S>& x, const Q4<S>& y) { return {x.a + y.a, x.b + y.b, x.c + y.c, x.d + y.d}; }
template <class S>
inline Q4<S> operator*(S k, const Q4<S>& x) { return {x.a * k, x.b * k, x.c * k, x.d * k}; }  // Eigen's vector * scalar
template <class S>
inline S pick(bool take, S a, S b) { return take ? a : b; }
template <class S>
inline S max_of(const Q4<S>& x) {  // Eigen's maxCoeff (exact for numbers, whatever the order)
  const S p = pick(x.a < x.b, x.b, x.a), q = pick(x.c < x.d, x.d, x.c);
  return pick(p < q, q, p);
}
template <class S>
inline S min_of(const Q4<S>& x) {
  const S p = pick(x.b < x.a, x.b, x.a), q = pick(x.d < x.c, x.d, x.c);
  return pick(q < p, q, p);
}

// A rotor set: mix (row r of [f; tau] = mix T, column i rotor i), the columns 1..3 of its
// inverse, the thrust range of one rotor, and (lagging motors) k_thrust and 1 / time_constant.
template <class S>
struct Rotors {
  Q4<S> mix0, mix1, mix2, mix3;  // the rows of mix
  Q4<S> unmix1, unmix2, unmix3;  // the columns of mix's inverse for tau1, tau2, tau3
  S t_min, t_max;
  S k_thrust, rate;
};

template <class S>
struct Allocation {
  Q4<S> thrust;
  bool saturated;
};

// The thrusts for command u: the tilt torques first (scaled down to fit the thrust range), then
// the share s of the yaw torque that still fits, then the collective thrust clamped. The
// layouts are symmetric (the inverse's first column is 1/4 each), so the torques can be fitted
// first and the collective after.
template <class S>
[[gnu::always_inline]] inline Allocation<S> allocate(const Wrench<S>& u, const Rotors<S>& P) {
  const S range = P.t_max - P.t_min;
  const Q4<S>& u1 = P.unmix1;
  const Q4<S>& u2 = P.unmix2;
  const Q4<S>& u3 = P.unmix3;
  Q4<S> tilt = {u1.a * u.t1 + u2.a * u.t2, u1.b * u.t1 + u2.b * u.t2, u1.c * u.t1 + u2.c * u.t2,
                u1.d * u.t1 + u2.d * u.t2};
  const S spread = max_of(tilt) - min_of(tilt);
  const bool tilt_saturated = spread > range;
  const Q4<S> shrunk = (range / spread) * tilt;
  tilt = {pick(tilt_saturated, shrunk.a, tilt.a), pick(tilt_saturated, shrunk.b, tilt.b),
          pick(tilt_saturated, shrunk.c, tilt.c), pick(tilt_saturated, shrunk.d, tilt.d)};
  const Q4<S> yaw = {u3.a * u.t3, u3.b * u.t3, u3.c * u.t3, u3.d * u.t3};
  // s = min over the pairs with yaw_i > yaw_j of (range - (tilt_i - tilt_j)) / (yaw_i - yaw_j),
  // pairs (i, then j) in order.
  S s = S(1);
  const auto fit = [&](S yi, S yj, S ti, S tj) {
    const S dy = yi - yj, share = (range - (ti - tj)) / dy;
    s = pick((dy > S(0)) & (share < s), share, s);
  };
  fit(yaw.a, yaw.b, tilt.a, tilt.b), fit(yaw.a, yaw.c, tilt.a, tilt.c), fit(yaw.a, yaw.d, tilt.a, tilt.d);
  fit(yaw.b, yaw.a, tilt.b, tilt.a), fit(yaw.b, yaw.c, tilt.b, tilt.c), fit(yaw.b, yaw.d, tilt.b, tilt.d);
  fit(yaw.c, yaw.a, tilt.c, tilt.a), fit(yaw.c, yaw.b, tilt.c, tilt.b), fit(yaw.c, yaw.d, tilt.c, tilt.d);
  fit(yaw.d, yaw.a, tilt.d, tilt.a), fit(yaw.d, yaw.b, tilt.d, tilt.b), fit(yaw.d, yaw.c, tilt.d, tilt.c);
  const bool yaw_saturated = s < S(1);
  s = pick(s < S(0), S(0), s);
  const Q4<S> torques = tilt + s * yaw;
  const S lo = P.t_min - min_of(torques), hi = P.t_max - max_of(torques);
  const S wanted = S(0.25) * u.f;
  const S collective = pick(wanted < lo, lo, pick(wanted > hi, hi, wanted));
  const Q4<S> all{collective, collective, collective, collective};
  return {torques + all, bool(tilt_saturated | yaw_saturated | (wanted < lo) | (wanted > hi))};
}

// [f; tau] = mix T, summed as Eigen's 4 x 4 product does.
template <class S>
[[gnu::always_inline]] inline Wrench<S> rotor_wrench(const Q4<S>& t, const Rotors<S>& P) {
  const auto row = [&](const Q4<S>& m) { return ((m.a * t.a + m.b * t.b) + m.c * t.c) + m.d * t.d; };
  return {row(P.mix0), row(P.mix1), row(P.mix2), row(P.mix3)};
}

// The speed a thrust needs (T = k_thrust w^2; a negative thrust asks for none).
template <class S>
inline S speed_of(S thrust, S k_thrust) {
  using std::sqrt;
  return sqrt(pick(thrust < S(0), S(0), thrust) / k_thrust);
}
template <class S>
inline Q4<S> speeds_of(const Q4<S>& t, S k) {
  return {speed_of(t.a, k), speed_of(t.b, k), speed_of(t.c, k), speed_of(t.d, k)};
}
template <class S>
inline Q4<S> thrusts_of(const Q4<S>& w, S k) {
  return {k * (w.a * w.a), k * (w.b * w.b), k * (w.c * w.c), k * (w.d * w.d)};
}

// Lagging motors: the speeds' rates toward the speeds the allocation of u needs, and the wrench
// the present speeds make.
template <class S>
[[gnu::always_inline]] inline Wrench<S> lagging_wrench(const Wrench<S>& u, const Rotors<S>& P, const Q4<S>& speed,
                                                       Q4<S>& speed_dot) {
  const Q4<S> need = speeds_of(allocate(u, P).thrust, P.k_thrust);
  speed_dot = {P.rate * (need.a - speed.a), P.rate * (need.b - speed.b), P.rate * (need.c - speed.c),
               P.rate * (need.d - speed.d)};
  return rotor_wrench(thrusts_of(speed, P.k_thrust), P);
}

}  // namespace sightline::plant
