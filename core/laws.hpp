// Control laws for the pointing-altitude task. A law is a function of
// (state, time, vehicle, task, gains, reference) -> inputs. The VNHC family enforces
// mu' = -k mu on residuals of core/pointing_task.hpp; lee-se3 tracks the orbit as a position
// reference (core/lee_se3.hpp). docs/laws.md derives each one.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/model.hpp"

namespace sightline {

enum class LawKind {
  Vnhc,              // the paper's law: closed form from the corrected constraints, tau1 = 0
  VnhcGeneric,       // the Sec. II.C solver on the same task (AutoDiff + linear solve)
  VnhcLevel,         // + a level-horizon residual through tau1, closed form
  VnhcLevelGeneric,  // the same task through the generic solver
  VnhcAttract,       // configuration-level residuals mu = y' + lambda y (generic solver)
  LeeSe3,            // geometric tracking (Lee, Leok, McClamroch 2010) of the orbit
};

inline constexpr LawKind kAllLaws[] = {LawKind::Vnhc,        LawKind::VnhcGeneric,
                                       LawKind::VnhcLevel,   LawKind::VnhcLevelGeneric,
                                       LawKind::VnhcAttract, LawKind::LeeSe3};
std::optional<LawKind> parse_law(std::string_view name);
std::string_view law_name(LawKind law);
std::string law_list();  // "vnhc, vnhc-generic, ...": the one list messages and --help print
// Whether the law stabilizes the unstable part of the paper's zero dynamics: the roll about b1,
// which tau1 = 0 leaves free. (The VNHC laws leave the horizontal motion free: it is neutral,
// and a wind moves it; lee-se3 regulates it.)
bool stabilizes_zero_dynamics(LawKind law);
// One line for a status bar: what the law holds and what it leaves free.
std::string_view law_summary(LawKind law);

struct LawContext {
  VehicleParams vehicle;
  Task task;
  Gains gains;
  OrbitReference reference{};  // lee-se3 only
};

// The paper's law in closed form (see the derivation in core/laws.cpp).
Inputs vnhc_closed_form(const KinematicState<double>& x, const LawContext& c);
// The generic solver on the paper's task; also reports cond(A) if asked.
Inputs vnhc_generic(const KinematicState<double>& x, const LawContext& c, double* cond = nullptr);
// vnhc-level: the paper's (f, tau2, tau3) plus tau1 from the roll residual, in closed form.
Inputs vnhc_level_closed_form(const KinematicState<double>& x, const LawContext& c);
Inputs vnhc_level_generic(const KinematicState<double>& x, const LawContext& c, double* cond = nullptr);
Inputs vnhc_attract(const KinematicState<double>& x, const LawContext& c, double* cond = nullptr);

// t is the time since the last reset (only lee-se3's reference depends on it).
Inputs compute_inputs(LawKind law, const KinematicState<double>& x, const LawContext& c,
                      double t = 0.0);

}  // namespace sightline
