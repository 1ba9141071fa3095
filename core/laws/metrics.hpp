// Task errors, residuals and regularity monitors at one state (DESIGN.md Sec. 2 and the CSV).
#pragma once

#include <cstdint>
#include <string>

#include "core/laws/pointing_task.hpp"
#include "core/vehicle/model.hpp"

namespace sightline {

struct Metrics {
  double e_pt = 0;      // |b1 + p_hat|
  double e_z = 0;       // |e3'p - z0|
  double mu_z = 0;      // e3'v
  double mu_yaw = 0;    // Omega3 + v2/rho
  double mu_pitch = 0;  // Omega2 - v3/rho
  double rho = 0;       // |p - p*|
  double s3 = 0;        // e3'b3
  double cond = 0;      // 1-norm condition number of A(x), columns in natural units (f/m, tau/J)
};

// The residuals are pointing_residuals' (core/laws/pointing_task.hpp); the rest is
// law::pointing_metrics below.
Metrics evaluate_metrics(const KinematicState<double>& x, const VehicleParams& vp, const Task& task);

namespace law {

// The metrics in plain scalars, written once for evaluate_metrics and the fleet's lanes. cond is
// norm_a * norm_inv: A(x) in closed form with its columns in the inputs' natural units (f/m,
// tau2/J2, tau3/J3), so the figure does not depend on the vehicle's units (DESIGN.md Sec. 2a):
//   rows mu_z, mu_yaw, mu_pitch; columns f, tau2, tau3
//   A = [[s3, 0, 0], [0, 0, 1], [-1/rho, 1, 0]],  A^-1 = [[1/s3, 0, 0], [1/(s3 rho), 0, 1], [0, 1, 0]]
// (the fleet multiplies them in a loop of its own: GCC 12 vectorises a select that is stored, not
// one that is multiplied).
template <class S>
struct PointingMetrics {
  S e_pt, e_z, mu_z, mu_yaw, mu_pitch, rho, s3;
  S norm_a, norm_inv;  // the 1-norms of A and of its inverse
};
template <class S>
[[gnu::always_inline]] inline PointingMetrics<S> pointing_metrics(const kin::Body<S>& x, const kin::Rot<S>& R, S tx,
                                                                  S ty, S tz, S altitude) {
  using std::abs;
  using std::sqrt;
  const PointingResiduals<S> r = pointing_residuals(x, R, tx, ty, tz);
  PointingMetrics<S> m;
  m.mu_z = r.mu_z, m.mu_yaw = r.mu_yaw, m.mu_pitch = r.mu_pitch;
  m.rho = r.rho;
  const S ex = R.r00 + r.dx / r.rho, ey = R.r10 + r.dy / r.rho, ez = R.r20 + r.dz / r.rho;  // b1 + p_hat
  m.e_pt = sqrt(ex * ex + ey * ey + ez * ez);
  m.e_z = abs(x.pz - altitude);
  m.s3 = R.r22;
  const S inv_rho = S(1) / r.rho, inv_s3 = S(1) / R.r22;
  // std::max(a, 1) is (a < 1 ? 1 : a), NaN kept.
  const S a = abs(R.r22) + inv_rho, b = abs(inv_s3) * (S(1) + inv_rho);
  m.norm_a = a < S(1) ? S(1) : a;
  m.norm_inv = b < S(1) ? S(1) : b;
  return m;
}

}  // namespace law

// Thresholds of the regular set, where the law is well defined and well conditioned.
struct RegularityLimits {
  double min_abs_s3 = 0.05;
  double min_rho = 0.05;
  double max_cond = 1e6;
  friend bool operator==(const RegularityLimits&, const RegularityLimits&) = default;
};

// Why a state is outside the regular set; 0 means regular.
enum RegularityFlag : std::uint32_t {
  kRegular = 0,
  kS3Low = 1u << 0,
  kRhoLow = 1u << 1,
  kCondHigh = 1u << 2,
  kNonFinite = 1u << 3,
};

std::uint32_t regularity_flags(const Metrics& m, const RegularityLimits& lim);
std::string describe_regularity(std::uint32_t flags, const Metrics& m, const RegularityLimits& lim);

}  // namespace sightline
