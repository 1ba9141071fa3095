#include "core/batch/fleet.hpp"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <thread>
#include <tuple>

#include "core/vehicle/actuators.hpp"
#include "core/vehicle/estimate.hpp"
#include "core/vehicle/plant.hpp"
#include "core/vehicle/rotor_allocation.hpp"
#include "core/laws/lee_se3.hpp"
#include "core/laws/metrics.hpp"
#include "core/laws/vnhc.hpp"
#include "core/laws/vnhc_attract.hpp"
#include "core/run/simulation.hpp"
#include "core/laws/vnhc_station.hpp"

namespace sightline {

bool tiled_law(LawKind law) {
  return law == LawKind::Vnhc || law == LawKind::VnhcLevel || law == LawKind::VnhcAttract || law == LawKind::LeeSe3 ||
         law == LawKind::VnhcStation;
}

std::string fleet_scalar_reason(const Scenario& s) {
  if (!tiled_law(s.sim.law)) return std::string(law_name(s.sim.law)) + " has no closed form written over a tile";
  if (delay_steps(s.estimate, s.sim.dt) > kFleetMaxDelaySteps)
    return "the estimate's delay is more than " + std::to_string(kFleetMaxDelaySteps) + " steps";
  if (s.sim.control_period > 0) return "the input is held (sim.control_period)";
  return "";
}

namespace {

// --- the tiled path ---------------------------------------------------------------------------
// A tile is a structure of arrays. Each kernel below is one loop over its lanes whose body is the
// scalar path's arithmetic for one vehicle: straight-line code that GCC vectorises across
// vehicles. vnhc, vnhc-level and lee-se3 are the scalar path's own functions (core/laws/vnhc.hpp,
// lee_se3.hpp), called per lane; the rest is operation for operation in Eigen's order
// (Simulation, rk4_step, evaluate_metrics, Disturbance::at), so each lane rounds exactly as the
// scalar path does. Lanes past a tile's vehicles repeat its last one and are ignored.

constexpr std::size_t L = kFleetTile;
using Lane = std::array<double, L>;

struct TileState {
  Lane px, py, pz, vx, vy, vz, qw, qx, qy, qz, wx, wy, wz;
};
using TileDerivative = TileState;  // the same 13 components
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
  Lane lambda_z, lambda_yaw, lambda_pitch;          // vnhc-attract (with lambda_roll)
  std::array<Lane, 5> observer;                     // vnhc-station: its observer's gains l0..l4
  Lane kp_z, kd_z, k_radius1, k_radius0, k_radius_i, k_momentum, direction;  // and its radius loop
  Lane k_position, k_velocity, k_attitude, k_rate;  // lee-se3
  Lane ref_radius, ref_phase, ref_rate;              // lee-se3's orbit (orbit_reference_through)
  Lane wind_x, wind_y, wind_z, gust_x, gust_y, gust_z, gust_period;
  bool gusts = false;  // any lane's gust amplitude non-zero
};

// How a tile's rotors deliver the command (one per tile): exactly (Ideal), by RotorSet's
// allocation at every stage (Rotors), or through motors that lag it (Lagging: four speeds more
// per vehicle in the RK4 state).
enum class TileRotors { Ideal, Rotors, Lagging };

// Per vehicle: its RotorSet. mix[r][i]: row r of [f; tau] = mix T; unmix_k[i]: unmix's column k.
struct TileRotorParams {
  std::array<std::array<Lane, 4>, 4> mix;
  std::array<Lane, 4> unmix1, unmix2, unmix3;
  Lane t_min, t_max, k_thrust, rate;  // rate: 1 / time_constant
};
// What a tile's laws see (one per tile): the true state; the state with the step's measurement
// error (Noisy); or the delayed state, with the error if there is one (Delayed).
enum class TileSeen { Truth, Noisy, Delayed };

// p, v, Omega and R of every vehicle: the step's measurement error (Noisy: offsets, and the
// rotation R_seen = R E as E), or what the law sees at a stage (Delayed).
struct TileKinematic {
  Lane px, py, pz, vx, vy, vz, wx, wy, wz;
  Lane r00, r01, r02, r10, r11, r12, r20, r21, r22;
};

// vnhc-station's 16 states of every vehicle (core/laws/vnhc_station.hpp's layout), or their rates.
struct TileLawState {
  Lane vhx, vhy, vhz, w0x, w0y, w0z, w1x, w1y, w1z, w2x, w2y, w2z, w3x, w3y, w3z, xi;
};

// The four rotor speeds of every vehicle, or their rates.
struct TileSpeeds {
  std::array<Lane, 4> w;
};

// The law a tile flies (one per tile).
enum class TileLaw { Vnhc, VnhcLevel, VnhcAttract, LeeSe3, VnhcStation };

// lee-se3's reference angle at a stage: cos and sin of phase + rate t, per lane (libm, outside
// the vector loops, as the scalar path calls it).
struct TileTrig {
  Lane c, s;
};

// One vehicle's values inside a loop body (scalar replacement keeps them in registers).
using One = plant::Rigid<double>;  // p, v, q, Omega: the 13 components
using Rot = kin::Rot<double>;
using Wrench = kin::Wrench<double>;
[[gnu::always_inline]] inline kin::Body<double> body(const One& s) {
  return {s.px, s.py, s.pz, s.vx, s.vy, s.vz, s.wx, s.wy, s.wz};
}

[[gnu::always_inline]] inline One lane(const TileState& x, std::size_t l) {
  return {x.px[l], x.py[l], x.pz[l], x.vx[l], x.vy[l], x.vz[l], x.qw[l], x.qx[l], x.qy[l], x.qz[l],
          x.wx[l], x.wy[l], x.wz[l]};
}
// advance(): x + h k, component by component.
[[gnu::always_inline]] inline One advanced(const TileState& x, const TileDerivative& k, double h, std::size_t l) {
  return {x.px[l] + h * k.px[l], x.py[l] + h * k.py[l], x.pz[l] + h * k.pz[l], x.vx[l] + h * k.vx[l],
          x.vy[l] + h * k.vy[l], x.vz[l] + h * k.vz[l], x.qw[l] + h * k.qw[l], x.qx[l] + h * k.qx[l],
          x.qy[l] + h * k.qy[l], x.qz[l] + h * k.qz[l], x.wx[l] + h * k.wx[l], x.wy[l] + h * k.wy[l],
          x.wz[l] + h * k.wz[l]};
}
[[gnu::always_inline]] inline void put(TileState& x, std::size_t l, const One& s) {
  x.px[l] = s.px, x.py[l] = s.py, x.pz[l] = s.pz, x.vx[l] = s.vx, x.vy[l] = s.vy, x.vz[l] = s.vz;
  x.qw[l] = s.qw, x.qx[l] = s.qx, x.qy[l] = s.qy, x.qz[l] = s.qz, x.wx[l] = s.wx, x.wy[l] = s.wy, x.wz[l] = s.wz;
}

using plant::quat_squared_norm;
using plant::rotation;

// vnhc and vnhc-level (core/laws/vnhc.hpp) for lane l.
template <bool Level>
[[gnu::always_inline]] inline Wrench vnhc(const One& x, const Rot& R, const TileParams& P, std::size_t l) {
  const law::VnhcParams<double> vp{P.law_mass[l], P.gravity[l], P.law_j1[l], P.law_j2[l], P.law_j3[l],
                                   P.tx[l],       P.ty[l],      P.tz[l],     P.k_z[l],    P.k_yaw[l],
                                   P.k_pitch[l],  P.k_roll[l],  P.lambda_roll[l]};
  return law::vnhc_wrench<Level>(body(x), R, vp);
}

using V3 = kin::V3<double>;

// lee_se3 (core/laws/lee_se3.hpp) for lane l, whose reference angle's cos and sin are c, s.
[[gnu::always_inline]] inline Wrench lee(const One& x, const Rot& R, const TileParams& P, std::size_t l, double c, double s) {
  const law::LeeParams<double> lp{P.law_mass[l],  P.gravity[l],    P.law_j1[l],     P.law_j2[l],     P.law_j3[l],
                                  P.tx[l],        P.ty[l],         P.tz[l],         P.altitude[l],   P.k_position[l],
                                  P.k_velocity[l], P.k_attitude[l], P.k_rate[l],    P.ref_radius[l], P.ref_rate[l]};
  return law::lee_wrench(body(x), R, lp, c, s);
}

// vnhc-attract (core/laws/vnhc_attract.hpp) for lane l; with Station, vnhc-station's inner loop.
using StationTerms = law::StationTerms<double>;
template <bool Station>
[[gnu::always_inline]] inline Wrench attract_law(const One& x, const Rot& R, const TileParams& P, std::size_t l,
                                                 const StationTerms& st) {
  const law::AttractParams<double> ap{P.law_mass[l],   P.gravity[l],    P.law_j1[l],      P.law_j2[l],
                                      P.law_j3[l],     P.tx[l],         P.ty[l],          P.tz[l],
                                      P.altitude[l],   P.k_z[l],        P.k_yaw[l],       P.k_pitch[l],
                                      P.k_roll[l],     P.lambda_z[l],   P.lambda_yaw[l],  P.lambda_pitch[l],
                                      P.lambda_roll[l]};
  return law::attract_wrench<Station>(body(x), R, ap, st);
}

[[gnu::always_inline]] inline Wrench attract(const One& x, const Rot& R, const TileParams& P, std::size_t l) {
  return attract_law<false>(x, R, P, l, StationTerms{});
}

// --- vnhc-station (core/laws/vnhc_station.cpp) over a tile ---
// Its 16 states for one vehicle: the observer's v_hat and w0..w3, the radius integral xi.
using Z = law::StationZ<double>;

[[gnu::always_inline]] inline Z lane_z(const TileLawState& z, std::size_t l) { return {z.vhx[l], z.vhy[l], z.vhz[l], z.w0x[l], z.w0y[l], z.w0z[l], z.w1x[l], z.w1y[l], z.w1z[l], z.w2x[l], z.w2y[l], z.w2z[l], z.w3x[l], z.w3y[l], z.w3z[l], z.xi[l]}; }
[[gnu::always_inline]] inline Z advanced_z(const TileLawState& z, const TileLawState& k, double h, std::size_t l) {
  return {z.vhx[l] + h * k.vhx[l], z.vhy[l] + h * k.vhy[l], z.vhz[l] + h * k.vhz[l], z.w0x[l] + h * k.w0x[l], z.w0y[l] + h * k.w0y[l], z.w0z[l] + h * k.w0z[l], z.w1x[l] + h * k.w1x[l], z.w1y[l] + h * k.w1y[l], z.w1z[l] + h * k.w1z[l], z.w2x[l] + h * k.w2x[l], z.w2y[l] + h * k.w2y[l], z.w2z[l] + h * k.w2z[l], z.w3x[l] + h * k.w3x[l], z.w3y[l] + h * k.w3y[l], z.w3z[l] + h * k.w3z[l], z.xi[l] + h * k.xi[l]};
}
[[gnu::always_inline]] inline void put_z(TileLawState& z, std::size_t l, const Z& v) {
  z.vhx[l] = v.vhx;
  z.vhy[l] = v.vhy;
  z.vhz[l] = v.vhz;
  z.w0x[l] = v.w0x;
  z.w0y[l] = v.w0y;
  z.w0z[l] = v.w0z;
  z.w1x[l] = v.w1x;
  z.w1y[l] = v.w1y;
  z.w1z[l] = v.w1z;
  z.w2x[l] = v.w2x;
  z.w2y[l] = v.w2y;
  z.w2z[l] = v.w2z;
  z.w3x[l] = v.w3x;
  z.w3y[l] = v.w3y;
  z.w3z[l] = v.w3z;
  z.xi[l] = v.xi;
}

// vnhc-station (core/laws/vnhc_station.hpp) for lane l: its constants, its inputs, its state's rate.
[[gnu::always_inline]] inline law::StationParams<double> station_params(const TileParams& P, std::size_t l) {
  const law::AttractParams<double> ap{P.law_mass[l],   P.gravity[l],    P.law_j1[l],      P.law_j2[l],
                                      P.law_j3[l],     P.tx[l],         P.ty[l],          P.tz[l],
                                      P.altitude[l],   P.k_z[l],        P.k_yaw[l],       P.k_pitch[l],
                                      P.k_roll[l],     P.lambda_z[l],   P.lambda_yaw[l],  P.lambda_pitch[l],
                                      P.lambda_roll[l]};
  return {ap,          P.observer[0][l], P.observer[1][l], P.observer[2][l], P.observer[3][l],
          P.observer[4][l], P.kp_z[l],   P.kd_z[l],        P.k_radius1[l],   P.k_radius0[l],
          P.k_radius_i[l],  P.k_momentum[l], P.ref_radius[l], P.direction[l]};
}
[[gnu::always_inline]] inline Wrench station(const One& x, const Rot& R, const TileParams& P, const Z& z, std::size_t l) {
  const kin::Body<double> b = body(x);
  const law::StationParams<double> sp = station_params(P, l);
  return law::station_wrench(b, R, sp, law::station_roll(b, R, sp, z));
}
[[gnu::always_inline]] inline Z station_rate(const One& x, const Rot& R, const Wrench& u, const TileParams& P,
                                             const Z& z, std::size_t l) {
  return law::station_rate(body(x), R, u, station_params(P, l), z);
}

template <TileLaw Law>
[[gnu::always_inline]] inline Wrench law(const One& x, const Rot& R, const TileParams& P, const TileTrig& trig,
                                         std::size_t l) {
  if constexpr (Law == TileLaw::LeeSe3)
    return lee(x, R, P, l, trig.c[l], trig.s[l]);
  else if constexpr (Law == TileLaw::VnhcAttract)
    return attract(x, R, P, l);
  else
    return vnhc<Law == TileLaw::VnhcLevel>(x, R, P, l);
}

// plant::derivative (core/vehicle/plant.hpp) with Disturbance::at(t) (gust_sin[l]: its sine at
// this stage, with Gusts), into lane l of d.
template <bool Gusts>
[[gnu::always_inline]] inline void derivative(const One& x, const Rot& R, const Wrench& u, const TileParams& P,
                                              const Lane& gust_sin, std::size_t l, TileDerivative& d) {
  double fx = P.wind_x[l], fy = P.wind_y[l], fz = P.wind_z[l];
  if constexpr (Gusts) {
    fx = P.wind_x[l] + P.gust_x[l] * gust_sin[l];
    fy = P.wind_y[l] + P.gust_y[l] * gust_sin[l];
    fz = P.wind_z[l] + P.gust_z[l] * gust_sin[l];
  }
  const plant::Airframe<double> frame{P.mass[l], P.gravity[l], P.j1[l], P.j2[l], P.j3[l]};
  put(d, l, plant::derivative(x, R, u, fx, fy, fz, frame));
}

using Q4 = plant::Q4<double>;
inline Q4 lane4(const std::array<Lane, 4>& v, std::size_t l) { return {v[0][l], v[1][l], v[2][l], v[3][l]}; }
// Lane l's rotors (core/vehicle/rotor_allocation.hpp).
[[gnu::always_inline]] inline plant::Rotors<double> rotors_of(const TileRotorParams& P, std::size_t l) {
  const auto row = [&](int r) { return Q4{P.mix[r][0][l], P.mix[r][1][l], P.mix[r][2][l], P.mix[r][3][l]}; };
  return {row(0), row(1), row(2), row(3), lane4(P.unmix1, l), lane4(P.unmix2, l), lane4(P.unmix3, l),
          P.t_min[l], P.t_max[l], P.k_thrust[l], P.rate[l]};
}

// What the airframe feels of command u at a stage whose rotor speeds are `speed` (Lagging), and
// the speeds' rates into w_dot: Simulation::integrate's deliver.
template <TileRotors Rotors>
[[gnu::always_inline]] inline Wrench deliver(const Wrench& u, const TileRotorParams& P, const Q4& speed, Q4& w_dot,
                                             std::size_t l) {
  if constexpr (Rotors == TileRotors::Ideal) {
    return u;
  } else if constexpr (Rotors == TileRotors::Rotors) {
    const plant::Rotors<double> r = rotors_of(P, l);
    return plant::rotor_wrench(plant::allocate(u, r).thrust, r);
  } else {
    return plant::lagging_wrench(u, rotors_of(P, l), speed, w_dot);
  }
}

inline bool finite(double v) { return std::abs(v) <= DBL_MAX; }  // false for inf and NaN; vectorises

// The working set of one tile (heap: too large for a thread's stack to hold comfortably).
struct Tile {
  TileParams P;
  TileState x, y;
  TileInputs u_now;  // the inputs at the current state (the sample's; RK4's stage 1)
  TileDerivative k1, k2, k3, k4;
  TileMetrics m;
  Lane gust_sin{};
  TileTrig trig{};  // lee-se3's reference angle at the stage (or sample) being computed
  // The lanes the loops run over: the tile's vehicles rounded up to 8 (two AVX2 vectors), so a
  // group of a few vehicles does not pay for 64.
  std::size_t lanes = L;
  Lane commit{};  // 1: the lane takes y as its new state
  Lane saturated{};  // 1: the sample's command did not fit the rotors
  TileRotorParams rotors;
  TileSpeeds w, w_y, wk1, wk2, wk3, wk4;  // the speeds, as x, y, k1..k4 (Lagging)
  TileLawState z, z_y, zk1, zk2, zk3, zk4;  // vnhc-station's states, as x, y, k1..k4
  TileKinematic error;                    // Noisy
  std::array<TileKinematic, 3> seen;      // Delayed: at the step's start, middle and end
  std::array<std::uint32_t, L> flags{};
};

// The kernels. With GCC each is cloned for AVX2 (four lanes a vector, picked at load time) and
// for the baseline; neither uses FMA, so a lane rounds as the scalar path does on either. Not
// under the sanitizers (their runtimes start after ifunc resolvers run) nor with clang (the
// fuzz build), which compile the baseline alone.
#if defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define SIGHTLINE_FLEET_KERNEL [[gnu::target_clones("avx2", "default")]]
#else
#define SIGHTLINE_FLEET_KERNEL
#endif
// The lanes of a tile never alias: let GCC vectorise without runtime alias checks.
#if defined(__GNUC__) && !defined(__clang__)
#define SIGHTLINE_IVDEP _Pragma("GCC ivdep")
#else
#define SIGHTLINE_IVDEP
#endif

// What the law sees of stage state (y, R) at stage point `point` (0, 1, 2: the step's start,
// middle, end): Simulation::seen_at.
struct Seen {
  One x;  // p, v and Omega (q unused)
  Rot R;
};
template <TileSeen S>
[[gnu::always_inline]] inline Seen seen_by_law(const Tile& T, int point, const One& y, const Rot& R, std::size_t l) {
  static_assert(S != TileSeen::Truth, "the truth is (y, R) itself: no copy (an aggregate copy stops vectorising)");
  if constexpr (S == TileSeen::Noisy) {
    const TileKinematic& e = T.error;
    Seen s;  // member by member: an aggregate copy would keep the loop from vectorising
    s.x.px = y.px + e.px[l], s.x.py = y.py + e.py[l], s.x.pz = y.pz + e.pz[l];
    s.x.vx = y.vx + e.vx[l], s.x.vy = y.vy + e.vy[l], s.x.vz = y.vz + e.vz[l];
    s.x.qw = y.qw, s.x.qx = y.qx, s.x.qy = y.qy, s.x.qz = y.qz;
    s.x.wx = y.wx + e.wx[l], s.x.wy = y.wy + e.wy[l], s.x.wz = y.wz + e.wz[l];
    s.R = kin::times(R, Rot{e.r00[l], e.r01[l], e.r02[l], e.r10[l], e.r11[l], e.r12[l], e.r20[l], e.r21[l], e.r22[l]});
    return s;
  } else {
    const TileKinematic& k = T.seen[std::size_t(point)];
    Seen s;
    s.x.px = k.px[l], s.x.py = k.py[l], s.x.pz = k.pz[l], s.x.vx = k.vx[l], s.x.vy = k.vy[l], s.x.vz = k.vz[l];
    s.x.qw = y.qw, s.x.qx = y.qx, s.x.qy = y.qy, s.x.qz = y.qz;
    s.x.wx = k.wx[l], s.x.wy = k.wy[l], s.x.wz = k.wz[l];
    s.R = {k.r00[l], k.r01[l], k.r02[l], k.r10[l], k.r11[l], k.r12[l], k.r20[l], k.r21[l], k.r22[l]};
    return s;
  }
}

// The sample at the current state: the law's inputs (stage 1 of the next step) and the metrics.
template <TileLaw Law, TileRotors Rotors, TileSeen S>
SIGHTLINE_FLEET_KERNEL void sample_kernel(Tile& T) {
SIGHTLINE_IVDEP
  for (std::size_t l = 0; l < T.lanes; ++l) {
    const One x = lane(T.x, l);
    const Rot R = rotation(x);
    Wrench u;
    if constexpr (Law == TileLaw::VnhcStation) {
      if constexpr (S == TileSeen::Truth) {
        u = station(x, R, T.P, lane_z(T.z, l), l);
      } else {
        const Seen seen = seen_by_law<S>(T, 0, x, R, l);
        u = station(seen.x, seen.R, T.P, lane_z(T.z, l), l);
      }
    } else if constexpr (S == TileSeen::Truth) {
      u = law<Law>(x, R, T.P, T.trig, l);
    } else {
      const Seen seen = seen_by_law<S>(T, 0, x, R, l);
      u = law<Law>(seen.x, seen.R, T.P, T.trig, l);
    }
    T.u_now.f[l] = u.f, T.u_now.t1[l] = u.t1, T.u_now.t2[l] = u.t2, T.u_now.t3[l] = u.t3;
    if constexpr (Rotors != TileRotors::Ideal) T.saturated[l] = plant::allocate(u, rotors_of(T.rotors, l)).saturated ? 1.0 : 0.0;
    // evaluate_metrics (core/laws/metrics.hpp)
    const law::PointingMetrics<double> pm =
        law::pointing_metrics(body(x), R, T.P.tx[l], T.P.ty[l], T.P.tz[l], T.P.altitude[l]);
    TileMetrics& m = T.m;
    m.mu_z[l] = pm.mu_z, m.mu_yaw[l] = pm.mu_yaw, m.mu_pitch[l] = pm.mu_pitch;
    m.e_pt[l] = pm.e_pt, m.e_z[l] = pm.e_z, m.rho[l] = pm.rho, m.s3[l] = pm.s3;
    m.norm_a[l] = pm.norm_a, m.norm_inv[l] = pm.norm_inv;
  }
  for (std::size_t l = 0; l < T.lanes; ++l) T.m.cond[l] = T.m.norm_a[l] * T.m.norm_inv[l];
}

// One RK4 stage: its state x + h k_prev (or x itself, First), its inputs (the sample's, First,
// or the law's) and the derivative into k.
template <TileLaw Law, TileRotors Rotors, TileSeen S, bool Gusts, bool First>
SIGHTLINE_FLEET_KERNEL void stage_kernel(Tile& T, const TileDerivative& k_prev, const TileSpeeds& wk_prev,
                                         const TileLawState& zk_prev, double h, int point, TileDerivative& k,
                                         TileSpeeds& wk, TileLawState& zk) {
SIGHTLINE_IVDEP
  for (std::size_t l = 0; l < T.lanes; ++l) {
    const One y = First ? lane(T.x, l) : advanced(T.x, k_prev, h, l);
    const Rot R = rotation(y);
    Wrench u;
    if constexpr (Law == TileLaw::VnhcStation) {  // the law and its state's rate, at what it sees
      const Z zs = First ? lane_z(T.z, l) : advanced_z(T.z, zk_prev, h, l);
      if constexpr (S == TileSeen::Truth) {
        u = First ? Wrench{T.u_now.f[l], T.u_now.t1[l], T.u_now.t2[l], T.u_now.t3[l]} : station(y, R, T.P, zs, l);
        put_z(zk, l, station_rate(y, R, u, T.P, zs, l));
      } else {
        const Seen seen = seen_by_law<S>(T, point, y, R, l);
        u = First ? Wrench{T.u_now.f[l], T.u_now.t1[l], T.u_now.t2[l], T.u_now.t3[l]}
                  : station(seen.x, seen.R, T.P, zs, l);
        put_z(zk, l, station_rate(seen.x, seen.R, u, T.P, zs, l));
      }
    } else if constexpr (First) {
      u = Wrench{T.u_now.f[l], T.u_now.t1[l], T.u_now.t2[l], T.u_now.t3[l]};
    } else if constexpr (S == TileSeen::Truth) {
      u = law<Law>(y, R, T.P, T.trig, l);
    } else {
      const Seen seen = seen_by_law<S>(T, point, y, R, l);
      u = law<Law>(seen.x, seen.R, T.P, T.trig, l);
    }
    Q4 speed{}, w_dot{};
    if constexpr (Rotors == TileRotors::Lagging) {
      const Q4 w = lane4(T.w.w, l);
      speed = First ? w : w + h * lane4(wk_prev.w, l);
    }
    derivative<Gusts>(y, R, deliver<Rotors>(u, T.rotors, speed, w_dot, l), T.P, T.gust_sin, l, k);
    if constexpr (Rotors == TileRotors::Lagging)
      wk.w[0][l] = w_dot.a, wk.w[1][l] = w_dot.b, wk.w[2][l] = w_dot.c, wk.w[3][l] = w_dot.d;
  }
}

// The rotor speeds' end of step (Lagging): w + dt/6 (k1 + 2 k2 + 2 k3 + k4); a lane whose speeds
// are not finite does not commit.
SIGHTLINE_FLEET_KERNEL void speeds_end_kernel(Tile& T, double dt) {
  const double h = dt / 6.0;
SIGHTLINE_IVDEP
  for (std::size_t l = 0; l < T.lanes; ++l) {
    double zero = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double w = T.w.w[i][l] + h * (T.wk1.w[i][l] + 2 * T.wk2.w[i][l] + 2 * T.wk3.w[i][l] + T.wk4.w[i][l]);
      T.w_y.w[i][l] = w;
      zero += w * 0.0;
    }
    T.commit[l] = zero == 0.0 ? T.commit[l] : 0.0;
  }
}

