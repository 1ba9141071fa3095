#include "core/laws/lee_se3.hpp"

#include <cmath>

namespace sightline {

ReferencePoint orbit_reference_at(const OrbitReference& r, const Task& task, double t) {
  const double th = r.phase + r.rate * t, w = r.rate;
  const Vec3 e(std::cos(th), std::sin(th), 0.0), n(-std::sin(th), std::cos(th), 0.0);
  const Vec3 centre(task.target.x(), task.target.y(), task.altitude);
  return {centre + r.radius * e, r.radius * w * n, -r.radius * w * w * e,
          -r.radius * w * w * w * n, r.radius * w * w * w * w * e};
}

OrbitReference orbit_reference_through(const State& x0, const Task& task) {
  const Vec3 d = x0.p - task.target;
  OrbitReference r;
  r.radius = std::hypot(d.x(), d.y());
  if (r.radius > 0) {
    r.phase = std::atan2(d.y(), d.x());
    r.rate = (d.x() * x0.v.y() - d.y() * x0.v.x()) / (r.radius * r.radius);
  }
  return r;
}

// The law is written once, in core/laws/lee_se3.hpp (law::lee_wrench), for this path and the
// fleet's tiles; here it reads Eigen's types.
Inputs lee_se3(const KinematicState<double>& x, const VehicleParams& vp, const Task& task,
               const Gains& g, const OrbitReference& ref, double t, AttitudeReference* desired) {
  const double th = ref.phase + ref.rate * t;  // as orbit_reference_at
  const law::LeeParams<double> p{vp.mass,         vp.gravity,     vp.inertia.x(), vp.inertia.y(), vp.inertia.z(),
                                 task.target.x(), task.target.y(), task.target.z(), task.altitude,  g.k_position,
                                 g.k_velocity,    g.k_attitude,   g.k_rate,       ref.radius,     ref.rate};
  law::LeeDesired<double> d;
  const Inputs u = kin::inputs_of(law::lee_wrench(kin::body_of(x), kin::rot_of(x.R), p, std::cos(th), std::sin(th),
                                                  desired ? &d : nullptr));
  if (desired) {
    desired->R.col(0) = kin::vec_of(d.b1d), desired->R.col(1) = kin::vec_of(d.b2d), desired->R.col(2) = kin::vec_of(d.b3d);
    desired->omega = kin::vec_of(d.wd), desired->omega_dot = kin::vec_of(d.wd_dot);
  }
  return u;
}

}  // namespace sightline
