#include "core/laws/metrics.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/laws/pointing_task.hpp"

namespace sightline {

Metrics evaluate_metrics(const KinematicState<double>& x, const VehicleParams&, const Task& task) {
  Metrics m;
  const Vec3 mu = PointingAltitudeTask{task}.residuals(x);
  m.mu_z = mu(0);
  m.mu_yaw = mu(1);
  m.mu_pitch = mu(2);
  const Vec3 d = x.p - task.target;
  m.rho = d.norm();
  m.e_pt = (x.R.col(0) + d / m.rho).norm();
  m.e_z = std::abs(x.p.z() - task.altitude);
  m.s3 = x.R(2, 2);
  // A(x) in closed form with its columns in the inputs' natural units (f/m, tau2/J2, tau3/J3),
  // so the figure does not depend on the vehicle's units (DESIGN.md Sec. 2a):
  //   rows mu_z, mu_yaw, mu_pitch; columns f, tau2, tau3
  //   A = [[s3, 0, 0], [0, 0, 1], [-1/rho, 1, 0]],  A^-1 = [[1/s3, 0, 0], [1/(s3 rho), 0, 1], [0, 1, 0]]
  const double inv_rho = 1.0 / m.rho, inv_s3 = 1.0 / m.s3;
  const double norm_a = std::max(std::abs(m.s3) + inv_rho, 1.0);
  const double norm_inv = std::max(std::abs(inv_s3) * (1.0 + inv_rho), 1.0);
  m.cond = norm_a * norm_inv;
  return m;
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