// The step's end: y = x + dt/6 (k1 + 2 k2 + 2 k3 + k4), normalised; commit[l] = 0 where it is
// not finite (the scalar path then refuses the step).
SIGHTLINE_FLEET_KERNEL void end_kernel(Tile& T, double dt) {
  const double h = dt / 6.0;
SIGHTLINE_IVDEP
  for (std::size_t l = 0; l < T.lanes; ++l) {
    const auto sum = [&](const Lane& a, const Lane& b, const Lane& c, const Lane& d) {
      return a[l] + 2 * b[l] + 2 * c[l] + d[l];
    };
    One y;  // x + (dt / 6) sum, as rk4_step adds it
    y.px = T.x.px[l] + h * sum(T.k1.px, T.k2.px, T.k3.px, T.k4.px);
    y.py = T.x.py[l] + h * sum(T.k1.py, T.k2.py, T.k3.py, T.k4.py);
    y.pz = T.x.pz[l] + h * sum(T.k1.pz, T.k2.pz, T.k3.pz, T.k4.pz);
    y.vx = T.x.vx[l] + h * sum(T.k1.vx, T.k2.vx, T.k3.vx, T.k4.vx);
    y.vy = T.x.vy[l] + h * sum(T.k1.vy, T.k2.vy, T.k3.vy, T.k4.vy);
    y.vz = T.x.vz[l] + h * sum(T.k1.vz, T.k2.vz, T.k3.vz, T.k4.vz);
    y.qw = T.x.qw[l] + h * sum(T.k1.qw, T.k2.qw, T.k3.qw, T.k4.qw);
    y.qx = T.x.qx[l] + h * sum(T.k1.qx, T.k2.qx, T.k3.qx, T.k4.qx);
    y.qy = T.x.qy[l] + h * sum(T.k1.qy, T.k2.qy, T.k3.qy, T.k4.qy);
    y.qz = T.x.qz[l] + h * sum(T.k1.qz, T.k2.qz, T.k3.qz, T.k4.qz);
    y.wx = T.x.wx[l] + h * sum(T.k1.wx, T.k2.wx, T.k3.wx, T.k4.wx);
    y.wy = T.x.wy[l] + h * sum(T.k1.wy, T.k2.wy, T.k3.wy, T.k4.wy);
    y.wz = T.x.wz[l] + h * sum(T.k1.wz, T.k2.wz, T.k3.wz, T.k4.wz);
    const double q2 = quat_squared_norm(y);
    // Finite iff every component times zero is zero (inf and NaN give NaN): no branch.
    const double zero = (y.px * 0.0 + y.py * 0.0 + y.pz * 0.0) + (y.vx * 0.0 + y.vy * 0.0 + y.vz * 0.0) +
                        (y.qw * 0.0 + y.qx * 0.0 + y.qy * 0.0 + y.qz * 0.0) + (y.wx * 0.0 + y.wy * 0.0 + y.wz * 0.0);
    const bool ok = zero == 0.0 && q2 > 0.0 && q2 <= DBL_MAX;  // as rk4_step refuses a zero or overflowing q
    const double n = std::sqrt(q2);  // Quaternion::normalize()
    y.qw = y.qw / n, y.qx = y.qx / n, y.qy = y.qy / n, y.qz = y.qz / n;
    put(T.y, l, y);
    T.commit[l] = ok ? 1.0 : 0.0;
  }
}

