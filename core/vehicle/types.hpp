// Small value types shared by every part of Sightline: vehicle parameters, the task,
// gains, the rigid-body state and the commanded inputs. Plain structs, SI units.
#pragma once

#include <cmath>
#include <numbers>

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
  friend bool operator==(const VehicleParams&, const VehicleParams&) = default;
};

// Pointing-altitude task: lock b1 on the line of sight to `target`, hold e3'p = altitude.
struct Task {
  Vec3 target = Vec3::Zero();
  double altitude = 0.58;
  friend bool operator==(const Task&, const Task&) = default;
};

// Every law's gains, named by meaning (core/laws/gains.hpp lists them with their units and the
// laws that use each). The defaults are the paper's (k = 0 on its three residuals) plus
// values that fly for the gains the paper has not; default_gains(LawKind) gives each law's set.
struct Gains {
  // VNHC family: under the law each residual obeys mu' = -k mu [1/s].
  double k_z = 0.0;
  double k_yaw = 0.0;
  double k_pitch = 0.0;
  double k_roll = 5.0;  // the level-horizon residual (vnhc-level, vnhc-attract)
  // Configuration-level residuals mu = y' + lambda y (lambda_roll also in vnhc-level) [1/s].
  double lambda_z = 4.0;
  double lambda_yaw = 4.0;
  double lambda_pitch = 4.0;
  double lambda_roll = 5.0;
  // lee-se3, per unit mass and inertia: F = m (-k_position e_x - k_velocity e_v + ...),
  // tau = J (-k_attitude e_R - k_rate e_Omega) + ...  [1/s^2, 1/s, 1/s^2, 1/s].
  double k_position = 4.0;
  double k_velocity = 4.0;
  double k_attitude = 64.0;
  double k_rate = 16.0;
  // vnhc-station (its inner loop uses the k_* and lambda_* above as vnhc-attract does).
  // The force observer's error poles sit at (s + observer_bandwidth)^5 [1/s].
  double observer_bandwidth = 40.0;
  // The orbit-radius loop with integral action: poles at (s + radius_bandwidth)^3 [1/s].
  double radius_bandwidth = 1.5;
  // The angular momentum L = r^2 theta' follows its command: (L - L_d)' = -momentum_rate (L - L_d) [1/s].
  double momentum_rate = 3.0;
  friend bool operator==(const Gains&, const Gains&) = default;
};

// A force the law does not see: world-frame wind, constant plus a sinusoidal gust,
// F(t) = wind + gust_amplitude sin(2 pi t / gust_period)  [N, N, s] (DESIGN.md Sec. 3).
struct Disturbance {
  Vec3 wind = Vec3::Zero();
  Vec3 gust_amplitude = Vec3::Zero();
  double gust_period = 2.0;
  friend bool operator==(const Disturbance&, const Disturbance&) = default;
  bool none() const { return wind.isZero(0) && gust_amplitude.isZero(0); }
  Vec3 at(double t) const {
    if (gust_amplitude.isZero(0)) return wind;
    return wind + gust_amplitude * std::sin(2.0 * std::numbers::pi * t / gust_period);
  }
};

// The position reference of the tracking law: a horizontal circle about the target at the
// task altitude, p_d(t) = target + radius (cos th, sin th, 0) + (altitude - target.z) e3,
// th = phase + rate t. Taken from the scenario's initial state at every reset.
struct OrbitReference {
  double radius = 0.0;
  double phase = 0.0;  // [rad]
  double rate = 0.0;   // [rad/s], positive counter-clockwise about e3
};

// World-frame position and velocity, attitude R (body -> world) as a unit quaternion,
// body angular velocity Omega.
struct State {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 omega = Vec3::Zero();
  friend bool operator==(const State& a, const State& b) {  // exact, for tests (Eigen's Quaternion has no ==)
    return a.p == b.p && a.v == b.v && a.q.coeffs() == b.q.coeffs() && a.omega == b.omega;
  }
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
