#include "core/laws/lee_se3.hpp"

#include <cmath>

namespace sightline {

namespace {

// A vector and its first two time derivatives.
struct Jet {
  Vec3 x, d1, d2;
};

Jet normalized(const Jet& j) {
  const double n = j.x.norm();
  const Vec3 u = j.x / n;
  const double n_dot = u.dot(j.d1);
  const Vec3 u_dot = (j.d1 - n_dot * u) / n;
  const double n_ddot = u_dot.dot(j.d1) + u.dot(j.d2);
  return {u, u_dot, (j.d2 - 2.0 * n_dot * u_dot - n_ddot * u) / n};
}

Jet cross(const Jet& a, const Jet& b) {
  return {a.x.cross(b.x), a.d1.cross(b.x) + a.x.cross(b.d1),
          a.d2.cross(b.x) + 2.0 * a.d1.cross(b.d1) + a.x.cross(b.d2)};
}

Mat3 hat(const Vec3& w) {
  Mat3 h;
  h << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return h;
}

Vec3 vee(const Mat3& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

}  // namespace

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

Inputs lee_se3(const KinematicState<double>& x, const VehicleParams& vp, const Task& task,
               const Gains& g, const OrbitReference& ref, double t, AttitudeReference* desired) {
  const double m = vp.mass;
  const Vec3 e3 = Vec3::UnitZ();
  const Vec3 b3 = x.R.col(2);
  const ReferencePoint r = orbit_reference_at(ref, task, t);

  // Thrust direction and magnitude.
  const Vec3 e_x = x.p - r.p, e_v = x.v - r.v;
  Jet A;
  A.x = -g.k_position * e_x - g.k_velocity * e_v + vp.gravity * e3 + r.a;
  Inputs u;
  u.f = m * A.x.dot(b3);
  // Its derivatives along the closed loop: the vehicle's acceleration and jerk under f.
  const Vec3 b3_dot = x.R * x.omega.cross(e3);
  const Vec3 acc = (u.f / m) * b3 - vp.gravity * e3;
  A.d1 = -g.k_position * e_v - g.k_velocity * (acc - r.a) + r.jerk;
  const double f_dot_over_m = A.d1.dot(b3) + A.x.dot(b3_dot);
  const Vec3 jerk = f_dot_over_m * b3 + (u.f / m) * b3_dot;
  A.d2 = -g.k_position * (acc - r.a) - g.k_velocity * (jerk - r.jerk) + r.snap;

  // Desired frame: b3d along A, b1d the line of sight projected normal to b3d.
  const Jet b3d = normalized(A);
  const Jet los = normalized(Jet{task.target - x.p, -x.v, -acc});
  const Jet b2d = normalized(cross(b3d, los));
  const Jet b1d = cross(b2d, b3d);
  Mat3 Rd, Rd_dot, Rd_ddot;
  Rd << b1d.x, b2d.x, b3d.x;
  Rd_dot << b1d.d1, b2d.d1, b3d.d1;
  Rd_ddot << b1d.d2, b2d.d2, b3d.d2;
  const Vec3 wd = vee(Rd.transpose() * Rd_dot);
  const Vec3 wd_dot = vee(Rd.transpose() * (Rd_ddot - Rd_dot * hat(wd)));

  const Vec3 J = vp.inertia;
  const Mat3 RtRd = x.R.transpose() * Rd;
  const Vec3 e_R = 0.5 * vee(Mat3(RtRd.transpose() - RtRd));  // R_d'R is (R'R_d)'
  const Vec3 e_w = x.omega - RtRd * wd;
  const Vec3 feedforward = x.omega.cross(RtRd * wd) - RtRd * wd_dot;  // hat(Omega) R'Rd wd - R'Rd wd'
  u.tau = J.cwiseProduct(-g.k_attitude * e_R - g.k_rate * e_w - feedforward) +
          x.omega.cross(J.cwiseProduct(x.omega));
  if (desired) *desired = {Rd, wd, wd_dot};
  return u;
}

}  // namespace sightline
