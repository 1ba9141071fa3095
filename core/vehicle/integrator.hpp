// RK4 for the closed loop. The law is called at every stage, so RK4 integrates the
// closed-loop vector field; a sampled-data (zero-order hold) model is obtained by passing a
// law that returns a held value. A law with a state of its own (an observer, an integrator)
// has it integrated in the same stages. The attitude is integrated as a quaternion and
// re-normalised after every step, which keeps R on SO(3) to round-off.
#pragma once

#include <limits>

#include <cmath>

#include "core/vehicle/model.hpp"
#include "core/vehicle/plant.hpp"

namespace sightline {

namespace detail {

struct Derivative {
  Vec3 p, v;
  Eigen::Vector4d q;  // (w, x, y, z)
  Vec3 omega;
};

// The 13 components of x, for core/vehicle/plant.hpp.
inline plant::Rigid<double> rigid_of(const State& x) {
  return {x.p.x(),   x.p.y(),   x.p.z(),   x.v.x(),     x.v.y(),     x.v.z(),    x.q.w(),
          x.q.x(),   x.q.y(),   x.q.z(),   x.omega.x(), x.omega.y(), x.omega.z()};
}

// R of x's normalised quaternion (plant::rotation: the fleet's lanes compute the same).
inline Mat3 rotation_of(const plant::Rigid<double>& r) { return kin::mat_of(plant::rotation(r)); }

// plant::derivative (core/vehicle/plant.hpp), the one source of the vector field, in Eigen's types.
inline Derivative plant_derivative(const plant::Rigid<double>& x, const KinematicState<double>& k, const Inputs& u,
                                   const Vec3& force, const VehicleParams& vp) {
  const plant::Airframe<double> frame{vp.mass, vp.gravity, vp.inertia.x(), vp.inertia.y(), vp.inertia.z()};
  const plant::Rigid<double> d = plant::derivative(x, kin::rot_of(k.R), kin::Wrench<double>{u.f, u.tau.x(), u.tau.y(), u.tau.z()},
                                                   force.x(), force.y(), force.z(), frame);
  return {Vec3(d.px, d.py, d.pz), Vec3(d.vx, d.vy, d.vz), Eigen::Vector4d(d.qw, d.qx, d.qy, d.qz),
          Vec3(d.wx, d.wy, d.wz)};
}

inline State advance(const State& x, const Derivative& d, double h) {
  State y;
  y.p = x.p + h * d.p;
  y.v = x.v + h * d.v;
  y.q = Quat(x.q.w() + h * d.q(0), x.q.x() + h * d.q(1), x.q.y() + h * d.q(2), x.q.z() + h * d.q(3));
  y.omega = x.omega + h * d.omega;
  return y;
}

inline bool finite(const State& x) {
  return x.p.allFinite() && x.v.allFinite() && x.q.coeffs().allFinite() && x.omega.allFinite();
}

}  // namespace detail

// One RK4 step of length dt from time t for a law with a state z of its own and actuators
// with a state w of their own (the rotor speeds of lagging motors):
//   law(KinematicState, z, t, z_dot) -> Inputs, the command at a stage, which also sets z_dot,
//     the derivative of the law's state there;
//   deliver(command, w, w_dot) -> Inputs, what the actuators deliver of it, setting w_dot;
//   force(t) -> Vec3, an external world-frame force that the law does not see.
// Returns false (and leaves x, z and w untouched) if any value became non-finite, so a singular
// law never writes NaN into the state.
template <int N, int M, class Law, class Deliver, class Force>
bool rk4_step(State& x, Eigen::Matrix<double, N, 1>& z, Eigen::Matrix<double, M, 1>& w, double t, double dt,
              const VehicleParams& vp, Law&& law, Deliver&& deliver, Force&& force) {
  using detail::advance;
  using Z = Eigen::Matrix<double, N, 1>;
  using W = Eigen::Matrix<double, M, 1>;
  const auto stage = [&](const State& xs, const Z& zs, const W& ws, double ts, Z& z_dot, W& w_dot) {
    const plant::Rigid<double> r = detail::rigid_of(xs);
    const KinematicState<double> k{xs.p, xs.v, detail::rotation_of(r), xs.omega};
    return detail::plant_derivative(r, k, deliver(law(k, zs, ts, z_dot), ws, w_dot), force(ts), vp);
  };
  const double h = 0.5 * dt;
  Z z1, z2, z3, z4;
  W w1, w2, w3, w4;
  const detail::Derivative k1 = stage(x, z, w, t, z1, w1);
  const detail::Derivative k2 = stage(advance(x, k1, h), z + h * z1, w + h * w1, t + h, z2, w2);
  const detail::Derivative k3 = stage(advance(x, k2, h), z + h * z2, w + h * w2, t + h, z3, w3);
  const detail::Derivative k4 = stage(advance(x, k3, dt), z + dt * z3, w + dt * w3, t + dt, z4, w4);
  detail::Derivative sum{k1.p + 2 * k2.p + 2 * k3.p + k4.p, k1.v + 2 * k2.v + 2 * k3.v + k4.v,
                         k1.q + 2 * k2.q + 2 * k3.q + k4.q,
                         k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega};
  State y = advance(x, sum, dt / 6.0);
  const Z zy = z + (dt / 6.0) * (z1 + 2 * z2 + 2 * z3 + z4);
  const W wy = w + (dt / 6.0) * (w1 + 2 * w2 + 2 * w3 + w4);
  // A quaternion whose squared norm is 0 or overflows (components past 1e154) has no direction
  // left to normalise: normalize() would leave it zero, and R the identity. Refused, like a NaN.
  const double q2 = y.q.squaredNorm();
  if (!detail::finite(y) || !(q2 > 0.0 && q2 <= std::numeric_limits<double>::max()) || !zy.allFinite() ||
      !wy.allFinite())
    return false;
  y.q.normalize();  // projection back onto the unit sphere, i.e. R back onto SO(3)
  x = y;
  z = zy;
  w = wy;
  return true;
}

// Ideal actuators: the command is what the airframe feels.
struct IdealActuators {
  template <class W>
  Inputs operator()(const Inputs& u, const W&, W&) const {
    return u;
  }
};

// A law with a state of its own and ideal actuators.
template <int N, class Law, class Force>
bool rk4_step(State& x, Eigen::Matrix<double, N, 1>& z, double t, double dt, const VehicleParams& vp, Law&& law,
              Force&& force) {
  Eigen::Matrix<double, 0, 1> no_rotors;
  return rk4_step(x, z, no_rotors, t, dt, vp, law, IdealActuators{}, force);
}

// The same for a law of (KinematicState, t) alone: law(k, t) -> Inputs.
template <class Law, class Force>
bool rk4_step(State& x, double t, double dt, const VehicleParams& vp, Law&& law, Force&& force) {
  Eigen::Matrix<double, 0, 1> no_state;
  return rk4_step(
      x, no_state, t, dt, vp,
      [&](const KinematicState<double>& k, const auto&, double ts, auto&) { return law(k, ts); }, force);
}

// The autonomous case: a law of the state alone and no external force.
template <class Law>
bool rk4_step(State& x, double dt, const VehicleParams& vp, Law&& law) {
  return rk4_step(
      x, 0.0, dt, vp, [&](const KinematicState<double>& k, double) { return law(k); },
      [](double) { return Vec3::Zero().eval(); });
}

}  // namespace sightline
