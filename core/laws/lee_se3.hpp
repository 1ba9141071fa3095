// Geometric tracking on SE(3) (T. Lee, M. Leok, N. H. McClamroch, "Geometric tracking control
// of a quadrotor UAV on SE(3)", CDC 2010), written for e3 up and with gains per unit mass and
// inertia. It tracks the orbit reference as a position trajectory and takes the line of sight
// l = -p_hat as the desired heading b1d:
//   A   = -k_position e_x - k_velocity e_v + g e3 + a_d         (e_x = p - p_d, e_v = v - v_d)
//   f   = m A'b3,   b3d = A/|A|,   b2d = b3d x l / |b3d x l|,   b1c = b2d x b3d
//   e_R = vee(R_d'R - R'R_d)/2,    e_Omega = Omega - R'R_d Omega_d
//   tau = J (-k_attitude e_R - k_rate e_Omega) + Omega x J Omega
//         - J (hat(Omega) R'R_d Omega_d - R'R_d Omega_d')
// Omega_d and Omega_d' are exact: R_d is differentiated twice in time through its
// construction, with the vehicle's own acceleration and jerk under this law (the law does
// not see a disturbance). On the nominal orbit the tilt that makes the centripetal force equals
// the line-of-sight depression, so b3d is normal to l and b1 lands exactly on the target.
#pragma once

#include "core/vehicle/model.hpp"

namespace sightline {

// A point of the reference and its first four time derivatives.
struct ReferencePoint {
  Vec3 p, v, a, jerk, snap;
};
ReferencePoint orbit_reference_at(const OrbitReference& r, const Task& task, double t);

// The reference that starts where the scenario's initial state is: radius and phase of its
// horizontal offset from the target, rate from its tangential speed.
OrbitReference orbit_reference_through(const State& x0, const Task& task);

// The desired attitude and its body rates; for tests and the GUI.
struct AttitudeReference {
  Mat3 R;
  Vec3 omega, omega_dot;
};

Inputs lee_se3(const KinematicState<double>& x, const VehicleParams& vp, const Task& task,
               const Gains& g, const OrbitReference& ref, double t,
               AttitudeReference* desired = nullptr);

}  // namespace sightline