// vnhc-station's states at the step's end: z + dt/6 (k1 + 2 k2 + 2 k3 + k4); a lane whose states are
// not finite does not commit.
SIGHTLINE_FLEET_KERNEL void law_state_end_kernel(Tile& T, double dt) {
  const double h = dt / 6.0;
SIGHTLINE_IVDEP
  for (std::size_t l = 0; l < T.lanes; ++l) {
    const double vhx = T.z.vhx[l] + h * (T.zk1.vhx[l] + 2 * T.zk2.vhx[l] + 2 * T.zk3.vhx[l] + T.zk4.vhx[l]);
    const double vhy = T.z.vhy[l] + h * (T.zk1.vhy[l] + 2 * T.zk2.vhy[l] + 2 * T.zk3.vhy[l] + T.zk4.vhy[l]);
    const double vhz = T.z.vhz[l] + h * (T.zk1.vhz[l] + 2 * T.zk2.vhz[l] + 2 * T.zk3.vhz[l] + T.zk4.vhz[l]);
    const double w0x = T.z.w0x[l] + h * (T.zk1.w0x[l] + 2 * T.zk2.w0x[l] + 2 * T.zk3.w0x[l] + T.zk4.w0x[l]);
    const double w0y = T.z.w0y[l] + h * (T.zk1.w0y[l] + 2 * T.zk2.w0y[l] + 2 * T.zk3.w0y[l] + T.zk4.w0y[l]);
    const double w0z = T.z.w0z[l] + h * (T.zk1.w0z[l] + 2 * T.zk2.w0z[l] + 2 * T.zk3.w0z[l] + T.zk4.w0z[l]);
    const double w1x = T.z.w1x[l] + h * (T.zk1.w1x[l] + 2 * T.zk2.w1x[l] + 2 * T.zk3.w1x[l] + T.zk4.w1x[l]);
    const double w1y = T.z.w1y[l] + h * (T.zk1.w1y[l] + 2 * T.zk2.w1y[l] + 2 * T.zk3.w1y[l] + T.zk4.w1y[l]);
    const double w1z = T.z.w1z[l] + h * (T.zk1.w1z[l] + 2 * T.zk2.w1z[l] + 2 * T.zk3.w1z[l] + T.zk4.w1z[l]);
    const double w2x = T.z.w2x[l] + h * (T.zk1.w2x[l] + 2 * T.zk2.w2x[l] + 2 * T.zk3.w2x[l] + T.zk4.w2x[l]);
    const double w2y = T.z.w2y[l] + h * (T.zk1.w2y[l] + 2 * T.zk2.w2y[l] + 2 * T.zk3.w2y[l] + T.zk4.w2y[l]);
    const double w2z = T.z.w2z[l] + h * (T.zk1.w2z[l] + 2 * T.zk2.w2z[l] + 2 * T.zk3.w2z[l] + T.zk4.w2z[l]);
    const double w3x = T.z.w3x[l] + h * (T.zk1.w3x[l] + 2 * T.zk2.w3x[l] + 2 * T.zk3.w3x[l] + T.zk4.w3x[l]);
    const double w3y = T.z.w3y[l] + h * (T.zk1.w3y[l] + 2 * T.zk2.w3y[l] + 2 * T.zk3.w3y[l] + T.zk4.w3y[l]);
    const double w3z = T.z.w3z[l] + h * (T.zk1.w3z[l] + 2 * T.zk2.w3z[l] + 2 * T.zk3.w3z[l] + T.zk4.w3z[l]);
    const double xi = T.z.xi[l] + h * (T.zk1.xi[l] + 2 * T.zk2.xi[l] + 2 * T.zk3.xi[l] + T.zk4.xi[l]);
    T.z_y.vhx[l] = vhx; T.z_y.vhy[l] = vhy; T.z_y.vhz[l] = vhz; T.z_y.w0x[l] = w0x; T.z_y.w0y[l] = w0y; T.z_y.w0z[l] = w0z; T.z_y.w1x[l] = w1x; T.z_y.w1y[l] = w1y; T.z_y.w1z[l] = w1z; T.z_y.w2x[l] = w2x; T.z_y.w2y[l] = w2y; T.z_y.w2z[l] = w2z; T.z_y.w3x[l] = w3x; T.z_y.w3y[l] = w3y; T.z_y.w3z[l] = w3z; T.z_y.xi[l] = xi;
    const double zero = vhx * 0.0 + vhy * 0.0 + vhz * 0.0 + w0x * 0.0 + w0y * 0.0 + w0z * 0.0 + w1x * 0.0 + w1y * 0.0 + w1z * 0.0 + w2x * 0.0 + w2y * 0.0 + w2z * 0.0 + w3x * 0.0 + w3y * 0.0 + w3z * 0.0 + xi * 0.0;
    T.commit[l] = zero == 0.0 ? T.commit[l] : 0.0;
  }
}

