#include "core/laws/laws.hpp"

#include "core/laws/lee_se3.hpp"
#include "core/laws/pointing_task.hpp"
#include "core/laws/vc_solver.hpp"
#include "core/laws/vnhc_station.hpp"

#include <algorithm>

namespace sightline {

// Derivation (v_i = b_i'v, s_i = e3'b_i, rho = |p - p*|, rho' = p_hat'v, b_i' = (R Omega) x b_i):
//   v2' = Omega1 v3 - Omega3 v1 - g s2
//   v3' = Omega2 v1 - Omega1 v2 + f/m - g s3
//   J2 Omega2' = tau2 - (J1 - J3) Omega1 Omega3,  J3 Omega3' = tau3 - (J2 - J1) Omega1 Omega2
//   mu_z'     = f s3 / m - g
//   mu_yaw'   = Omega3' + v2'/rho - v2 rho'/rho^2
//   mu_pitch' = Omega2' - v3'/rho + v3 rho'/rho^2
// Setting each to -k mu and solving for (f, tau2, tau3) gives the law below. The paper's
// printed torques have the opposite sign on every 1/rho term (they hold b1 = +p_hat).
Inputs vnhc_closed_form(const KinematicState<double>& x, const LawContext& c) {
  const VehicleParams& vp = c.vehicle;
  const double m = vp.mass, g = vp.gravity;
  const double J1 = vp.inertia.x(), J2 = vp.inertia.y(), J3 = vp.inertia.z();
  const Vec3 d = x.p - c.task.target;
  const double inv_rho = 1.0 / d.norm();                  // one division, reused below
  const double rho_dot_over_rho2 = d.dot(x.v) * inv_rho * inv_rho * inv_rho;  // rho'/rho^2
  const double v1 = x.R.col(0).dot(x.v), v2 = x.R.col(1).dot(x.v), v3 = x.R.col(2).dot(x.v);
  const double s2 = x.R(2, 1), s3 = x.R(2, 2);
  const double w1 = x.omega.x(), w2 = x.omega.y(), w3 = x.omega.z();

  const Vec3 mu = PointingAltitudeTask{c.task}.residuals(x);  // (mu_z, mu_yaw, mu_pitch)
  const double mu_z = mu(0), mu_yaw = mu(1), mu_pitch = mu(2);

  Inputs u;
  u.f = m * (g - c.gains.k_z * mu_z) / s3;
  u.tau.x() = 0.0;
  u.tau.y() = (J1 - J3) * w1 * w3 +
              J2 * (-c.gains.k_pitch * mu_pitch + (w2 * v1 - w1 * v2 + u.f / m - g * s3) * inv_rho -
                    v3 * rho_dot_over_rho2);
  u.tau.z() = (J2 - J1) * w1 * w2 +
              J3 * (-c.gains.k_yaw * mu_yaw - (w1 * v3 - w3 * v1 - g * s2) * inv_rho +
                    v2 * rho_dot_over_rho2);
  return u;
}

Inputs vnhc_generic(const KinematicState<double>& x, const LawContext& c, double* cond) {
  const PointingAltitudeTask task{c.task};
  const auto s = solve_virtual_constraint(task, x, c.vehicle,
                                          Vec3(c.gains.k_z, c.gains.k_yaw, c.gains.k_pitch));
  if (cond) *cond = s.cond;
  return s.u;
}

// tau1 from the roll residual mu_roll = s2' + lambda_roll s2 (core/laws/pointing_task.hpp). The
// paper's three residuals do not involve tau1 (their rows of A have a zero tau1 column), so
// (f, tau2, tau3) are the paper's; then, with s_i' = e3'b_i',
//   s1' = Omega3 s2 - Omega2 s3,  s2' = Omega1 s3 - Omega3 s1,  s3' = Omega2 s1 - Omega1 s2,
//   mu_roll' = Omega1' s3 + Omega1 s3' - Omega3' s1 - Omega3 s1' + lambda_roll s2'
// with J1 Omega1' = tau1 - (J3 - J2) Omega2 Omega3 and Omega3' from the tau3 just found.
// Setting mu_roll' = -k_roll mu_roll and solving for tau1 (s3 != 0 on the regular set):
Inputs vnhc_level_closed_form(const KinematicState<double>& x, const LawContext& c) {
  Inputs u = vnhc_closed_form(x, c);
  const Vec3& J = c.vehicle.inertia;
  const double s1 = x.R(2, 0), s2 = x.R(2, 1), s3 = x.R(2, 2);
  const double w1 = x.omega.x(), w2 = x.omega.y(), w3 = x.omega.z();
  const double s1_dot = w3 * s2 - w2 * s3, s2_dot = w1 * s3 - w3 * s1, s3_dot = w2 * s1 - w1 * s2;
  const double w3_dot = (u.tau.z() - (J.y() - J.x()) * w1 * w2) / J.z();
  const double mu_roll = s2_dot + c.gains.lambda_roll * s2;
  const double w1_dot = (-c.gains.k_roll * mu_roll - w1 * s3_dot + w3_dot * s1 + w3 * s1_dot -
                         c.gains.lambda_roll * s2_dot) / s3;
  u.tau.x() = J.x() * w1_dot + (J.z() - J.y()) * w2 * w3;
  return u;
}

Inputs vnhc_level_generic(const KinematicState<double>& x, const LawContext& c, double* cond) {
  const LevelPointingTask task{c.task, c.gains.lambda_roll};
  const Gains& g = c.gains;
  const auto s = solve_virtual_constraint(task, x, c.vehicle,
                                          Eigen::Vector4d(g.k_z, g.k_yaw, g.k_pitch, g.k_roll));
  if (cond) *cond = s.cond;
  return s.u;
}

Inputs vnhc_attract(const KinematicState<double>& x, const LawContext& c, double* cond) {
  const Gains& g = c.gains;
  const AttractivePointingTask task{
      c.task, Eigen::Vector4d(g.lambda_z, g.lambda_yaw, g.lambda_pitch, g.lambda_roll)};
  const auto s = solve_virtual_constraint(task, x, c.vehicle,
                                          Eigen::Vector4d(g.k_z, g.k_yaw, g.k_pitch, g.k_roll));
  if (cond) *cond = s.cond;
  return s.u;
}

namespace {

// The stateless laws in the table's form.
template <Inputs (*F)(const KinematicState<double>&, const LawContext&, double*)>
Inputs solver_row(const KinematicState<double>& x, const LawState&, const LawContext& c, double,
                  LawReport*) {
  return F(x, c, nullptr);
}
template <Inputs (*F)(const KinematicState<double>&, const LawContext&)>
Inputs closed_form_row(const KinematicState<double>& x, const LawState&, const LawContext& c, double,
                       LawReport*) {
  return F(x, c);
}
Inputs lee_se3_row(const KinematicState<double>& x, const LawState&, const LawContext& c, double t,
                   LawReport*) {
  return lee_se3(x, c.vehicle, c.task, c.gains, c.reference, t);
}

Gains paper_gains() { return Gains{}; }  // k = 0 on the paper's residuals
Gains level_gains() {
  // The roll output critically damped at 5 rad/s; the paper's residuals at 5 1/s.
  Gains g;
  g.k_z = g.k_yaw = g.k_pitch = 5.0;
  g.k_roll = g.lambda_roll = 5.0;
  return g;
}
Gains attract_gains() {
  // Every output obeys y'' + 8 y' + 16 y = 0: a double pole at -4.
  Gains g;
  g.k_z = g.k_yaw = g.k_pitch = g.k_roll = 4.0;
  g.lambda_z = g.lambda_yaw = g.lambda_pitch = g.lambda_roll = 4.0;
  return g;
}

// A closed form and the generic solver on the same task share a summary and gains.
constexpr std::string_view kPaperSummary =
    "the paper's law: tau1 = 0 leaves the roll about b1 free (unstable zero dynamics); rates damped, "
    "errors stay, horizontal motion free";
constexpr std::string_view kLevelSummary =
    "roll held level through tau1 (the unstable zero dynamics stabilized); rates damped, errors stay, "
    "horizontal motion free";
constexpr std::string_view kPaperGains = "k_z k_yaw k_pitch";
constexpr std::string_view kLevelGains = "k_z k_yaw k_pitch k_roll lambda_roll";
constexpr std::string_view kAttractGains =
    "k_z k_yaw k_pitch k_roll lambda_z lambda_yaw lambda_pitch lambda_roll";

constexpr LawSpec kLawSpecs[] = {
    {LawKind::Vnhc, "vnhc", kPaperSummary,
     false, kPaperGains, paper_gains, 0, closed_form_row<vnhc_closed_form>, nullptr, nullptr, nullptr},
    {LawKind::VnhcGeneric, "vnhc-generic", kPaperSummary,
     false, kPaperGains, paper_gains, 0, solver_row<vnhc_generic>, nullptr, nullptr, nullptr},
    {LawKind::VnhcLevel, "vnhc-level", kLevelSummary,
     true, kLevelGains, level_gains, 0, closed_form_row<vnhc_level_closed_form>, nullptr, nullptr, nullptr},
    {LawKind::VnhcLevelGeneric, "vnhc-level-generic", kLevelSummary,
     true, kLevelGains, level_gains, 0, solver_row<vnhc_level_generic>, nullptr, nullptr, nullptr},
    {LawKind::VnhcAttract, "vnhc-attract",
     "errors converge (configuration level), roll held level through tau1; horizontal motion free",
     true, kAttractGains, attract_gains, 0, solver_row<vnhc_attract>, nullptr, nullptr, nullptr},
    {LawKind::LeeSe3, "lee-se3",
     "tracks the orbit as a position reference (position regulated); b1 on the line of sight only on "
     "the orbit",
     true, "k_position k_velocity k_attitude k_rate", paper_gains, 0, lee_se3_row, nullptr, nullptr, nullptr},
    {LawKind::VnhcStation, "vnhc-station",
     "estimates the unseen force; errors converge with it cancelled; the orbit radius held through the "
     "roll about b1",
     true, kStationGains, station_gains, kStationStateSize, vnhc_station, station_initial_state,
     station_state_rate, describe_station_state},
};
static_assert(std::size(kLawSpecs) == std::size(kAllLaws));

constexpr bool table_in_enum_order() {
  for (std::size_t i = 0; i < std::size(kLawSpecs); ++i)
    if (kLawSpecs[i].kind != kAllLaws[i] || static_cast<std::size_t>(kAllLaws[i]) != i) return false;
  return true;
}
static_assert(table_in_enum_order(), "kLawSpecs and kAllLaws list the laws in LawKind order");
// (Which rows have state functions is checked in LawTable.*: comparing function pointers is not a
// constant expression under the sanitizers.)
static_assert(std::ranges::all_of(kLawSpecs, [](const LawSpec& s) { return s.state_size >= 0 && s.state_size <= kMaxLawState; }));

}  // namespace

std::span<const LawSpec> law_specs() { return kLawSpecs; }
const LawSpec& law_spec(LawKind law) { return kLawSpecs[static_cast<std::size_t>(law)]; }

std::optional<LawKind> parse_law(std::string_view name) {
  for (const LawSpec& s : kLawSpecs)
    if (s.name == name) return s.kind;
  return std::nullopt;
}

std::string law_list() {
  std::string out;
  for (const LawSpec& s : kLawSpecs) out += (out.empty() ? "" : ", ") + std::string(s.name);
  return out;
}

std::string_view law_name(LawKind law) { return law_spec(law).name; }
bool stabilizes_zero_dynamics(LawKind law) { return law_spec(law).stabilizes_zero_dynamics; }
std::string_view law_summary(LawKind law) { return law_spec(law).summary; }
bool law_has_state(LawKind law) { return law_spec(law).state_size > 0; }
std::string describe_law_state(LawKind law, const LawState& z) {
  const auto describe = law_spec(law).describe_state;
  return describe ? describe(z) : std::string();
}

LawState initial_law_state(LawKind law, const KinematicState<double>& x, const LawContext& c) {
  LawState z = LawState::Zero();
  if (const auto init = law_spec(law).initial_state) init(x, c, z);
  return z;
}

std::string describe_law_limits(std::uint32_t flags) {
  std::string out;
  const auto add = [&](std::string_view s) { out += (out.empty() ? "" : "; ") + std::string(s); };
  if (flags & kRollSaturated) add("roll command at its limit (crosswind too strong to hold the orbit)");
  if (flags & kMomentumFloor) add("radius loop at its floor (outward wind too strong to hold the orbit)");
  if (flags & kEstimateClipped) add("force estimate clipped at its bound (a wind too strong to estimate)");
  return out;
}

Inputs compute_inputs(LawKind law, const KinematicState<double>& x, const LawContext& c, double t,
                      const LawState* z, LawReport* report) {
  const LawSpec& s = law_spec(law);
  if (z) return s.compute(x, *z, c, t, report);
  return s.compute(x, initial_law_state(law, x, c), c, t, report);
}

}  // namespace sightline
