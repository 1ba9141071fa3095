#include "core/laws/vnhc_station.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <unsupported/Eigen/AutoDiff>


namespace sightline {
namespace {

// Second-order forward mode: a scalar carries (s, s', s'') in time.
using AD1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD1, 1, 1>>;

AD2 jet(double s, double s_dot, double s_ddot) {
  Eigen::Matrix<AD1, 1, 1> d;
  d(0) = AD1(s_dot, Eigen::Matrix<double, 1, 1>(s_ddot));
  return AD2(AD1(s, Eigen::Matrix<double, 1, 1>(s_dot)), d);
}
double value_of(double s) { return s; }
template <class D>
double value_of(const Eigen::AutoDiffScalar<D>& s) { return value_of(s.value()); }

// The constants of the radius loop.
struct RadiusLoop {
  Vec3 target;
  double z0, m, g;
  double kp_z, kd_z;  // altitude: z'' = -kd_z z' - kp_z (z - z0)
  double k1, k0, ki;  // r_d'' = -k1 r' - k0 (r - r0) - ki xi: poles (s + radius_bandwidth)^3
  double k_momentum;
  double r0, direction;  // +1 counter-clockwise about e3, -1 clockwise
};

RadiusLoop radius_loop(const LawContext& c) {
  const law::StationConstants k = law::station_constants(c.gains);
  return {c.task.target, c.task.altitude, c.vehicle.mass, c.vehicle.gravity, k.kp_z, k.kd_z, k.k1, k.k0, k.ki,
          k.k_momentum, c.reference.radius, c.reference.rate < 0 ? -1.0 : 1.0};
}

template <class S>
struct RollCommand {
  S sigma;
  std::uint32_t limits = kLawWithinLimits;
};

// The independent check of law::station_roll (core/laws/vnhc_station.hpp): the same command by
// Eigen's second-order AutoDiff, tests only.
// sigma_c from the horizontal motion about the target (r, theta), the altitude loop, the
// radius integral xi and the force estimate w (with its rate w_dot). With pointing and altitude
// held, the reduced model is
//   r'' = L^2/r^3 - g_eff z/r + w_r/m,   L' = r (u + w_theta/m),   u = g_eff tan(phi)/cos(el),
// g_eff = g + nu_z - w_z/m (the vertical thrust per unit mass), z the height above the target.
// L_d puts r'' on its command; L_d' is written out along the same model, so sigma_c depends on
// (p, v, xi, w, w_dot) and not on the attitude: its second derivative has no torque in it.
template <class S>
RollCommand<S> roll_command(const RadiusLoop& c, const Eigen::Matrix<S, 3, 1>& p,
                            const Eigen::Matrix<S, 3, 1>& v, const S& xi, const Eigen::Matrix<S, 3, 1>& w,
                            const Eigen::Matrix<S, 3, 1>& w_dot) {
  using std::sqrt;
  RollCommand<S> out;
  // Divisions are costly at second order: each reciprocal is taken once.
  const S dx = p(0) - c.target.x(), dy = p(1) - c.target.y(), zr = p(2) - c.target.z();
  const S r2 = dx * dx + dy * dy;
  const S r = sqrt(r2), r3 = r2 * r;
  const S inv_r = 1.0 / r;
  const S rx = dx * inv_r, ry = dy * inv_r;  // r_hat; theta_hat = e3 x r_hat = (-ry, rx)
  const S r_dot = rx * v(0) + ry * v(1);
  const S v_theta = rx * v(1) - ry * v(0);
  const S L = r * v_theta;
  const S nu_z = -c.kd_z * v(2) - c.kp_z * (p(2) - c.z0);
  const S nu_z_dot = -c.kd_z * nu_z - c.kp_z * v(2);  // z'' = nu_z under the altitude row
  const double inv_m = 1.0 / c.m;
  const S g_eff = c.g + nu_z - w(2) * inv_m;
  const S g_eff_dot = nu_z_dot - w_dot(2) * inv_m;
  const S w_r = w(0) * rx + w(1) * ry, w_theta = w(1) * rx - w(0) * ry;
  const S w_r_dot = w_dot(0) * rx + w_dot(1) * ry + w_theta * v_theta * inv_r;  // r_hat' = theta_hat theta'
  const S r_ddot = (v_theta * v_theta - g_eff * zr) * inv_r + w_r * inv_m;
  const S r_ddot_cmd = -c.k1 * r_dot - c.k0 * (r - c.r0) - c.ki * xi;
  const S r_ddot_cmd_dot = -c.k1 * r_ddot - c.k0 * r_dot - c.ki * (r - c.r0);
  // L_d^2 = r^3 (r_ddot_cmd + g_eff z/r - w_r/m) and its derivative.
  S q = r3 * (r_ddot_cmd - w_r * inv_m) + r2 * zr * g_eff;
  S q_dot = r2 * (3.0 * r_dot * (r_ddot_cmd - w_r * inv_m) + zr * g_eff_dot + v(2) * g_eff) +
            r3 * (r_ddot_cmd_dot - w_r_dot * inv_m) + 2.0 * r * r_dot * zr * g_eff;
  if (value_of(q) < kMinMomentumSquared) {
    q = S(kMinMomentumSquared);
    q_dot = S(0.0);
    out.limits |= kMomentumFloor;
  }
  const S sqrt_q = sqrt(q);
  const S L_d = c.direction * sqrt_q;
  const S L_d_dot = (0.5 * c.direction) * q_dot / sqrt_q;
  const S u = (L_d_dot - c.k_momentum * (L - L_d)) * inv_r - w_theta * inv_m;  // L' - L_d' = -k (L - L_d)
  const S cos_el = r / sqrt(r2 + zr * zr);
  // tan(phi_c) = u cos(el)/g_eff; sigma_c = sin(phi_c) cos(el), written without the arc tangent.
  const S tan_phi = u * cos_el / g_eff;
  if (std::abs(value_of(tan_phi)) > std::tan(kRollLimit)) {
    out.sigma = S(std::copysign(std::sin(kRollLimit), value_of(tan_phi))) * cos_el;
    out.limits |= kRollSaturated;
  } else {
    out.sigma = tan_phi * cos_el / sqrt(1.0 + tan_phi * tan_phi);
  }
  return out;
}

// The force estimate the law reads and its first three derivatives along the observer's flow
// (with the plant taken to move as estimated, so (v - v_hat)' = -l0 (v - v_hat)), clipped.
struct ForceJet {
  Vec3 w[4];
  bool clipped = false;      // the force estimate itself at its bound
  bool any_clipped = false;  // it or a derivative
};

ForceJet force_jet(const KinematicState<double>& x, const LawState& z, const LawContext& c) {
  const law::StationConstants o = law::station_constants(c.gains);
  const double* l = o.l;
  const Vec3 e = c.vehicle.mass * (x.v - z.segment<3>(StationState::kVelocity));
  const auto w = [&](int k) { return z.segment<3>(StationState::kForce + 3 * k); };
  ForceJet j;
  j.w[0] = w(0);
  j.w[1] = w(1) + l[1] * e;
  j.w[2] = w(2) + (l[2] - l[1] * l[0]) * e;
  j.w[3] = w(3) + (l[3] - l[2] * l[0] + l[1] * l[0] * l[0]) * e;
  // Clipping a derivative is what cuts the start-up peaking, by design; clipping the force
  // itself means a wind beyond the bound, and is reported.
  for (int k = 0; k < 4; ++k) {
    const Vec3 clipped = j.w[k].cwiseMax(-kForceBound[k]).cwiseMin(kForceBound[k]);
    if (k == 0) j.clipped = clipped != j.w[k];
    j.any_clipped = j.any_clipped || clipped != j.w[k];
    j.w[k] = clipped;
  }
  return j;
}

RollCommandJet roll_command_jet(const KinematicState<double>& x, const LawState& z, const LawContext& c,
                                const ForceJet& fj) {
  const RadiusLoop loop = radius_loop(c);
  const double m = c.vehicle.mass, g = c.vehicle.gravity;
  const Vec3 b3 = x.R.col(2);
  const Vec3 b3_dot = x.R * Vec3(x.omega.y(), -x.omega.x(), 0.0);  // R (Omega x e3)
  // The estimated flow: thrust from the altitude row (so z'' = nu_z), the estimate as the force.
  const double nu_z = -loop.kd_z * x.v.z() - loop.kp_z * (x.p.z() - loop.z0);
  const double nu_z_dot = -loop.kd_z * nu_z - loop.kp_z * x.v.z();
  const double f = (m * (g + nu_z) - fj.w[0].z()) / b3.z();
  const double f_dot = (m * nu_z_dot - fj.w[1].z() - f * b3_dot.z()) / b3.z();
  const Vec3 a = (f * b3 + fj.w[0]) / m - Vec3(0, 0, g);
  const Vec3 a_dot = (f_dot * b3 + f * b3_dot + fj.w[1]) / m;
  const Vec3 d = x.p - c.task.target;
  const double r = d.head<2>().norm();
  const double r_dot = d.head<2>().dot(x.v.head<2>()) / r;

  Eigen::Matrix<AD2, 3, 1> p, v, w, w_dot;
  for (int i = 0; i < 3; ++i) {
    p(i) = jet(x.p(i), x.v(i), a(i));
    v(i) = jet(x.v(i), a(i), a_dot(i));
    w(i) = jet(fj.w[0](i), fj.w[1](i), fj.w[2](i));
    w_dot(i) = jet(fj.w[1](i), fj.w[2](i), fj.w[3](i));
  }
  const AD2 xi = jet(z(StationState::kRadiusIntegral), r - loop.r0, r_dot);
  const RollCommand<AD2> cmd = roll_command<AD2>(loop, p, v, xi, w, w_dot);
  RollCommandJet out;
  out.sigma = cmd.sigma.value().value();
  out.sigma_dot = cmd.sigma.derivatives()(0).value();
  out.sigma_ddot = cmd.sigma.derivatives()(0).derivatives()(0);
  out.limits = cmd.limits | (fj.clipped ? kEstimateClipped : kLawWithinLimits);
  out.force = fj.w[0];
  out.jet_clipped = fj.any_clipped;
  return out;
}

law::StationZ<double> station_z(const LawState& z) {
  static_assert(kStationStateSize == 16 && StationState::kForce == 3 && StationState::kRadiusIntegral == 15);
  return {z(0), z(1), z(2), z(3), z(4), z(5), z(6), z(7), z(8), z(9), z(10), z(11), z(12), z(13), z(14), z(15)};
}

}  // namespace

Gains station_gains() {
  // Altitude: y'' + 8 y' + 16 y = 0; pointing and roll: y'' + 20 y' + 100 y = 0. The observer at
  // 40 rad/s (pointing error ~ (gust frequency / 40)^4), the radius loop at 1.5 rad/s with
  // L following its command at 3 1/s (DESIGN.md Sec. 2b).
  Gains g;
  g.k_z = g.lambda_z = 4.0;
  g.k_yaw = g.k_pitch = g.k_roll = 10.0;
  g.lambda_yaw = g.lambda_pitch = g.lambda_roll = 10.0;
  g.observer_bandwidth = 40.0;
  g.radius_bandwidth = 1.5;
  g.momentum_rate = 3.0;
  return g;
}

RollCommandJet station_roll_command(const KinematicState<double>& x, const LawState& z, const LawContext& c) {
  return roll_command_jet(x, z, c, force_jet(x, z, c));
}

// The law is written once, in core/laws/vnhc_station.hpp (namespace law), for this path and the
// fleet's tiles; here it reads Eigen's types.
Inputs vnhc_station(const KinematicState<double>& x, const LawState& z, const LawContext& c, double,
                    LawReport* report) {
  const kin::Body<double> b = kin::body_of(x);
  const kin::Rot<double> R = kin::rot_of(x.R);
  const law::StationParams<double> p = law::station_params(c);
  const law::StationRoll<double> roll = law::station_roll(b, R, p, station_z(z));
  if (report) {
    report->wind_estimate = kin::vec_of(roll.force);
    report->limits = (roll.momentum_floor ? kMomentumFloor : kLawWithinLimits) |
                     (roll.roll_saturated ? kRollSaturated : kLawWithinLimits) |
                     (roll.estimate_clipped ? kEstimateClipped : kLawWithinLimits);
  }
  return kin::inputs_of(law::station_wrench(b, R, p, roll));
}

void station_initial_state(const KinematicState<double>& x, const LawContext&, LawState& z) {
  z.setZero();
  z.segment<3>(StationState::kVelocity) = x.v;  // v_hat = v, w = 0, xi = 0
}

std::string describe_station_state(const LawState& z) {
  const auto w = [&](int k) { return z.segment<3>(StationState::kForce + 3 * k); };
  return fmt::format("w_hat ({:.3f}, {:.3f}, {:.3f}) N, w1 ({:.3f}, {:.3f}, {:.3f}) N/s, radius integral {:.4f} m s",
                     w(0).x(), w(0).y(), w(0).z(), w(1).x(), w(1).y(), w(1).z(), z(StationState::kRadiusIntegral));
}

void station_state_rate(const KinematicState<double>& x, const LawState& z, const Inputs& u,
                        const LawContext& c, LawState& z_dot) {
  const kin::Wrench<double> w{u.f, u.tau.x(), u.tau.y(), u.tau.z()};
  const law::StationZ<double> d =
      law::station_rate(kin::body_of(x), kin::rot_of(x.R), w, law::station_params(c), station_z(z));
  z_dot << d.vhx, d.vhy, d.vhz, d.w0x, d.w0y, d.w0z, d.w1x, d.w1y, d.w1z, d.w2x, d.w2y, d.w2z, d.w3x, d.w3y, d.w3z,
      d.xi;
}

}  // namespace sightline