// x = y on the lanes that commit.
SIGHTLINE_FLEET_KERNEL void commit_kernel(Tile& T) {
  const auto one = [&](Lane& x, const Lane& y) {
    for (std::size_t l = 0; l < T.lanes; ++l) x[l] = T.commit[l] != 0.0 ? y[l] : x[l];
  };
  one(T.x.px, T.y.px), one(T.x.py, T.y.py), one(T.x.pz, T.y.pz), one(T.x.vx, T.y.vx), one(T.x.vy, T.y.vy);
  one(T.x.vz, T.y.vz), one(T.x.qw, T.y.qw), one(T.x.qx, T.y.qx), one(T.x.qy, T.y.qy), one(T.x.qz, T.y.qz);
  one(T.x.wx, T.y.wx), one(T.x.wy, T.y.wy), one(T.x.wz, T.y.wz);
}

// vnhc-station's states too.
SIGHTLINE_FLEET_KERNEL void commit_law_state_kernel(Tile& T) {
  const auto one = [&](Lane& x, const Lane& y) {
    for (std::size_t l = 0; l < T.lanes; ++l) x[l] = T.commit[l] != 0.0 ? y[l] : x[l];
  };
  one(T.z.vhx, T.z_y.vhx);
  one(T.z.vhy, T.z_y.vhy);
  one(T.z.vhz, T.z_y.vhz);
  one(T.z.w0x, T.z_y.w0x);
  one(T.z.w0y, T.z_y.w0y);
  one(T.z.w0z, T.z_y.w0z);
  one(T.z.w1x, T.z_y.w1x);
  one(T.z.w1y, T.z_y.w1y);
  one(T.z.w1z, T.z_y.w1z);
  one(T.z.w2x, T.z_y.w2x);
  one(T.z.w2y, T.z_y.w2y);
  one(T.z.w2z, T.z_y.w2z);
  one(T.z.w3x, T.z_y.w3x);
  one(T.z.w3y, T.z_y.w3y);
  one(T.z.w3z, T.z_y.w3z);
  one(T.z.xi, T.z_y.xi);
}

