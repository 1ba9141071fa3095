#include "core/metrics.hpp"

#include <cmath>

#include <fmt/format.h>

namespace sightline {

Metrics evaluate_metrics(const KinematicState<double>& x, const VehicleParams& vp, const Task& task) {
  Metrics m;
  const Vec3 d = x.p - task.target;
  m.rho = d.norm();
  const Vec3 p_hat = d / m.rho;
  m.e_pt = (x.R.col(0) + p_hat).norm();
  m.e_z = std::abs(x.p.z() - task.altitude);
  m.mu_z = x.v.z();
  m.mu_yaw = x.omega.z() + x.R.col(1).dot(x.v) / m.rho;
  m.mu_pitch = x.omega.y() - x.R.col(2).dot(x.v) / m.rho;
  m.s3 = x.R(2, 2);
  // A(x) in closed form: rows mu_z, mu_yaw, mu_pitch; columns f, tau2, tau3.
  const double a00 = m.s3 / vp.mass, a12 = 1.0 / vp.inertia.z();
  const double a20 = -1.0 / (vp.mass * m.rho), a21 = 1.0 / vp.inertia.y();
  // |A|_1 |A^-1|_1 with A^-1 = [[1/a00,0,0], [-a20/(a00 a21),0,1/a21], [0,1/a12,0]].
  const double norm_a = std::max({std::abs(a00) + std::abs(a20), std::abs(a21), std::abs(a12)});
  const double norm_inv = std::max({std::abs(1.0 / a00) + std::abs(a20 / (a00 * a21)),
                                    std::abs(1.0 / a12), std::abs(1.0 / a21)});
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
