// RK4 for the closed loop. In the default (continuous) mode the law is evaluated at every
// stage, so RK4 integrates the closed-loop vector field. In sampled-data mode the input is
// a zero-order hold supplied by the caller. The attitude is integrated as a quaternion and
// re-normalised after every step, which keeps R on SO(3) to round-off.
#pragma once

#include "core/laws.hpp"

namespace sightline {

// The input used at every RK stage: either the law at that stage, or a held value.
struct InputPolicy {
  LawKind law = LawKind::Vnhc;
  const Inputs* held = nullptr;  // non-null: sampled-data (zero-order hold) mode
};

// One RK4 step of length dt. Returns false (and leaves x untouched) if any stage produced
// a non-finite value, so a singular law never writes NaN into the state.
bool rk4_step(State& x, double dt, const LawContext& c, const InputPolicy& policy);

}  // namespace sightline
