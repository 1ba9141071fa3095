// vnhc-station: exact pointing and altitude in a force the law does not see, with the orbit
// radius held (DESIGN.md Sec. 2b, docs/laws.md "vnhc-station"). Three parts:
//  - a world-frame extended-state observer of the unseen force w, per axis a chain
//      v_hat' = (f b3 - m g e3 + w0)/m + l0 (v - v_hat),  wk' = w(k+1) + l(k+1) m (v - v_hat),
//      w3' = l4 m (v - v_hat),  lk = C(5, k+1) lambda^(k+1): error poles at (s + lambda)^5;
//  - vnhc-attract's four outputs y = (z - z0, b2'p_hat, -b3'p_hat, e3'b2 - sigma_c) with
//    y'' + (k + lambda) y' + k lambda y = 0 imposed exactly, the estimate in the drift;
//  - a radius loop that sets the roll command sigma_c = sin(phi_c) cos(el): the roll about b1
//    tilts the thrust sideways, which changes L = r^2 theta', and L sets r.
// sigma_c' and sigma_c'' are exact, by second-order forward AutoDiff along the estimated flow.
#pragma once

#include <string>

#include "core/laws/laws.hpp"

namespace sightline {

// Layout of the law's state.
struct StationState {
  static constexpr int kVelocity = 0;  // v_hat [m/s]
  static constexpr int kForce = 3;     // w0..w3: the force and the chain states that converge to its
                                       // first three derivatives [N, N/s, N/s^2, N/s^3]
  static constexpr int kRadiusIntegral = 15;  // xi, xi' = r - r0 [m s]
};
inline constexpr int kStationStateSize = 16;

// What the law reads of its estimate is clipped per axis (bounds on how fast a wind changes):
// the observer's start-up peaking would otherwise reach the torques.
inline constexpr double kForceBound[4] = {5.0, 2.0, 4.0, 8.0};  // N, N/s, N/s^2, N/s^3
inline constexpr double kRollLimit = 0.5;            // |phi_c| [rad]
inline constexpr double kMinMomentumSquared = 0.05;  // L_d^2 at least this [m^4/s^2]

inline constexpr std::string_view kStationGains =
    "k_z k_yaw k_pitch k_roll lambda_z lambda_yaw lambda_pitch lambda_roll observer_bandwidth "
    "radius_bandwidth momentum_rate";
Gains station_gains();

Inputs vnhc_station(const KinematicState<double>& x, const LawState& z, const LawContext& c, double t,
                    LawReport* report);
void station_initial_state(const KinematicState<double>& x, const LawContext& c, LawState& z);
void station_state_rate(const KinematicState<double>& x, const LawState& z, const Inputs& u,
                        const LawContext& c, LawState& z_dot);
// "w_hat (0.300, 0.000, 0.000) N, w1 (...) N/s, radius integral 0.0012 m s" (w1: the chain state
// that converges to the force's rate)
std::string describe_station_state(const LawState& z);

// The roll command and its first two time derivatives along the estimated flow, for tests.
struct RollCommandJet {
  double sigma = 0, sigma_dot = 0, sigma_ddot = 0;
  std::uint32_t limits = kLawWithinLimits;
  Vec3 force = Vec3::Zero();  // the force estimate the law reads (clipped)
  bool jet_clipped = false;   // the estimate or one of its derivatives was clipped (start-up peaking)
};
RollCommandJet station_roll_command(const KinematicState<double>& x, const LawState& z, const LawContext& c);

}  // namespace sightline
