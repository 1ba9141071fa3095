#include "core/integrator.hpp"

#include <cmath>

namespace sightline {
namespace {

struct Derivative {
  Vec3 p, v;
  Eigen::Vector4d q;  // (w, x, y, z)
  Vec3 omega;
};

Derivative derivative(const State& x, const LawContext& c, const InputPolicy& policy) {
  const Quat qn = x.q.normalized();
  const KinematicState<double> k{x.p, x.v, qn.toRotationMatrix(), x.omega};
  const Inputs u = policy.held ? *policy.held : compute_inputs(policy.law, k, c);
  // q' = 1/2 q (x) (0, Omega), for the body-frame rate Omega.
  const Quat w(0.0, x.omega.x(), x.omega.y(), x.omega.z());
  const Quat qd = x.q * w;
  return {x.v, linear_acceleration<double>(k.R.col(2), u.f, c.vehicle),
          0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z()),
          angular_acceleration<double>(x.omega, u.tau, c.vehicle)};
}

State advance(const State& x, const Derivative& d, double h) {
  State y;
  y.p = x.p + h * d.p;
  y.v = x.v + h * d.v;
  y.q = Quat(x.q.w() + h * d.q(0), x.q.x() + h * d.q(1), x.q.y() + h * d.q(2),
             x.q.z() + h * d.q(3));
  y.omega = x.omega + h * d.omega;
  return y;
}

bool finite(const State& x) {
  return x.p.allFinite() && x.v.allFinite() && x.q.coeffs().allFinite() && x.omega.allFinite();
}

}  // namespace

bool rk4_step(State& x, double dt, const LawContext& c, const InputPolicy& policy) {
  const Derivative k1 = derivative(x, c, policy);
  const Derivative k2 = derivative(advance(x, k1, 0.5 * dt), c, policy);
  const Derivative k3 = derivative(advance(x, k2, 0.5 * dt), c, policy);
  const Derivative k4 = derivative(advance(x, k3, dt), c, policy);
  const double w = dt / 6.0;
  State y;
  y.p = x.p + w * (k1.p + 2 * k2.p + 2 * k3.p + k4.p);
  y.v = x.v + w * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
  const Eigen::Vector4d dq = w * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
  y.q = Quat(x.q.w() + dq(0), x.q.x() + dq(1), x.q.y() + dq(2), x.q.z() + dq(3));
  y.omega = x.omega + w * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
  if (!finite(y) || y.q.squaredNorm() == 0.0) return false;
  y.q.normalize();  // projection back onto the unit sphere, i.e. R back onto SO(3)
  x = y;
  return true;
}

}  // namespace sightline
