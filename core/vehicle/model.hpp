// Quadrotor rigid-body dynamics on SE(3) (paper eq. (1)-(4)), templated on the scalar so the
// generic virtual-constraint solver can differentiate through it with Eigen's AutoDiff.
#pragma once

#include "core/vehicle/types.hpp"

namespace sightline {

// The state with R as a 3x3 matrix: the form in which residuals and vector fields are written.
template <class S>
struct KinematicState {
  Eigen::Matrix<S, 3, 1> p, v;
  Eigen::Matrix<S, 3, 3> R;
  Eigen::Matrix<S, 3, 1> omega;
};

inline KinematicState<double> to_kinematic(const State& x) {
  return {x.p, x.v, x.q.normalized().toRotationMatrix(), x.omega};
}

// m v' = f b3 - m g e3
template <class S>
Eigen::Matrix<S, 3, 1> linear_acceleration(const Eigen::Matrix<S, 3, 1>& b3, const S& f,
                                           const VehicleParams& vp) {
  return b3 * (f / S(vp.mass)) - Eigen::Matrix<S, 3, 1>(S(0), S(0), S(vp.gravity));
}

// J Omega' + Omega x J Omega = tau
template <class S>
Eigen::Matrix<S, 3, 1> angular_acceleration(const Eigen::Matrix<S, 3, 1>& omega,
                                            const Eigen::Matrix<S, 3, 1>& tau,
                                            const VehicleParams& vp) {
  const Eigen::Matrix<S, 3, 1> J = vp.inertia.cast<S>();
  return (tau - omega.cross(J.cwiseProduct(omega))).cwiseQuotient(J);
}

// Time derivative of (p, v, R, Omega) for inputs (f, tau), with R' = R hat(Omega).
template <class S>
KinematicState<S> vector_field(const KinematicState<S>& x, const VehicleParams& vp, const S& f,
                               const Eigen::Matrix<S, 3, 1>& tau) {
  Eigen::Matrix<S, 3, 3> hat;
  hat << S(0), -x.omega.z(), x.omega.y(), x.omega.z(), S(0), -x.omega.x(), -x.omega.y(),
      x.omega.x(), S(0);
  return {x.v, linear_acceleration<S>(x.R.col(2), f, vp), x.R * hat,
          angular_acceleration<S>(x.omega, tau, vp)};
}

}  // namespace sightline
