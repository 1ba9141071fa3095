// Colours and window flags shared by the frame loop (app.cpp) and the panels (panels.cpp).
#pragma once

#include <imgui.h>

namespace sightline::gui {

inline ImU32 col(const float c[3], float a = 1.0f) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], a));
}

inline constexpr float kPanelBg[3] = {0.115f, 0.125f, 0.155f};
inline constexpr float kStatusBg[3] = {0.07f, 0.075f, 0.09f};

// Fixed panels: the layout is the program's, not the user's (and nothing is saved).
inline constexpr ImGuiWindowFlags kPanel = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                           ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                                           ImGuiWindowFlags_NoBringToFrontOnFocus;

}  // namespace sightline::gui
