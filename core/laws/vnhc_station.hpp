// vnhc-station: exact pointing and altitude in a force the law does not see, with the orbit
// radius held (DESIGN.md Sec. 2b, docs/laws.md "vnhc-station"). Three parts:
//  - a world-frame extended-state observer of the unseen force w, per axis a chain
//      v_hat' = (f b3 - m g e3 + w0)/m + l0 (v - v_hat),  wk' = w(k+1) + l(k+1) m (v - v_hat),
//      w3' = l4 m (v - v_hat),  lk = C(5, k+1) lambda^(k+1): error poles at (s + lambda)^5;
//  - vnhc-attract's four outputs y = (z - z0, b2'p_hat, -b3'p_hat, e3'b2 - sigma_c) with
//    y'' + (k + lambda) y' + k lambda y = 0 imposed exactly, the estimate in the drift;
//  - a radius loop that sets the roll command sigma_c = sin(phi_c) cos(el): the roll about b1
//    tilts the thrust sideways, which changes L = r^2 theta', and L sets r.
// sigma_c' and sigma_c'' are exact, by second-order forward AutoDiff along the estimated flow.
#pragma once

#include <string>

#include "core/laws/laws.hpp"
#include "core/laws/vnhc_attract.hpp"

namespace sightline {

// Layout of the law's state.
struct StationState {
  static constexpr int kVelocity = 0;  // v_hat [m/s]
  static constexpr int kForce = 3;     // w0..w3: the force and the chain states that converge to its
                                       // first three derivatives [N, N/s, N/s^2, N/s^3]
  static constexpr int kRadiusIntegral = 15;  // xi, xi' = r - r0 [m s]
};
inline constexpr int kStationStateSize = 16;

// What the law reads of its estimate is clipped per axis (bounds on how fast a wind changes):
// the observer's start-up peaking would otherwise reach the torques.
inline constexpr double kForceBound[4] = {5.0, 2.0, 4.0, 8.0};  // N, N/s, N/s^2, N/s^3
inline constexpr double kRollLimit = 0.5;            // |phi_c| [rad]
inline constexpr double kMinMomentumSquared = 0.05;  // L_d^2 at least this [m^4/s^2]

inline constexpr std::string_view kStationGains =
    "k_z k_yaw k_pitch k_roll lambda_z lambda_yaw lambda_pitch lambda_roll observer_bandwidth "
    "radius_bandwidth momentum_rate";
Gains station_gains();

Inputs vnhc_station(const KinematicState<double>& x, const LawState& z, const LawContext& c, double t,
                    LawReport* report);
void station_initial_state(const KinematicState<double>& x, const LawContext& c, LawState& z);
void station_state_rate(const KinematicState<double>& x, const LawState& z, const Inputs& u,
                        const LawContext& c, LawState& z_dot);
// "w_hat (0.300, 0.000, 0.000) N, w1 (...) N/s, radius integral 0.0012 m s" (w1: the chain state
// that converges to the force's rate)
std::string describe_station_state(const LawState& z);

// The roll command and its first two time derivatives along the estimated flow, by Eigen's
// second-order AutoDiff: the independent check of law::station_roll below (tests only).
struct RollCommandJet {
  double sigma = 0, sigma_dot = 0, sigma_ddot = 0;
  std::uint32_t limits = kLawWithinLimits;
  Vec3 force = Vec3::Zero();  // the force estimate the law reads (clipped)
  bool jet_clipped = false;   // the estimate or one of its derivatives was clipped (start-up peaking)
};
RollCommandJet station_roll_command(const KinematicState<double>& x, const LawState& z, const LawContext& c);

// --- the law itself, written once for the scalar path and the fleet's tiles ------------------
namespace law {

// Its 16 states in StationState's order: the observer's v_hat and w0..w3, the radius integral.
template <class S>
struct StationZ {
  S vhx, vhy, vhz, w0x, w0y, w0z, w1x, w1y, w1z, w2x, w2y, w2z, w3x, w3y, w3z, xi;
};

// What the law believes and its constants: the inner loop's (vnhc-attract's), the observer's
// gains l0..l4 = C(5, k+1) lambda^(k+1), the altitude row z'' = -kd_z z' - kp_z (z - z0) of the
// estimated flow, the radius loop r_d'' = -k1 r' - k0 (r - r0) - ki xi (poles at
// (s + radius_bandwidth)^3), L's rate, the orbit radius and direction (+1 counter-clockwise).
template <class S>
struct StationParams {
  AttractParams<S> inner;
  S l0, l1, l2, l3, l4;
  S kp_z, kd_z, k1, k0, ki, k_momentum;
  S r0, direction;
};

// The constants above from the gains (for the scalar path and for each lane of a tile).
struct StationConstants {
  double l[5];
  double kp_z, kd_z, k1, k0, ki, k_momentum;
};
inline StationConstants station_constants(const Gains& g) {
  StationConstants c{};
  const double binom[5] = {5, 10, 10, 5, 1};
  double power = 1;
  for (int k = 0; k < 5; ++k) c.l[k] = binom[k] * (power *= g.observer_bandwidth);
  const double w = g.radius_bandwidth;
  c.kp_z = g.k_z * g.lambda_z, c.kd_z = g.k_z + g.lambda_z;
  c.k1 = 3 * w, c.k0 = 3 * w * w, c.ki = w * w * w;
  c.k_momentum = g.momentum_rate;
  return c;
}
inline StationParams<double> station_params(const LawContext& c) {
  const StationConstants k = station_constants(c.gains);
  return {attract_params(c.vehicle, c.task, c.gains), k.l[0], k.l[1], k.l[2], k.l[3], k.l[4], k.kp_z, k.kd_z,
          k.k1, k.k0, k.ki, k.k_momentum, c.reference.radius, c.reference.rate < 0 ? -1.0 : 1.0};
}

// A value and its first two time derivatives, in plain scalars.
template <class S>
struct Jet2 {
  S v, d, dd;
};
template <class S>
inline Jet2<S> operator+(Jet2<S> a, Jet2<S> b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
template <class S>
inline Jet2<S> operator-(Jet2<S> a, Jet2<S> b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
template <class S>
inline Jet2<S> operator+(S k, Jet2<S> a) { return {k + a.v, a.d, a.dd}; }
template <class S>
inline Jet2<S> operator-(Jet2<S> a, S k) { return {a.v - k, a.d, a.dd}; }
template <class S>
inline Jet2<S> operator*(S k, Jet2<S> a) { return {k * a.v, k * a.d, k * a.dd}; }
template <class S>
inline Jet2<S> operator*(Jet2<S> a, Jet2<S> b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + S(2) * (a.d * b.d) + a.v * b.dd};
}
template <class S>
inline Jet2<S> inverse(Jet2<S> a) {
  const S i = S(1) / a.v, d = -a.d * i * i;
  return {i, d, -(a.dd * i + S(2) * a.d * d) * i};  // (1/a)'' from a (1/a) = 1
}
template <class S>
inline Jet2<S> operator/(Jet2<S> a, Jet2<S> b) { return a * inverse(b); }
template <class S>
inline Jet2<S> sqrt(Jet2<S> a) {
  using std::sqrt;
  const S r = sqrt(a.v), d = a.d / (S(2) * r);
  return {r, d, (a.dd - S(2) * d * d) / (S(2) * r)};
}
template <class S>
inline Jet2<S> pick(bool take, Jet2<S> a, Jet2<S> b) {
  return {take ? a.v : b.v, take ? a.d : b.d, take ? a.dd : b.dd};
}
template <class S>
inline S clip(S v, S bound) {  // cwiseMax(-bound).cwiseMin(bound)
  const S lo = v < -bound ? -bound : v;
  return bound < lo ? bound : lo;
}

// The roll command sigma_c = sin(phi_c) cos(el) and its two time derivatives along the
// estimated flow (thrust from the altitude row, the clipped estimate as the force), and what the
// law reports. With pointing and altitude held, the reduced model is
//   r'' = L^2/r^3 - g_eff z/r + w_r/m,   L' = r (u + w_theta/m),   u = g_eff tan(phi)/cos(el),
// g_eff = g + nu_z - w_z/m (the vertical thrust per unit mass), z the height above the target.
// L_d puts r'' on its command; L_d' is written out along the same model, so sigma_c depends on
// (p, v, xi, w, w_dot) and not on the attitude: its second derivative has no torque in it.
template <class S>
struct StationRoll {
  Jet2<S> sigma;
  V3<S> force;                 // the force estimate the law reads (clipped)
  bool estimate_clipped;       // that estimate at its bound (a wind beyond it)
  bool momentum_floor;         // L_d^2 at its floor
  bool roll_saturated;         // |phi_c| at kRollLimit
};

template <class S>
[[gnu::always_inline]] inline StationRoll<S> station_roll(const Body<S>& x, const Rot<S>& R, const StationParams<S>& P,
                                                          const StationZ<S>& z) {
  using std::abs;
  using std::sqrt;
  using J = Jet2<S>;
  const S m = P.inner.mass, g = P.inner.gravity;
  const S l0 = P.l0, l1 = P.l1, l2 = P.l2, l3 = P.l3;
  // The estimate and its derivatives along the observer's flow (the plant taken to move as
  // estimated, so (v - v_hat)' = -l0 (v - v_hat)), clipped per axis.
  const S ex = m * (x.vx - z.vhx), ey = m * (x.vy - z.vhy), ez = m * (x.vz - z.vhz);
  const S c2 = l2 - l1 * l0, c3 = l3 - l2 * l0 + l1 * l0 * l0;
  const S q0x = z.w0x, q0y = z.w0y, q0z = z.w0z;
  const S q1x = z.w1x + l1 * ex, q1y = z.w1y + l1 * ey, q1z = z.w1z + l1 * ez;
  const S q2x = z.w2x + c2 * ex, q2y = z.w2y + c2 * ey, q2z = z.w2z + c2 * ez;
  const S q3x = z.w3x + c3 * ex, q3y = z.w3y + c3 * ey, q3z = z.w3z + c3 * ez;
  const S b0 = S(kForceBound[0]), b1 = S(kForceBound[1]), b2 = S(kForceBound[2]), b3 = S(kForceBound[3]);
  const S j0x = clip(q0x, b0), j0y = clip(q0y, b0), j0z = clip(q0z, b0);
  const S j1x = clip(q1x, b1), j1y = clip(q1y, b1), j1z = clip(q1z, b1);
  const S j2x = clip(q2x, b2), j2y = clip(q2y, b2), j2z = clip(q2z, b2);
  const S j3x = clip(q3x, b3), j3y = clip(q3y, b3), j3z = clip(q3z, b3);
  const bool estimate_clipped = j0x != q0x || j0y != q0y || j0z != q0z;

  // The estimated flow's acceleration and its rate.
  const S kp = P.kp_z, kd = P.kd_z, z0 = P.inner.altitude;
  const S b3x = R.r02, b3y = R.r12, b3z = R.r22;
  const S b3dx = (R.r00 * x.wy + R.r01 * -x.wx) + R.r02 * S(0);  // R (Omega x e3)
  const S b3dy = (R.r10 * x.wy + R.r11 * -x.wx) + R.r12 * S(0);
  const S b3dz = R.r20 * x.wy + (R.r21 * -x.wx + R.r22 * S(0));
  const S nu_z = -kd * x.vz - kp * (x.pz - z0);
  const S nu_z_dot = -kd * nu_z - kp * x.vz;
  const S f = (m * (g + nu_z) - j0z) / b3z;
  const S f_dot = (m * nu_z_dot - j1z - f * b3dz) / b3z;
  const S ax = (f * b3x + j0x) / m, ay = (f * b3y + j0y) / m, az = (f * b3z + j0z) / m - g;
  const S adx = (f_dot * b3x + f * b3dx + j1x) / m, ady = (f_dot * b3y + f * b3dy + j1y) / m;
  const S adz = (f_dot * b3z + f * b3dz + j1z) / m;
  const S hx = x.px - P.inner.tx, hy = x.py - P.inner.ty;
  const S r_now = sqrt(hx * hx + hy * hy);
  const S r_dot_now = (hx * x.vx + hy * x.vy) / r_now;
  const S r0 = P.r0;
  const J p0{x.px, x.vx, ax}, p1{x.py, x.vy, ay}, p2{x.pz, x.vz, az};
  const J v0{x.vx, ax, adx}, v1{x.vy, ay, ady}, v2{x.vz, az, adz};
  const J w0{j0x, j1x, j2x}, w1{j0y, j1y, j2y}, w2{j0z, j1z, j2z};
  const J wd0{j1x, j2x, j3x}, wd1{j1y, j2y, j3y}, wd2{j1z, j2z, j3z};
  const J xi{z.xi, r_now - r0, r_dot_now};

  // The roll command over the jets.
  const J dx = p0 - P.inner.tx, dy = p1 - P.inner.ty, zr = p2 - P.inner.tz;
  const J r2 = dx * dx + dy * dy;
  const J r = sqrt(r2), r3 = r2 * r;
  const J inv_r = inverse(r);
  const J rx = dx * inv_r, ry = dy * inv_r;  // r_hat; theta_hat = e3 x r_hat = (-ry, rx)
  const J r_dot = rx * v0 + ry * v1;
  const J v_theta = rx * v1 - ry * v0;
  const J L = r * v_theta;
  const J nz = (-kd) * v2 - kp * (p2 - z0);
  const J nz_dot = (-kd) * nz - kp * v2;  // z'' = nu_z under the altitude row
  const S inv_m = S(1) / m;
  const J g_eff = (g + nz) - inv_m * w2;
  const J g_eff_dot = nz_dot - inv_m * wd2;
  const J w_r = w0 * rx + w1 * ry, w_theta = w1 * rx - w0 * ry;
  const J w_r_dot = wd0 * rx + wd1 * ry + w_theta * v_theta * inv_r;  // r_hat' = theta_hat theta'
  const J r_ddot = (v_theta * v_theta - g_eff * zr) * inv_r + inv_m * w_r;
  const J r_ddot_cmd = (-P.k1) * r_dot - P.k0 * (r - r0) - P.ki * xi;
  const J r_ddot_cmd_dot = (-P.k1) * r_ddot - P.k0 * r_dot - P.ki * (r - r0);
  // L_d^2 = r^3 (r_ddot_cmd + g_eff z/r - w_r/m) and its derivative.
  const J excess = r_ddot_cmd - inv_m * w_r;
  J q = r3 * excess + r2 * zr * g_eff;
  J q_dot = r2 * ((S(3) * r_dot) * excess + zr * g_eff_dot + v2 * g_eff) + r3 * (r_ddot_cmd_dot - inv_m * w_r_dot) +
            (S(2) * r) * r_dot * zr * g_eff;
  const bool floor = q.v < S(kMinMomentumSquared);
  q = pick(floor, J{S(kMinMomentumSquared), S(0), S(0)}, q);
  q_dot = pick(floor, J{S(0), S(0), S(0)}, q_dot);
  const J sqrt_q = sqrt(q);
  const S dir = P.direction;
  const J L_d = dir * sqrt_q;
  const J L_d_dot = (S(0.5) * dir) * q_dot / sqrt_q;
  const J u_roll = (L_d_dot - P.k_momentum * (L - L_d)) * inv_r - inv_m * w_theta;  // L' - L_d' = -k (L - L_d)
  const J cos_el = r / sqrt(r2 + zr * zr);
  // tan(phi_c) = u cos(el)/g_eff; sigma_c = sin(phi_c) cos(el), written without the arc tangent.
  const J tan_phi = u_roll * cos_el / g_eff;
  const bool saturated = abs(tan_phi.v) > S(std::tan(kRollLimit));
  const S edge = tan_phi.v < S(0) ? S(-std::sin(kRollLimit)) : S(std::sin(kRollLimit));
  const J sigma = pick(saturated, edge * cos_el, tan_phi * cos_el / sqrt(S(1) + tan_phi * tan_phi));
  return {sigma, V3<S>{j0x, j0y, j0z}, estimate_clipped, floor, saturated};
}

// The inputs: vnhc-attract's four outputs with the roll output e3'b2 - sigma_c, the estimate
// in the drift (core/laws/vnhc_attract.hpp).
template <class S>
[[gnu::always_inline]] inline Wrench<S> station_wrench(const Body<S>& x, const Rot<S>& R, const StationParams<S>& P,
                                                       const StationRoll<S>& roll) {
  const S m = P.inner.mass, lr = P.inner.lambda_roll;
  const Jet2<S>& sigma = roll.sigma;
  const StationTerms<S> st{roll.force.x / m, roll.force.y / m, roll.force.z / m, sigma.d + lr * sigma.v,
                           sigma.dd + lr * sigma.d};
  return attract_wrench<true>(x, R, P.inner, st);
}

// The law's state rate along the command u: the observer
//   v_hat' = (f b3 - m g e3 + w0)/m + l0 (v - v_hat),  wk' = w(k+1) + l(k+1) m (v - v_hat),
//   w3' = l4 m (v - v_hat),
// and the radius integral xi' = r - r0.
template <class S>
[[gnu::always_inline]] inline StationZ<S> station_rate(const Body<S>& x, const Rot<S>& R, const Wrench<S>& u,
                                                       const StationParams<S>& P, const StationZ<S>& z) {
  using std::sqrt;
  const S m = P.inner.mass, g = P.inner.gravity;
  const S dvx = x.vx - z.vhx, dvy = x.vy - z.vhy, dvz = x.vz - z.vhz;
  const S ex = m * dvx, ey = m * dvy, ez = m * dvz;
  const S hx = x.px - P.inner.tx, hy = x.py - P.inner.ty;
  StationZ<S> d;
  d.vhx = ((u.f * R.r02 + z.w0x) / m - S(0)) + P.l0 * dvx;
  d.vhy = ((u.f * R.r12 + z.w0y) / m - S(0)) + P.l0 * dvy;
  d.vhz = ((u.f * R.r22 + z.w0z) / m - g) + P.l0 * dvz;
  d.w0x = z.w1x + P.l1 * ex, d.w0y = z.w1y + P.l1 * ey, d.w0z = z.w1z + P.l1 * ez;
  d.w1x = z.w2x + P.l2 * ex, d.w1y = z.w2y + P.l2 * ey, d.w1z = z.w2z + P.l2 * ez;
  d.w2x = z.w3x + P.l3 * ex, d.w2y = z.w3y + P.l3 * ey, d.w2z = z.w3z + P.l3 * ez;
  d.w3x = P.l4 * ex, d.w3y = P.l4 * ey, d.w3z = P.l4 * ez;
  d.xi = sqrt(hx * hx + hy * hy) - P.r0;
  return d;
}

}  // namespace law
}  // namespace sightline
