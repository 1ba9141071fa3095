#include "core/fleet.hpp"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <thread>
#include <tuple>

#include "core/simulation.hpp"

namespace sightline {

std::string fleet_scalar_reason(const Scenario& s) {
  if (s.sim.law != LawKind::Vnhc && s.sim.law != LawKind::VnhcLevel)
    return std::string(law_name(s.sim.law)) + " has no closed form written over a tile";
  if (s.actuators.model != ActuatorModel::Ideal) return "the rotors are not ideal";
  if (s.estimate.active()) return "the law sees an estimate, not the true state";
  if (s.sim.control_period > 0) return "the input is held (sim.control_period)";
  return "";
}

namespace {

// --- the tiled path ---------------------------------------------------------------------------
// Every function below is a loop over the lanes of a tile whose body is the scalar path's
// arithmetic, operation for operation (Simulation, rk4_step, vnhc_closed_form,
// vnhc_level_closed_form, evaluate_metrics, Disturbance::at): straight-line code over arrays,
// which GCC vectorises. Lanes past a tile's vehicles repeat its first vehicle and are ignored.

constexpr std::size_t L = kFleetTile;
using Lane = std::array<double, L>;

struct TileState {
  Lane px, py, pz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz;
};
struct TileDerivative {  // the same 13 components
  Lane px, py, pz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz;
};
struct TileRotation {
  Lane r00, r01, r02, r10, r11, r12, r20, r21, r22;
};
struct TileInputs {
  Lane f, t1, t2, t3;
};
struct TileMetrics {
  Lane e_pt, e_z, mu_z, mu_yaw, mu_pitch, rho, s3, cond;
  Lane norm_a, norm_inv;  // cond's factors (scratch)
};
// Per vehicle: the plant, what the law believes of it, the task, the gains and the wind.
struct TileParams {
  Lane mass, gravity, j1, j2, j3;          // the plant
  Lane law_mass, law_j1, law_j2, law_j3;   // law_vehicle(): what the law believes
  Lane tx, ty, tz, altitude;               // the task
  Lane k_z, k_yaw, k_pitch, k_roll, lambda_roll;
  Lane wind_x, wind_y, wind_z, gust_x, gust_y, gust_z, gust_period;
  bool gusts = false;  // any lane's gust amplitude non-zero
  bool level = false;  // vnhc-level: tau1 from the roll residual
};

// R of the normalised quaternion (Quaternion::normalized().toRotationMatrix()).
inline void rotation(const TileState& x, TileRotation& R) {
#pragma GCC ivdep
  for (std::size_t l = 0; l < L; ++l) {
    // Eigen's squaredNorm of (x, y, z, w) in two-wide packets: (x^2 + z^2) + (y^2 + w^2).
    const double n = std::sqrt((x.qx[l] * x.qx[l] + x.qz[l] * x.qz[l]) + (x.qy[l] * x.qy[l] + x.qw[l] * x.qw[l]));
    const double qw = x.qw[l] / n, qx = x.qx[l] / n, qy = x.qy[l] / n, qz = x.qz[l] / n;
    const double tx = 2.0 * qx, ty = 2.0 * qy, tz = 2.0 * qz;
    const double twx = tx * qw, twy = ty * qw, twz = tz * qw;
    const double txx = tx * qx, txy = ty * qx, txz = tz * qx;
    const double tyy = ty * qy, tyz = tz * qy, tzz = tz * qz;
    R.r00[l] = 1.0 - (tyy + tzz);
    R.r01[l] = txy - twz;
    R.r02[l] = txz + twy;
    R.r10[l] = txy + twz;
    R.r11[l] = 1.0 - (txx + tzz);
    R.r12[l] = tyz - twx;
    R.r20[l] = txz - twy;
    R.r21[l] = tyz + twx;
    R.r22[l] = 1.0 - (txx + tyy);
  }
}

// vnhc_closed_form (and vnhc_level_closed_form's tau1) at every lane.
template <bool Level>
inline void law(const TileState& x, const TileRotation& R, const TileParams& P, TileInputs& u) {
#pragma GCC ivdep
  for (std::size_t l = 0; l < L; ++l) {
    const double m = P.law_mass[l], g = P.gravity[l];
    const double J1 = P.law_j1[l], J2 = P.law_j2[l], J3 = P.law_j3[l];
    const double dx = x.px[l] - P.tx[l], dy = x.py[l] - P.ty[l], dz = x.pz[l] - P.tz[l];
    const double rho = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double inv_rho = 1.0 / rho;
    const double rho_dot_over_rho2 = (dx * x.vx[l] + dy * x.vy[l] + dz * x.vz[l]) * inv_rho * inv_rho * inv_rho;
    const double v1 = R.r00[l] * x.vx[l] + R.r10[l] * x.vy[l] + R.r20[l] * x.vz[l];
    const double v2 = R.r01[l] * x.vx[l] + R.r11[l] * x.vy[l] + R.r21[l] * x.vz[l];
    const double v3 = R.r02[l] * x.vx[l] + R.r12[l] * x.vy[l] + R.r22[l] * x.vz[l];
    [[maybe_unused]] const double s1 = R.r20[l];
    const double s2 = R.r21[l], s3 = R.r22[l];
    const double w1 = x.wx[l], w2 = x.wy[l], w3 = x.wz[l];
    const double mu_z = x.vz[l], mu_yaw = w3 + v2 / rho, mu_pitch = w2 - v3 / rho;
    const double f = m * (g - P.k_z[l] * mu_z) / s3;
    const double tau2 = (J1 - J3) * w1 * w3 +
                        J2 * (-P.k_pitch[l] * mu_pitch + (w2 * v1 - w1 * v2 + f / m - g * s3) * inv_rho -
                              v3 * rho_dot_over_rho2);
    const double tau3 = (J2 - J1) * w1 * w2 +
                        J3 * (-P.k_yaw[l] * mu_yaw - (w1 * v3 - w3 * v1 - g * s2) * inv_rho + v2 * rho_dot_over_rho2);
    double tau1 = 0.0;
    if constexpr (Level) {  // mu_roll' = -k_roll mu_roll solved for tau1
      const double s1_dot = w3 * s2 - w2 * s3, s2_dot = w1 * s3 - w3 * s1, s3_dot = w2 * s1 - w1 * s2;
      const double w3_dot = (tau3 - (J2 - J1) * w1 * w2) / J3;
      const double mu_roll = s2_dot + P.lambda_roll[l] * s2;
      const double w1_dot = (-P.k_roll[l] * mu_roll - w1 * s3_dot + w3_dot * s1 + w3 * s1_dot -
                             P.lambda_roll[l] * s2_dot) / s3;
      tau1 = J1 * w1_dot + (J3 - J2) * w2 * w3;
    }
    u.f[l] = f;
    u.t1[l] = tau1;
    u.t2[l] = tau2;
    u.t3[l] = tau3;
  }
}

// plant_derivative with Disturbance::at(t) (gust_sin[l]: its sine at this stage, if any gusts).
template <bool Gusts>
inline void derivative(const TileState& x, const TileRotation& R, const TileInputs& u, const TileParams& P,
                const Lane& gust_sin, TileDerivative& d) {
#pragma GCC ivdep
  for (std::size_t l = 0; l < L; ++l) {
    const double m = P.mass[l];
    double fx = P.wind_x[l], fy = P.wind_y[l], fz = P.wind_z[l];
    if constexpr (Gusts) {
      fx = P.wind_x[l] + P.gust_x[l] * gust_sin[l];
      fy = P.wind_y[l] + P.gust_y[l] * gust_sin[l];
      fz = P.wind_z[l] + P.gust_z[l] * gust_sin[l];
    }
    const double fm = u.f[l] / m;
    d.px[l] = x.vx[l];
    d.py[l] = x.vy[l];
    d.pz[l] = x.vz[l];
    d.vx[l] = (R.r02[l] * fm - 0.0) + fx / m;
    d.vy[l] = (R.r12[l] * fm - 0.0) + fy / m;
    d.vz[l] = (R.r22[l] * fm - P.gravity[l]) + fz / m;
    // q' = q (x) (0, Omega) / 2, with the stage's quaternion as it is (not normalised), summed
    // in the order of Eigen's two-wide quaternion product (Geometry_SIMD.h) with its zero terms.
    const double w = x.qw[l], a = x.qx[l], b = x.qy[l], c = x.qz[l];
    const double o1 = x.wx[l], o2 = x.wy[l], o3 = x.wz[l];
    d.qw[l] = 0.5 * (-(b * o2) - (c * o3 + a * o1));
    d.qx[l] = 0.5 * ((w * o1 + b * o3) - c * o2);
    d.qy[l] = 0.5 * (w * o2 + (c * o1 - a * o3));
    d.qz[l] = 0.5 * ((w * o3 - b * o1) + a * o2);
    // J Omega' = tau - Omega x J Omega
    const double J1 = P.j1[l], J2 = P.j2[l], J3 = P.j3[l];
    const double h1 = J1 * o1, h2 = J2 * o2, h3 = J3 * o3;
    d.wx[l] = (u.t1[l] - (o2 * h3 - o3 * h2)) / J1;
    d.wy[l] = (u.t2[l] - (o3 * h1 - o1 * h3)) / J2;
    d.wz[l] = (u.t3[l] - (o1 * h2 - o2 * h1)) / J3;
  }
}

// y = x + h d, component by component.
inline void advance(const TileState& x, const TileDerivative& d, double h, TileState& y) {
  const auto one = [h](const Lane& a, const Lane& da, Lane& out) {
    for (std::size_t l = 0; l < L; ++l) out[l] = a[l] + h * da[l];
  };
  one(x.px, d.px, y.px), one(x.py, d.py, y.py), one(x.pz, d.pz, y.pz);
  one(x.vx, d.vx, y.vx), one(x.vy, d.vy, y.vy), one(x.vz, d.vz, y.vz);
  one(x.qw, d.qw, y.qw), one(x.qx, d.qx, y.qx), one(x.qy, d.qy, y.qy), one(x.qz, d.qz, y.qz);
  one(x.wx, d.wx, y.wx), one(x.wy, d.wy, y.wy), one(x.wz, d.wz, y.wz);
}

// k1 + 2 k2 + 2 k3 + k4, into k1.
inline void rk4_sum(TileDerivative& k1, const TileDerivative& k2, const TileDerivative& k3, const TileDerivative& k4) {
  const auto one = [](Lane& a, const Lane& b, const Lane& c, const Lane& d) {
    for (std::size_t l = 0; l < L; ++l) a[l] = a[l] + 2 * b[l] + 2 * c[l] + d[l];
  };
  one(k1.px, k2.px, k3.px, k4.px), one(k1.py, k2.py, k3.py, k4.py), one(k1.pz, k2.pz, k3.pz, k4.pz);
  one(k1.vx, k2.vx, k3.vx, k4.vx), one(k1.vy, k2.vy, k3.vy, k4.vy), one(k1.vz, k2.vz, k3.vz, k4.vz);
  one(k1.qw, k2.qw, k3.qw, k4.qw), one(k1.qx, k2.qx, k3.qx, k4.qx), one(k1.qy, k2.qy, k3.qy, k4.qy);
  one(k1.qz, k2.qz, k3.qz, k4.qz);
  one(k1.wx, k2.wx, k3.wx, k4.wx), one(k1.wy, k2.wy, k3.wy, k4.wy), one(k1.wz, k2.wz, k3.wz, k4.wz);
}

inline bool finite(double v) { return std::abs(v) <= DBL_MAX; }  // false for inf and NaN; vectorises

// evaluate_metrics and regularity_flags (with Simulation's non-finite input check) at every lane.
inline void metrics(const TileState& x, const TileRotation& R, const TileInputs& u, const TileParams& P,
                    const RegularityLimits& lim, TileMetrics& m, std::array<std::uint32_t, L>& flags) {
#pragma GCC ivdep
  for (std::size_t l = 0; l < L; ++l) {
    const double dx = x.px[l] - P.tx[l], dy = x.py[l] - P.ty[l], dz = x.pz[l] - P.tz[l];
    const double rho = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double v2 = R.r01[l] * x.vx[l] + R.r11[l] * x.vy[l] + R.r21[l] * x.vz[l];
    const double v3 = R.r02[l] * x.vx[l] + R.r12[l] * x.vy[l] + R.r22[l] * x.vz[l];
    const double mu_z = x.vz[l], mu_yaw = x.wz[l] + v2 / rho, mu_pitch = x.wy[l] - v3 / rho;
    const double ex = R.r00[l] + dx / rho, ey = R.r10[l] + dy / rho, ez = R.r20[l] + dz / rho;
    const double e_pt = std::sqrt(ex * ex + ey * ey + ez * ez);
    const double e_z = std::abs(x.pz[l] - P.altitude[l]);
    const double s3 = R.r22[l];
    const double inv_rho = 1.0 / rho, inv_s3 = 1.0 / s3;
    // std::max(a, 1.0) is (a < 1.0 ? 1.0 : a), NaN kept. GCC 12 vectorises such a select when
    // it is stored, not when it is multiplied: the product has a loop of its own.
    const double a = std::abs(s3) + inv_rho, b = std::abs(inv_s3) * (1.0 + inv_rho);
    m.norm_a[l] = a < 1.0 ? 1.0 : a;
    m.norm_inv[l] = b < 1.0 ? 1.0 : b;
    m.e_pt[l] = e_pt, m.e_z[l] = e_z, m.mu_z[l] = mu_z, m.mu_yaw[l] = mu_yaw, m.mu_pitch[l] = mu_pitch;
    m.rho[l] = rho, m.s3[l] = s3;
  }
  for (std::size_t l = 0; l < L; ++l) m.cond[l] = m.norm_a[l] * m.norm_inv[l];
  // The monitors in a loop of their own: integer flags from double lanes do not vectorise.
  for (std::size_t l = 0; l < L; ++l) {
    const bool all_finite = finite(m.e_pt[l]) && finite(m.e_z[l]) && finite(m.mu_z[l]) && finite(m.mu_yaw[l]) &&
                            finite(m.mu_pitch[l]) && finite(m.rho[l]) && finite(m.s3[l]) && finite(u.f[l]) &&
                            finite(u.t1[l]) && finite(u.t2[l]) && finite(u.t3[l]);
    std::uint32_t f = all_finite ? 0u : std::uint32_t(kNonFinite);
    if (!(std::abs(m.s3[l]) >= lim.min_abs_s3)) f |= kS3Low;
    if (!(m.rho[l] >= lim.min_rho)) f |= kRhoLow;
    if (!(m.cond[l] <= lim.max_cond)) f |= kCondHigh;
    flags[l] = f;
  }
}

Metrics lane_metrics(const TileMetrics& m, std::size_t l) {
  return {m.e_pt[l], m.e_z[l], m.mu_z[l], m.mu_yaw[l], m.mu_pitch[l], m.rho[l], m.s3[l], m.cond[l]};
}

void store(TileState& x, std::size_t l, const State& s) {
  x.px[l] = s.p.x(), x.py[l] = s.p.y(), x.pz[l] = s.p.z();
  x.vx[l] = s.v.x(), x.vy[l] = s.v.y(), x.vz[l] = s.v.z();
  x.qw[l] = s.q.w(), x.qx[l] = s.q.x(), x.qy[l] = s.q.y(), x.qz[l] = s.q.z();
  x.wx[l] = s.omega.x(), x.wy[l] = s.omega.y(), x.wz[l] = s.omega.z();
}

State load(const TileState& x, std::size_t l) {
  State s;
  s.p = Vec3(x.px[l], x.py[l], x.pz[l]);
  s.v = Vec3(x.vx[l], x.vy[l], x.vz[l]);
  s.q = Quat(x.qw[l], x.qx[l], x.qy[l], x.qz[l]);
  s.omega = Vec3(x.wx[l], x.wy[l], x.wz[l]);
  return s;
}

void set_params(TileParams& P, std::size_t l, const Scenario& s) {
  const VehicleParams lv = law_vehicle(s.vehicle, s.law_model);
  P.mass[l] = s.vehicle.mass, P.gravity[l] = s.vehicle.gravity;
  P.j1[l] = s.vehicle.inertia.x(), P.j2[l] = s.vehicle.inertia.y(), P.j3[l] = s.vehicle.inertia.z();
  P.law_mass[l] = lv.mass, P.law_j1[l] = lv.inertia.x(), P.law_j2[l] = lv.inertia.y(), P.law_j3[l] = lv.inertia.z();
  P.tx[l] = s.task.target.x(), P.ty[l] = s.task.target.y(), P.tz[l] = s.task.target.z();
  P.altitude[l] = s.task.altitude;
  P.k_z[l] = s.gains.k_z, P.k_yaw[l] = s.gains.k_yaw, P.k_pitch[l] = s.gains.k_pitch;
  P.k_roll[l] = s.gains.k_roll, P.lambda_roll[l] = s.gains.lambda_roll;
  const Disturbance& d = s.disturbance;
  P.wind_x[l] = d.wind.x(), P.wind_y[l] = d.wind.y(), P.wind_z[l] = d.wind.z();
  P.gust_x[l] = d.gust_amplitude.x(), P.gust_y[l] = d.gust_amplitude.y(), P.gust_z[l] = d.gust_amplitude.z();
  P.gust_period[l] = d.gust_period;
}

// The working set of one tile (heap: it is too large for a thread's stack to hold comfortably).
struct Tile {
  TileParams P;
  TileState x, y;
  TileRotation R;
  TileInputs u, u_now;  // a stage's inputs; the inputs at the current state (stage 1)
  TileDerivative k1, k2, k3, k4;
  TileMetrics m;
  Lane gust_sin{};
  std::array<std::uint32_t, L> flags{};
};

// Flies the vehicles `lanes` (indices into runs, at most L, sharing law, dt, duration, limits).
void fly_tile(std::span<const Scenario> runs, std::span<const std::size_t> lanes, const FleetOptions& o,
              std::vector<FleetResult>& out) {
  auto t = std::make_unique<Tile>();
  Tile& T = *t;
  const Scenario& first = runs[lanes[0]];
  const std::size_t n = lanes.size();
  T.P.level = first.sim.law == LawKind::VnhcLevel;
  for (std::size_t l = 0; l < L; ++l) {
    const Scenario& s = runs[lanes[std::min(l, n - 1)]];  // padding repeats the last vehicle
    set_params(T.P, l, s);
    store(T.x, l, initial_state(s));
    T.P.gusts = T.P.gusts || !s.disturbance.gust_amplitude.isZero(0);
  }
  const double dt = first.sim.dt;
  const std::uint64_t total = std::uint64_t(std::llround(first.sim.duration / dt));
  const RegularityLimits lim = first.limits;
  std::vector<SummaryAccumulator> acc;
  acc.reserve(n);
  for (std::size_t l = 0; l < n; ++l) acc.emplace_back(first.sim.law, dt, o.settle_threshold);
  std::array<bool, L> alive{};
  std::array<std::uint64_t, L> steps{};
  std::array<std::uint32_t, L> exit_flags{};
  std::array<Metrics, L> last{};
  std::fill(alive.begin(), alive.begin() + std::ptrdiff_t(n), true);

  // The sample at the current state: its metrics and inputs, added to the summaries.
  const auto law_at = [&](const TileState& y, TileInputs& u) {
    T.P.level ? law<true>(y, T.R, T.P, u) : law<false>(y, T.R, T.P, u);
  };
  const auto derivative_at = [&](const TileState& y, const TileInputs& u, TileDerivative& k) {
    T.P.gusts ? derivative<true>(y, T.R, u, T.P, T.gust_sin, k) : derivative<false>(y, T.R, u, T.P, T.gust_sin, k);
  };
  const auto sample = [&](std::uint64_t k) {
    rotation(T.x, T.R);
    law_at(T.x, T.u_now);
    metrics(T.x, T.R, T.u_now, T.P, lim, T.m, T.flags);
    for (std::size_t l = 0; l < n; ++l) {
      if (!alive[l]) continue;
      last[l] = lane_metrics(T.m, l);
      acc[l].add(double(k) * dt, last[l], Vec3(T.x.px[l], T.x.py[l], T.x.pz[l]), runs[lanes[l]].task.target,
                 Inputs{T.u_now.f[l], Vec3(T.u_now.t1[l], T.u_now.t2[l], T.u_now.t3[l])}, false);
    }
  };
  const auto gusts_at = [&](double ts) {
    if (!T.P.gusts) return;
    for (std::size_t l = 0; l < L; ++l)
      T.gust_sin[l] = std::sin(2.0 * std::numbers::pi * ts / T.P.gust_period[l]);
  };
  // One RK4 stage at state y and time ts: its derivative into k.
  const auto stage = [&](const TileState& y, double ts, TileDerivative& k) {
    rotation(y, T.R);
    law_at(y, T.u);
    gusts_at(ts);
    derivative_at(y, T.u, k);
  };

  sample(0);
  std::size_t running = n;
  bool cancelled = false;
  for (std::uint64_t k = 0; k < total && running > 0; ++k) {
    // A vehicle whose sample left the regular set stops here, as Simulation::step refuses it.
    for (std::size_t l = 0; l < n; ++l)
      if (alive[l] && T.flags[l] != 0) {
        alive[l] = false, exit_flags[l] = T.flags[l], --running;
      }
    if (running == 0) break;
    const double t0 = double(k) * dt, h = 0.5 * dt;
    rotation(T.x, T.R);  // stage 1 at the current state, with the sample's inputs
    gusts_at(t0);
    derivative_at(T.x, T.u_now, T.k1);
    advance(T.x, T.k1, h, T.y);
    stage(T.y, t0 + h, T.k2);
    advance(T.x, T.k2, h, T.y);
    stage(T.y, t0 + h, T.k3);
    advance(T.x, T.k3, dt, T.y);
    stage(T.y, t0 + dt, T.k4);
    rk4_sum(T.k1, T.k2, T.k3, T.k4);
    advance(T.x, T.k1, dt / 6.0, T.y);
    // Commit the vehicles still flying whose step stayed finite; the rest keep their state.
    for (std::size_t l = 0; l < n; ++l) {
      if (!alive[l]) continue;
      const double q2 = T.y.qw[l] * T.y.qw[l] + T.y.qx[l] * T.y.qx[l] + T.y.qy[l] * T.y.qy[l] + T.y.qz[l] * T.y.qz[l];
      const bool ok = finite(T.y.px[l]) && finite(T.y.py[l]) && finite(T.y.pz[l]) && finite(T.y.vx[l]) &&
                      finite(T.y.vy[l]) && finite(T.y.vz[l]) && finite(T.y.qw[l]) && finite(T.y.qx[l]) &&
                      finite(T.y.qy[l]) && finite(T.y.qz[l]) && finite(T.y.wx[l]) && finite(T.y.wy[l]) &&
                      finite(T.y.wz[l]) && q2 != 0.0;
      if (!ok) {
        alive[l] = false, exit_flags[l] = kNonFinite, --running;
        continue;
      }
      State s = load(T.y, l);
      s.q.normalize();
      store(T.x, l, s);
      steps[l] = k + 1;
    }
    sample(k + 1);
    if (o.cancel && (k + 1) % 1024 == 0 && o.cancel->load(std::memory_order_relaxed)) {
      cancelled = true;
      break;
    }
  }
  for (std::size_t l = 0; l < n; ++l) {
    FleetResult& r = out[lanes[l]];
    const Scenario& s = runs[lanes[l]];
    const bool stopped = cancelled && alive[l] && steps[l] < total;
    r.summary = acc[l].finish(double(steps[l]) * dt, exit_flags[l],
                              exit_flags[l] ? describe_regularity(exit_flags[l], last[l], s.limits) : std::string(),
                              stopped);
    r.final_state = load(T.x, l);
    r.steps = steps[l];
    r.tiled = true;
  }
}

FleetResult fly_scalar(const Scenario& s, const FleetOptions& o) {
  FleetResult r;
  r.summary = summarize_scenario(s, RunOptions{o.settle_threshold, o.cancel}, &r.final_state, &r.steps);
  return r;
}

}  // namespace

std::vector<FleetResult> fly_fleet(std::span<const Scenario> runs, const FleetOptions& options) {
  std::vector<FleetResult> out(runs.size());
  // Work items: tiles of vehicles that share what a tile shares, then every other vehicle alone.
  std::vector<std::vector<std::size_t>> items;
  using Key = std::tuple<int, double, double, double, double, double>;
  std::map<Key, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Scenario& s = runs[i];
    if (!fleet_scalar_reason(s).empty()) continue;
    groups[Key{int(s.sim.law), s.sim.dt, s.sim.duration, s.limits.min_abs_s3, s.limits.min_rho, s.limits.max_cond}]
        .push_back(i);
  }
  for (const auto& [key, members] : groups)
    for (std::size_t b = 0; b < members.size(); b += L)
      items.emplace_back(members.begin() + std::ptrdiff_t(b),
                         members.begin() + std::ptrdiff_t(std::min(members.size(), b + L)));
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!fleet_scalar_reason(runs[i]).empty()) items.push_back({i});

  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1, std::memory_order_relaxed)) < items.size();) {
      const std::vector<std::size_t>& lanes = items[k];
      if (items[k].size() == 1 && !fleet_scalar_reason(runs[lanes[0]]).empty())
        out[lanes[0]] = fly_scalar(runs[lanes[0]], options);
      else
        fly_tile(runs, lanes, options, out);
      if (options.on_done) options.on_done(lanes);
    }
  };
  const unsigned threads = std::min<std::size_t>(
      items.size(), options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::jthread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  pool.clear();  // joined: every result is written
  return out;
}

}  // namespace sightline
