// The pointing-altitude task of paper Sec. III: b1 = -p_hat (p_hat the unit vector from the
// target to the vehicle) and e3'p = z0. Residuals are named by meaning, not by the paper's
// inconsistent indices, and carry the sign correction of DESIGN.md Sec. 2:
//   mu_z     = e3'v
//   mu_yaw   = Omega3 + v2/rho      (b2-component of d/dt(b1 + p_hat))
//   mu_pitch = Omega2 - v3/rho      (minus its b3-component)
#pragma once

#include <array>
#include <cmath>

#include "core/vehicle/model.hpp"
#include "core/vehicle/values.hpp"

namespace sightline {

// PointingAltitudeTask's residuals in plain scalars, with the quantities they are made of: the
// one source the closed forms (core/laws/vnhc.hpp) and the metrics (core/laws/metrics.hpp) read,
// in the scalar path and the fleet's lanes. PointingAltitudeTask below, differentiated by the
// generic solver, is their independent check.
template <class S>
struct PointingResiduals {
  S dx, dy, dz, rho;  // p - p*, |p - p*|
  S v1, v2, v3;       // b_i'v
  S mu_z, mu_yaw, mu_pitch;
};
template <class S>
[[gnu::always_inline]] inline PointingResiduals<S> pointing_residuals(const kin::Body<S>& x, const kin::Rot<S>& R, S tx,
                                                                      S ty, S tz) {
  using std::sqrt;
  PointingResiduals<S> r;
  r.dx = x.px - tx, r.dy = x.py - ty, r.dz = x.pz - tz;
  r.rho = sqrt(r.dx * r.dx + r.dy * r.dy + r.dz * r.dz);
  r.v1 = R.r00 * x.vx + R.r10 * x.vy + R.r20 * x.vz;
  r.v2 = R.r01 * x.vx + R.r11 * x.vy + R.r21 * x.vz;
  r.v3 = R.r02 * x.vx + R.r12 * x.vy + R.r22 * x.vz;
  r.mu_z = x.vz, r.mu_yaw = x.wz + r.v2 / r.rho, r.mu_pitch = x.wy - r.v3 / r.rho;
  return r;
}

// The inputs a virtual-constraint task may solve for; the others are held at zero.
enum class InputChannel { Thrust, Tau1, Tau2, Tau3 };

struct PointingAltitudeTask {
  static constexpr int kResiduals = 3;
  static constexpr std::array<InputChannel, 3> kInputs = {InputChannel::Thrust,
                                                          InputChannel::Tau2, InputChannel::Tau3};
  Task task;

  template <class S>
  Eigen::Matrix<S, 3, 1> residuals(const KinematicState<S>& x) const {
    using std::sqrt;
    const Eigen::Matrix<S, 3, 1> d = x.p - task.target.cast<S>();
    const S rho = sqrt(d.squaredNorm());
    const S v2 = x.R.col(1).dot(x.v);
    const S v3 = x.R.col(2).dot(x.v);
    return {x.v.z(), x.omega.z() + v2 / rho, x.omega.y() - v3 / rho};
  }
};

// vnhc-level: the paper's three residuals plus a fourth that spends tau1 on a level horizon.
// The output s2 = e3'b2 (b2 horizontal) has relative degree two; its residual
//   mu_roll = s2' + lambda_roll s2,  s2' = Omega1 s3 - Omega3 s1  (s_i = e3'b_i)
// is linear in the velocities, and mu_roll' = -k_roll mu_roll gives
// s2'' + (k_roll + lambda_roll) s2' + k_roll lambda_roll s2 = 0.
struct LevelPointingTask {
  static constexpr int kResiduals = 4;
  static constexpr std::array<InputChannel, 4> kInputs = {InputChannel::Thrust, InputChannel::Tau1,
                                                          InputChannel::Tau2, InputChannel::Tau3};
  Task task;
  double lambda_roll = 0.0;

