// RK4 for the closed loop. The law is called at every stage, so RK4 integrates the
// closed-loop vector field; a sampled-data (zero-order hold) model is obtained by passing a
// law that returns a held value. The attitude is integrated as a quaternion and
// re-normalised after every step, which keeps R on SO(3) to round-off.
#pragma once

#include <cmath>

#include "core/model.hpp"

namespace sightline {

namespace detail {

struct Derivative {
  Vec3 p, v;
  Eigen::Vector4d q;  // (w, x, y, z)
  Vec3 omega;
};

template <class Law, class Force>
Derivative derivative(const State& x, double t, const VehicleParams& vp, Law& law, Force& force) {
  const KinematicState<double> k{x.p, x.v, x.q.normalized().toRotationMatrix(), x.omega};
  const Inputs u = law(k, t);
  const Quat qd = x.q * Quat(0.0, x.omega.x(), x.omega.y(), x.omega.z());  // q' = q (x) (0, Omega) / 2
  return {x.v, linear_acceleration<double>(k.R.col(2), u.f, vp) + force(t) / vp.mass,
          0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z()),
          angular_acceleration<double>(x.omega, u.tau, vp)};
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

// One RK4 step of length dt from time t, with inputs law(KinematicState, t) -> Inputs at every
// stage and an external world-frame force force(t) -> Vec3 that the law does not see.
// Returns false (and leaves x untouched) if any value became non-finite, so a singular law
// never writes NaN into the state.
template <class Law, class Force>
bool rk4_step(State& x, double t, double dt, const VehicleParams& vp, Law&& law, Force&& force) {
  using detail::advance;
  const double h = 0.5 * dt;
  const detail::Derivative k1 = detail::derivative(x, t, vp, law, force);
  const detail::Derivative k2 = detail::derivative(advance(x, k1, h), t + h, vp, law, force);
  const detail::Derivative k3 = detail::derivative(advance(x, k2, h), t + h, vp, law, force);
  const detail::Derivative k4 = detail::derivative(advance(x, k3, dt), t + dt, vp, law, force);
  detail::Derivative sum{k1.p + 2 * k2.p + 2 * k3.p + k4.p, k1.v + 2 * k2.v + 2 * k3.v + k4.v,
                         k1.q + 2 * k2.q + 2 * k3.q + k4.q,
                         k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega};
  State y = advance(x, sum, dt / 6.0);
  if (!detail::finite(y) || y.q.squaredNorm() == 0.0) return false;
  y.q.normalize();  // projection back onto the unit sphere, i.e. R back onto SO(3)
  x = y;
  return true;
}

// The autonomous case: a law of the state alone and no external force.
template <class Law>
bool rk4_step(State& x, double dt, const VehicleParams& vp, Law&& law) {
  return rk4_step(
      x, 0.0, dt, vp, [&](const KinematicState<double>& k, double) { return law(k); },
      [](double) { return Vec3::Zero().eval(); });
}

}  // namespace sightline
