// The colours of Sightline's scene (RGBA in [0, 1]): the GUI draws with them and --ros2's
// markers carry them, so rviz2 shows what the GUI shows. Pure data, no GL. The GUI tests look
// for them in rendered frames.
#pragma once

#include <algorithm>
#include <array>

namespace sightline::colors {

inline constexpr float background[3] = {0.085f, 0.095f, 0.125f};
inline constexpr float b1[3] = {0.95f, 0.18f, 0.16f};
inline constexpr float b2[3] = {0.25f, 0.85f, 0.30f};
inline constexpr float b3[3] = {0.25f, 0.50f, 1.00f};
inline constexpr float arc[3] = {0.35f, 0.90f, 1.00f};
inline constexpr float plane[4] = {0.35f, 0.60f, 1.00f, 0.16f};
inline constexpr float target[3] = {1.00f, 0.78f, 0.20f};
inline constexpr float trail[3] = {0.95f, 0.55f, 1.00f};
inline constexpr float other_trail[3] = {0.55f, 0.80f, 0.65f};  // trails of the vehicles not followed

// The line of sight's colour at pointing error e_pt: green on target, through yellow, to
// orange at e_pt >= 0.5.
inline std::array<float, 4> pointing_error(double e_pt) {
  const float e = std::clamp(float(e_pt) / 0.5f, 0.0f, 1.0f);
  if (e < 0.5f) return {0.30f + 1.4f * e, 0.95f, 0.35f - 0.3f * e, 1.0f};
  return {1.0f, 0.95f - 1.1f * (e - 0.5f), 0.20f, 1.0f};
}

}  // namespace sightline::colors