  template <class S>
  Eigen::Matrix<S, 4, 1> residuals(const KinematicState<S>& x) const {
    const Eigen::Matrix<S, 3, 1> paper = PointingAltitudeTask{task}.residuals(x);
    const S s2_dot = x.omega.x() * x.R(2, 2) - x.omega.z() * x.R(2, 0);
    return {paper(0), paper(1), paper(2), s2_dot + S(lambda_roll) * x.R(2, 1)};
  }
};

// vnhc-attract: configuration-level outputs, each with a first-order residual
//   mu_i = y_i' + lambda_i y_i,  mu_i' = -k_i mu_i   =>   y'' + (k + lambda) y' + k lambda y = 0,
// so the errors themselves converge, not only their rates. With p_hat = (p - p*)/rho,
// l = -p_hat the line of sight and b_i' = R (Omega x e_i):
//   y_z     = e3'p - z0                 y_z'     = e3'v
//   y_yaw   = b2'p_hat  (= -b2'l)       y_yaw'   = -Omega3 b1'p_hat + Omega1 b3'p_hat + b2'P v/rho
//   y_pitch = b3'l      (= -b3'p_hat)   y_pitch' = -Omega2 b1'p_hat + Omega1 b2'p_hat - b3'P v/rho
//   y_roll  = s2        (= e3'b2)       y_roll'  = Omega1 s3 - Omega3 s1
// with P = I - p_hat p_hat'. Every residual is linear in (v, Omega), so Sec. II.C applies. On
// the manifold (b1 = -p_hat) y_yaw' = Omega3 + v2/rho = mu_yaw and y_pitch' = Omega2 - v3/rho =
// mu_pitch: lambda = 0 gives back the velocity-level constraints of vnhc-level there.
struct AttractivePointingTask {
  static constexpr int kResiduals = 4;
  static constexpr std::array<InputChannel, 4> kInputs = LevelPointingTask::kInputs;
  Task task;
  Eigen::Vector4d lambda = Eigen::Vector4d::Zero();  // (z, yaw, pitch, roll)

  // The outputs y at x (zero on the task manifold with a level horizon).
  template <class S>
  Eigen::Matrix<S, 4, 1> outputs(const KinematicState<S>& x) const {
    using std::sqrt;
    const Eigen::Matrix<S, 3, 1> d = x.p - task.target.cast<S>();
    const Eigen::Matrix<S, 3, 1> p_hat = d / sqrt(d.squaredNorm());
    return {x.p.z() - S(task.altitude), x.R.col(1).dot(p_hat), -x.R.col(2).dot(p_hat), x.R(2, 1)};
  }

  template <class S>
  Eigen::Matrix<S, 4, 1> residuals(const KinematicState<S>& x) const {
    using std::sqrt;
    const Eigen::Matrix<S, 3, 1> d = x.p - task.target.cast<S>();
    const S rho = sqrt(d.squaredNorm());
    const Eigen::Matrix<S, 3, 1> p_hat = d / rho;
    const Eigen::Matrix<S, 3, 1> p_hat_dot = (x.v - p_hat * p_hat.dot(x.v)) / rho;
    const S c1 = x.R.col(0).dot(p_hat), c2 = x.R.col(1).dot(p_hat), c3 = x.R.col(2).dot(p_hat);
    const S w1 = x.omega.x(), w2 = x.omega.y(), w3 = x.omega.z();
    const Eigen::Matrix<S, 4, 1> y = outputs(x);  // the same y the rate below differentiates
    const Eigen::Matrix<S, 4, 1> y_dot{x.v.z(), -w3 * c1 + w1 * c3 + x.R.col(1).dot(p_hat_dot),
                                       -w2 * c1 + w1 * c2 - x.R.col(2).dot(p_hat_dot),
                                       w1 * x.R(2, 2) - w3 * x.R(2, 0)};
    return y_dot + lambda.cast<S>().cwiseProduct(y);
  }
};

}  // namespace sightline
