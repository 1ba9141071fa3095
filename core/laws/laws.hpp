// Control laws for the pointing-altitude task. Every law is one row of one table (kLawSpecs in
// core/laws/laws.cpp): its name, summary, the gains it uses and their defaults, the size of its own
// state and the functions that compute it. The VNHC family enforces mu' = -k mu on residuals of
// core/laws/pointing_task.hpp; lee-se3 tracks the orbit as a position reference (core/laws/lee_se3.hpp);
// vnhc-station estimates the unseen force and holds the orbit radius (core/laws/vnhc_station.hpp).
// docs/laws.md derives each one.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/vehicle/model.hpp"

namespace sightline {

enum class LawKind {
  Vnhc,              // the paper's law: closed form from the corrected constraints, tau1 = 0
  VnhcGeneric,       // the Sec. II.C solver on the same task (AutoDiff + linear solve)
  VnhcLevel,         // + a level-horizon residual through tau1, closed form
  VnhcLevelGeneric,  // the same task through the generic solver
  VnhcAttract,       // configuration-level residuals mu = y' + lambda y (generic solver)
  LeeSe3,            // geometric tracking (Lee, Leok, McClamroch 2010) of the orbit
  VnhcStation,       // force observer + exact four-output loop + orbit-radius loop through tau1
};

inline constexpr LawKind kAllLaws[] = {LawKind::Vnhc,        LawKind::VnhcGeneric, LawKind::VnhcLevel,
                                       LawKind::VnhcLevelGeneric, LawKind::VnhcAttract, LawKind::LeeSe3,
                                       LawKind::VnhcStation};

struct LawContext {
  VehicleParams vehicle;
  Task task;
  Gains gains;
  OrbitReference reference{};  // lee-se3's orbit; vnhc-station's radius and direction
};

// A law's own state (an observer, an integrator), integrated with the plant in the same RK4
// stages. A law uses the first state_size entries; the rest stay zero.
inline constexpr int kMaxLawState = 16;
using LawState = Eigen::Matrix<double, kMaxLawState, 1>;

// Bits of LawReport::limits (Sample::law_limits): where a law cannot do what it is asked. The run
// goes on; the status line and the wire say so.
enum LawLimitFlag : std::uint32_t {
  kLawWithinLimits = 0,
  kRollSaturated = 1u << 0,    // the roll command is at its bound: a crosswind too strong to hold
  kMomentumFloor = 1u << 1,    // the radius loop's L_d^2 at its floor: an outward wind too strong
  kEstimateClipped = 1u << 2,  // the force estimate the law reads is at its bound (a wind beyond it)
};
std::string describe_law_limits(std::uint32_t flags);  // "" for kLawWithinLimits

// What a law says besides its inputs.
struct LawReport {
  Vec3 wind_estimate = Vec3::Zero();  // the force the law believes acts on it [N] (0: no observer)
  std::uint32_t limits = kLawWithinLimits;
};

struct LawSpec {
  LawKind kind;
  std::string_view name;     // --law, sim.law, the GUI combo
  std::string_view summary;  // one line for a status bar: what the law holds and leaves free
  // Whether it stabilizes the unstable part of the paper's zero dynamics: the roll about b1,
  // which tau1 = 0 leaves free.
  bool stabilizes_zero_dynamics;
  std::string_view gains;  // the keys (core/laws/gains.hpp) it uses, space separated, in table order
  Gains (*defaults)();     // values with which it holds every built-in scenario
  int state_size;          // entries of LawState it uses; 0: a function of (x, t) alone
  // u at x, with the law's state z at the same instant; report may be null.
  Inputs (*compute)(const KinematicState<double>& x, const LawState& z, const LawContext& c, double t,
                    LawReport* report);
  // Stateful laws only: z at a reset or a switch to this law, and z' with input u applied.
  void (*initial_state)(const KinematicState<double>& x, const LawContext& c, LawState& z);
  void (*state_rate)(const KinematicState<double>& x, const LawState& z, const Inputs& u,
                     const LawContext& c, LawState& z_dot);
  std::string (*describe_state)(const LawState& z);  // one line for a panel (stateful laws only)
};

std::span<const LawSpec> law_specs();
const LawSpec& law_spec(LawKind law);

std::optional<LawKind> parse_law(std::string_view name);
std::string_view law_name(LawKind law);
std::string law_list();  // "vnhc, vnhc-generic, ...": the one list messages and --help print
bool stabilizes_zero_dynamics(LawKind law);
std::string_view law_summary(LawKind law);
bool law_has_state(LawKind law);
std::string describe_law_state(LawKind law, const LawState& z);  // "" for a stateless law
// z for `law` at state x (zero for a stateless law).
LawState initial_law_state(LawKind law, const KinematicState<double>& x, const LawContext& c);

// The paper's law in closed form (see the derivation in core/laws/laws.cpp).
Inputs vnhc_closed_form(const KinematicState<double>& x, const LawContext& c);
// The generic solver on the paper's task; also reports cond(A) if asked.
Inputs vnhc_generic(const KinematicState<double>& x, const LawContext& c, double* cond = nullptr);
// vnhc-level: the paper's (f, tau2, tau3) plus tau1 from the roll residual, in closed form.
Inputs vnhc_level_closed_form(const KinematicState<double>& x, const LawContext& c);
Inputs vnhc_level_generic(const KinematicState<double>& x, const LawContext& c, double* cond = nullptr);
// vnhc-attract: the flown law in closed form (core/laws/vnhc_attract.hpp), and the same task
// through the generic solver, its independent check.
Inputs vnhc_attract_closed_form(const KinematicState<double>& x, const LawContext& c);
Inputs vnhc_attract(const KinematicState<double>& x, const LawContext& c, double* cond = nullptr);

// t is the time since the last reset (lee-se3's reference depends on it). z is the law's state
// (nullptr: its initial state at x, i.e. a law that has just started).
Inputs compute_inputs(LawKind law, const KinematicState<double>& x, const LawContext& c, double t = 0.0,
                      const LawState* z = nullptr, LawReport* report = nullptr);

}  // namespace sightline
