// Control laws for the pointing-altitude task. A law is a function of
// (state, vehicle, task, gains) -> inputs; both laws here enforce mu' = -k mu on the three
// residuals of core/pointing_task.hpp with tau1 = 0.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/model.hpp"

namespace sightline {

enum class LawKind {
  Vnhc,         // closed form derived from the corrected constraints
  VnhcGeneric,  // the Sec. II.C solver on the same task (AutoDiff + linear solve)
};

inline constexpr LawKind kAllLaws[] = {LawKind::Vnhc, LawKind::VnhcGeneric};
std::optional<LawKind> parse_law(std::string_view name);
std::string_view law_name(LawKind law);
std::string law_list();  // "vnhc, vnhc-generic": the one list messages and --help print

struct LawContext {
  VehicleParams vehicle;
  Task task;
  Gains gains;
};

// The closed-form law (see the derivation in core/laws.cpp).
Inputs vnhc_closed_form(const KinematicState<double>& x, const LawContext& c);

// The generic solver on the pointing-altitude task; also reports cond(A) if asked.
Inputs vnhc_generic(const KinematicState<double>& x, const LawContext& c, double* cond = nullptr);

Inputs compute_inputs(LawKind law, const KinematicState<double>& x, const LawContext& c);

}  // namespace sightline