// The speeds too (Lagging).
SIGHTLINE_FLEET_KERNEL void commit_speeds_kernel(Tile& T) {
  for (int i = 0; i < 4; ++i)
    for (std::size_t l = 0; l < T.lanes; ++l) T.w.w[i][l] = T.commit[l] != 0.0 ? T.w_y.w[i][l] : T.w.w[i][l];
}

// regularity_flags, with Simulation's non-finite input check (integer flags: a loop of their own).
void regularity(Tile& T, const RegularityLimits& lim) {
  const TileMetrics& m = T.m;
  const TileInputs& u = T.u_now;
  for (std::size_t l = 0; l < T.lanes; ++l) {
    const bool all_finite = finite(m.e_pt[l]) && finite(m.e_z[l]) && finite(m.mu_z[l]) && finite(m.mu_yaw[l]) &&
                            finite(m.mu_pitch[l]) && finite(m.rho[l]) && finite(m.s3[l]) && finite(u.f[l]) &&
                            finite(u.t1[l]) && finite(u.t2[l]) && finite(u.t3[l]);
    std::uint32_t f = all_finite ? 0u : std::uint32_t(kNonFinite);
    if (!(std::abs(m.s3[l]) >= lim.min_abs_s3)) f |= kS3Low;
    if (!(m.rho[l] >= lim.min_rho)) f |= kRhoLow;
    if (!(m.cond[l] <= lim.max_cond)) f |= kCondHigh;
    T.flags[l] = f;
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
  P.lambda_z[l] = s.gains.lambda_z, P.lambda_yaw[l] = s.gains.lambda_yaw, P.lambda_pitch[l] = s.gains.lambda_pitch;
  const law::StationConstants sc = law::station_constants(s.gains);  // vnhc-station's
  for (std::size_t k = 0; k < 5; ++k) P.observer[k][l] = sc.l[k];
  P.kp_z[l] = sc.kp_z, P.kd_z[l] = sc.kd_z;
  P.k_radius1[l] = sc.k1, P.k_radius0[l] = sc.k0, P.k_radius_i[l] = sc.ki;
  P.k_momentum[l] = sc.k_momentum;
  P.k_position[l] = s.gains.k_position, P.k_velocity[l] = s.gains.k_velocity;
  P.k_attitude[l] = s.gains.k_attitude, P.k_rate[l] = s.gains.k_rate;
  const OrbitReference ref = orbit_reference_through(initial_state(s), s.task);  // as Simulation::reset
  P.ref_radius[l] = ref.radius, P.ref_phase[l] = ref.phase, P.ref_rate[l] = ref.rate;
  P.direction[l] = ref.rate < 0 ? -1.0 : 1.0;
  const Disturbance& d = s.disturbance;
  P.wind_x[l] = d.wind.x(), P.wind_y[l] = d.wind.y(), P.wind_z[l] = d.wind.z();
  P.gust_x[l] = d.gust_amplitude.x(), P.gust_y[l] = d.gust_amplitude.y(), P.gust_z[l] = d.gust_amplitude.z();
  P.gust_period[l] = d.gust_period;
}

void set_rotors(TileRotorParams& P, std::size_t l, const Scenario& s) {
  const plant::Rotors<double> r = RotorSet(s.actuators).plain();
  const plant::Q4<double>* rows[4] = {&r.mix0, &r.mix1, &r.mix2, &r.mix3};
  for (std::size_t row = 0; row < 4; ++row) {
    P.mix[row][0][l] = rows[row]->a, P.mix[row][1][l] = rows[row]->b;
    P.mix[row][2][l] = rows[row]->c, P.mix[row][3][l] = rows[row]->d;
  }
  const auto put4 = [&](std::array<Lane, 4>& to, const plant::Q4<double>& q) {
    to[0][l] = q.a, to[1][l] = q.b, to[2][l] = q.c, to[3][l] = q.d;
  };
  put4(P.unmix1, r.unmix1), put4(P.unmix2, r.unmix2), put4(P.unmix3, r.unmix3);
  P.t_min[l] = r.t_min, P.t_max[l] = r.t_max, P.k_thrust[l] = r.k_thrust, P.rate[l] = r.rate;
}

TileSeen tile_seen(const Scenario& s) {
  return delay_steps(s.estimate, s.sim.dt) > 0 ? TileSeen::Delayed
         : s.estimate.noisy()                  ? TileSeen::Noisy
                                               : TileSeen::Truth;
}

void store_kinematic(TileKinematic& k, std::size_t l, const Vec3& p, const Vec3& v, const Mat3& R, const Vec3& w) {
  k.px[l] = p.x(), k.py[l] = p.y(), k.pz[l] = p.z(), k.vx[l] = v.x(), k.vy[l] = v.y(), k.vz[l] = v.z();
  k.wx[l] = w.x(), k.wy[l] = w.y(), k.wz[l] = w.z();
  k.r00[l] = R(0, 0), k.r01[l] = R(0, 1), k.r02[l] = R(0, 2), k.r10[l] = R(1, 0), k.r11[l] = R(1, 1);
  k.r12[l] = R(1, 2), k.r20[l] = R(2, 0), k.r21[l] = R(2, 1), k.r22[l] = R(2, 2);
}

// What each vehicle's law sees over the step from sample `step`, as Simulation::draw_estimate and
// seen_at compute it: the step's error, and (Delayed) the delayed states at the step's start,
// middle and end with the error applied. Scalar: libm and the delay lines, once a step.
template <TileSeen S>
void draw_seen(Tile& T, std::span<const EstimateModel> est, std::span<const DelayLine> delay, std::uint64_t step) {
  if constexpr (S != TileSeen::Truth)
    for (std::size_t l = 0; l < T.lanes; ++l) {
      const MeasurementError e = est[l].noisy() ? draw_error(est[l], step) : MeasurementError{};
      const Mat3 E = e.q.toRotationMatrix();
      if constexpr (S == TileSeen::Noisy) {
        store_kinematic(T.error, l, e.p, e.v, E, e.omega);
      } else {
        for (int i = 0; i < 3; ++i) {
          KinematicState<double> k = to_kinematic(delay[l].at(0.5 * i));
          if (est[l].noisy()) k = {k.p + e.p, k.v + e.v, kin::times(k.R, E), k.omega + e.omega};
          store_kinematic(T.seen[std::size_t(i)], l, k.p, k.v, k.R, k.omega);
        }
      }
    }
}

TileRotors tile_rotors(const Scenario& s) {
  return is_ideal(s.actuators) ? TileRotors::Ideal : is_lagging(s.actuators) ? TileRotors::Lagging : TileRotors::Rotors;
}

// Flies the vehicles `lanes` (indices into runs, at most L, sharing law, rotor kind, dt, duration,
// limits).
template <TileLaw Law, TileRotors Rotors, TileSeen S>
void fly_tile(std::span<const Scenario> runs, std::span<const std::size_t> lanes, const FleetOptions& o,
              std::vector<FleetResult>& out) {
  auto t = std::make_unique<Tile>();
  Tile& T = *t;
  const Scenario& first = runs[lanes[0]];
  const std::size_t n = lanes.size();
  T.lanes = std::min(L, (n + 7) / 8 * 8);
  std::vector<EstimateModel> est(S == TileSeen::Truth ? 0 : L);
  std::vector<DelayLine> delay(S == TileSeen::Delayed ? L : 0);
  for (std::size_t l = 0; l < L; ++l) {
    const Scenario& s = runs[lanes[std::min(l, n - 1)]];  // padding repeats the last vehicle
    if constexpr (S != TileSeen::Truth) est[l] = s.estimate;
    if constexpr (S == TileSeen::Delayed) delay[l].reset(initial_state(s), delay_steps(s.estimate, s.sim.dt));
    set_params(T.P, l, s);
    if constexpr (Rotors != TileRotors::Ideal) set_rotors(T.rotors, l, s);
    store(T.x, l, initial_state(s));
    if constexpr (Law == TileLaw::VnhcStation) {  // station_initial_state: v_hat = v, the rest zero
      const State x0 = initial_state(s);
      T.z.vhx[l] = x0.v.x(), T.z.vhy[l] = x0.v.y(), T.z.vhz[l] = x0.v.z();
    }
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
  std::fill(alive.begin(), alive.begin() + std::ptrdiff_t(n), true);

  const bool gusts = T.P.gusts;
  const auto trig_at = [&](double ts) {  // Simulation's lee-se3 calls cos and sin per stage
    if constexpr (Law == TileLaw::LeeSe3)
      for (std::size_t l = 0; l < T.lanes; ++l) {
        const double th = T.P.ref_phase[l] + T.P.ref_rate[l] * ts;
        T.trig.c[l] = std::cos(th), T.trig.s[l] = std::sin(th);
      }
  };
  // The sample at the current state: its inputs and metrics, added to the summaries.
  const auto sample = [&](std::uint64_t k) {
    trig_at(double(k) * dt);
    draw_seen<S>(T, est, delay, k);
    sample_kernel<Law, Rotors, S>(T);
    regularity(T, lim);
    for (std::size_t l = 0; l < n; ++l) {
      if (!alive[l]) continue;
      acc[l].add(double(k) * dt, lane_metrics(T.m, l), Vec3(T.x.px[l], T.x.py[l], T.x.pz[l]), runs[lanes[l]].task.target,
                 Inputs{T.u_now.f[l], Vec3(T.u_now.t1[l], T.u_now.t2[l], T.u_now.t3[l])}, T.saturated[l] != 0.0);
    }
  };
  const auto gusts_at = [&](double ts) {
    if (!gusts) return;
    for (std::size_t l = 0; l < T.lanes; ++l) T.gust_sin[l] = std::sin(2.0 * std::numbers::pi * ts / T.P.gust_period[l]);
  };
  // One RK4 stage at x + h k_prev (speeds w + h wk_prev) and time ts: its derivatives into k, wk.
  const auto stage = [&]<bool First>(const TileDerivative& k_prev, const TileSpeeds& wk_prev,
                                     const TileLawState& zk_prev, double h, double ts, int point, TileDerivative& k,
                                     TileSpeeds& wk, TileLawState& zk) {
    gusts_at(ts);
    if (!First) trig_at(ts);
    gusts ? stage_kernel<Law, Rotors, S, true, First>(T, k_prev, wk_prev, zk_prev, h, point, k, wk, zk)
          : stage_kernel<Law, Rotors, S, false, First>(T, k_prev, wk_prev, zk_prev, h, point, k, wk, zk);
  };

  sample(0);
  if constexpr (Rotors == TileRotors::Lagging)  // Simulation::configure_plant: the first command's speeds
    for (std::size_t l = 0; l < L; ++l) {
      const RotorSet r(runs[lanes[std::min(l, n - 1)]].actuators);
      const Vec4 speed =
          r.speeds_of(r.allocate(Inputs{T.u_now.f[l], Vec3(T.u_now.t1[l], T.u_now.t2[l], T.u_now.t3[l])}).thrust);
      for (int i = 0; i < 4; ++i) T.w.w[i][l] = speed(i);
    }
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
    stage.template operator()<true>(T.k1, T.wk1, T.zk1, 0.0, t0, 0, T.k1, T.wk1, T.zk1);  // the sample's inputs
    stage.template operator()<false>(T.k1, T.wk1, T.zk1, h, t0 + h, 1, T.k2, T.wk2, T.zk2);
    stage.template operator()<false>(T.k2, T.wk2, T.zk2, h, t0 + h, 1, T.k3, T.wk3, T.zk3);
    stage.template operator()<false>(T.k3, T.wk3, T.zk3, dt, t0 + dt, 2, T.k4, T.wk4, T.zk4);
    end_kernel(T, dt);
    if constexpr (Rotors == TileRotors::Lagging) speeds_end_kernel(T, dt);
    if constexpr (Law == TileLaw::VnhcStation) law_state_end_kernel(T, dt);
    // The vehicles still flying whose step stayed finite take it; the rest keep their state.
    for (std::size_t l = 0; l < n; ++l) {
      if (!alive[l]) {
        T.commit[l] = 0.0;
      } else if (T.commit[l] == 0.0) {
        alive[l] = false, exit_flags[l] = kNonFinite, --running;
      } else {
        steps[l] = k + 1;
      }
    }
    commit_kernel(T);
    if constexpr (Rotors == TileRotors::Lagging) commit_speeds_kernel(T);
    if constexpr (Law == TileLaw::VnhcStation) commit_law_state_kernel(T);
    if constexpr (S == TileSeen::Delayed)  // Simulation::step: the state after a step
      for (std::size_t l = 0; l < T.lanes; ++l)
        if (T.commit[l] != 0.0) delay[l].push(load(T.x, l));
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
    // A frozen vehicle's metrics are recomputed at its unchanged state: those of its last sample.
    r.summary = acc[l].finish(
        double(steps[l]) * dt, exit_flags[l],
        exit_flags[l] ? describe_regularity(exit_flags[l], lane_metrics(T.m, l), s.limits) : std::string(), stopped);
    r.final_state = load(T.x, l);
    r.steps = steps[l];
    r.tiled = true;
  }
}

template <TileRotors Rotors, TileSeen S>
void fly_tile_with(std::span<const Scenario> runs, std::span<const std::size_t> lanes, const FleetOptions& o,
                   std::vector<FleetResult>& out) {
  switch (runs[lanes[0]].sim.law) {
    case LawKind::VnhcLevel: return fly_tile<TileLaw::VnhcLevel, Rotors, S>(runs, lanes, o, out);
    case LawKind::LeeSe3: return fly_tile<TileLaw::LeeSe3, Rotors, S>(runs, lanes, o, out);
    case LawKind::VnhcAttract: return fly_tile<TileLaw::VnhcAttract, Rotors, S>(runs, lanes, o, out);
    case LawKind::VnhcStation: return fly_tile<TileLaw::VnhcStation, Rotors, S>(runs, lanes, o, out);
    default: return fly_tile<TileLaw::Vnhc, Rotors, S>(runs, lanes, o, out);
  }
}

template <TileSeen S>
void fly_tile_seeing(std::span<const Scenario> runs, std::span<const std::size_t> lanes, const FleetOptions& o,
                     std::vector<FleetResult>& out) {
  switch (tile_rotors(runs[lanes[0]])) {
    case TileRotors::Ideal: return fly_tile_with<TileRotors::Ideal, S>(runs, lanes, o, out);
    case TileRotors::Rotors: return fly_tile_with<TileRotors::Rotors, S>(runs, lanes, o, out);
    case TileRotors::Lagging: return fly_tile_with<TileRotors::Lagging, S>(runs, lanes, o, out);
  }
}

// The tile's law, rotors and estimate as template arguments.
void fly_tile_of(std::span<const Scenario> runs, std::span<const std::size_t> lanes, const FleetOptions& o,
                 std::vector<FleetResult>& out) {
  switch (tile_seen(runs[lanes[0]])) {
    case TileSeen::Truth: return fly_tile_seeing<TileSeen::Truth>(runs, lanes, o, out);
    case TileSeen::Noisy: return fly_tile_seeing<TileSeen::Noisy>(runs, lanes, o, out);
    case TileSeen::Delayed: return fly_tile_seeing<TileSeen::Delayed>(runs, lanes, o, out);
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
  using Key = std::tuple<int, int, int, double, double, double, double, double>;
  std::map<Key, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Scenario& s = runs[i];
    if (!fleet_scalar_reason(s).empty()) continue;
    groups[Key{int(s.sim.law), int(tile_rotors(s)), int(tile_seen(s)), s.sim.dt, s.sim.duration, s.limits.min_abs_s3, s.limits.min_rho,
               s.limits.max_cond}]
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
        fly_tile_of(runs, lanes, options, out);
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
