// Task errors, residuals and regularity monitors at one state (DESIGN.md Sec. 2 and the CSV).
#pragma once

#include <cstdint>
#include <string>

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

// The residuals are those of PointingAltitudeTask (core/laws/pointing_task.hpp), written once there.
Metrics evaluate_metrics(const KinematicState<double>& x, const VehicleParams& vp, const Task& task);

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
