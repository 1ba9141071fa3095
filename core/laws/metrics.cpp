#include "core/laws/metrics.hpp"

#include <cmath>

#include <fmt/format.h>


namespace sightline {

Metrics evaluate_metrics(const KinematicState<double>& x, const VehicleParams&, const Task& task) {
  const law::PointingMetrics<double> p = law::pointing_metrics(kin::body_of(x), kin::rot_of(x.R), task.target.x(),
                                                               task.target.y(), task.target.z(), task.altitude);
  return {p.e_pt, p.e_z, p.mu_z, p.mu_yaw, p.mu_pitch, p.rho, p.s3, p.norm_a * p.norm_inv};
}

std::uint32_t regularity_flags(const Metrics& m, const RegularityLimits& lim) {
  std::uint32_t f = kRegular;
  // cond may be +inf (A singular): that is kCondHigh, not a non-finite state.
  const double vals[] = {m.e_pt, m.e_z, m.mu_z, m.mu_yaw, m.mu_pitch, m.rho, m.s3};
  for (double v : vals)
    if (!std::isfinite(v)) f |= kNonFinite;
  if (!(std::abs(m.s3) >= lim.min_abs_s3)) f |= kS3Low;
  if (!(m.rho >= lim.min_rho)) f |= kRhoLow;
  if (!(m.cond <= lim.max_cond)) f |= kCondHigh;
  return f;
}

std::string describe_regularity(std::uint32_t flags, const Metrics& m, const RegularityLimits& lim) {
  if (flags == kRegular) return "regular";
  std::string out;
  const auto add = [&](std::string s) { out += (out.empty() ? "" : "; ") + s; };
  if (flags & kNonFinite) add("non-finite state or input");
  if (flags & kS3Low) add(fmt::format("|e3'b3| = {:.6g} < {:.6g} (thrust axis horizontal)", std::abs(m.s3), lim.min_abs_s3));
  if (flags & kRhoLow) add(fmt::format("rho = {:.6g} < {:.6g} (too close to the target)", m.rho, lim.min_rho));
  if (flags & kCondHigh) add(fmt::format("cond(A) = {:.6g} > {:.6g}", m.cond, lim.max_cond));
  return out;
}

}  // namespace sightline
