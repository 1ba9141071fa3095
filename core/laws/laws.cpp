#include "core/laws/laws.hpp"

#include "core/laws/lee_se3.hpp"
#include "core/laws/pointing_task.hpp"
#include "core/laws/vc_solver.hpp"
#include "core/laws/vnhc.hpp"
#include "core/laws/vnhc_attract.hpp"
#include "core/laws/vnhc_station.hpp"

#include <algorithm>

namespace sightline {

// The closed forms are written once, in core/laws/vnhc.hpp, for this path and the fleet's tiles.
Inputs vnhc_closed_form(const KinematicState<double>& x, const LawContext& c) {
  return kin::inputs_of(law::vnhc_wrench<false>(kin::body_of(x), kin::rot_of(x.R),
                                                law::vnhc_params(c.vehicle, c.task, c.gains)));
}

Inputs vnhc_generic(const KinematicState<double>& x, const LawContext& c, double* cond) {
  const PointingAltitudeTask task{c.task};
  const auto s = solve_virtual_constraint(task, x, c.vehicle,
                                          Vec3(c.gains.k_z, c.gains.k_yaw, c.gains.k_pitch));
  if (cond) *cond = s.cond;
  return s.u;
}

Inputs vnhc_level_closed_form(const KinematicState<double>& x, const LawContext& c) {
  return kin::inputs_of(law::vnhc_wrench<true>(kin::body_of(x), kin::rot_of(x.R),
                                               law::vnhc_params(c.vehicle, c.task, c.gains)));
}

Inputs vnhc_level_generic(const KinematicState<double>& x, const LawContext& c, double* cond) {
  const LevelPointingTask task{c.task, c.gains.lambda_roll};
  const Gains& g = c.gains;
  const auto s = solve_virtual_constraint(task, x, c.vehicle,
                                          Eigen::Vector4d(g.k_z, g.k_yaw, g.k_pitch, g.k_roll));
  if (cond) *cond = s.cond;
  return s.u;
}

Inputs vnhc_attract_closed_form(const KinematicState<double>& x, const LawContext& c) {
  return kin::inputs_of(law::attract_wrench<false>(kin::body_of(x), kin::rot_of(x.R),
                                                   law::attract_params(c.vehicle, c.task, c.gains),
                                                   law::StationTerms<double>{}));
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
     true, kAttractGains, attract_gains, 0, closed_form_row<vnhc_attract_closed_form>, nullptr, nullptr, nullptr},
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
