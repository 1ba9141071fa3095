// Small value types shared by every part of Sightline: vehicle parameters, the task,
// gains, the rigid-body state and the commanded inputs. Plain structs, SI units.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sightline {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Rigid body of paper eq. (1)-(4); J is diagonal (J1, J2, J3).
struct VehicleParams {
  double mass = 1.0;
  double gravity = 9.8;
  Vec3 inertia{2.0, 2.0, 6.0};
};

// Pointing-altitude task: lock b1 on the line of sight to `target`, hold e3'p = altitude.
struct Task {
  Vec3 target = Vec3::Zero();
  double altitude = 0.58;
};

// Residual damping: each residual obeys mu' = -k mu under the law.
struct Gains {
  double k_z = 0.0;
  double k_yaw = 0.0;
  double k_pitch = 0.0;
  friend bool operator==(const Gains&, const Gains&) = default;
};

// World-frame position and velocity, attitude R (body -> world) as a unit quaternion,
// body angular velocity Omega.
struct State {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 omega = Vec3::Zero();
};

// Total thrust along b3 and body torques.
struct Inputs {
  double f = 0.0;
  Vec3 tau = Vec3::Zero();
};

// A deliberate off-manifold perturbation (the GUI's and sightline-cmd's "kick").
struct Kick {
  Vec3 delta_v = Vec3::Zero();      // added to the world velocity
  Vec3 delta_angle = Vec3::Zero();  // body-frame rotation vector applied to R
};

}  // namespace sightline
