// The 3D view: ground grid, target marker, translucent altitude plane z = z0, the
// line-of-sight orbit arc, the flown trail (fading), the quadrotor (body, four arms, rotors)
// with its body axes b1 red / b2 green / b3 blue, and the line of sight coloured by the
// pointing error. It draws into whatever framebuffer is bound; it knows nothing of windows,
// EGL or ImGui (the two context pieces live in gl_context.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "app/gui/camera.hpp"
#include "core/scene_colours.hpp"
#include "core/run/simulation.hpp"

namespace sightline::gui {

// Another vehicle on the domain (--connect): drawn muted, with its own trail.
struct OtherVehicle {
  State x;
  std::span<const Vec3f> trail;          // oldest first
  std::span<const std::uint8_t> breaks;  // aligned with trail: non-zero = no segment into point i
};

struct SceneInput {
  State vehicle;
  Vec3 target = Vec3::Zero();
  double altitude = 0.58;    // z0
  double arc_radius = 0.9;   // the line-of-sight orbit drawn at z0 about the target
  double pointing_error = 0; // e_pt, colours the line of sight
  std::span<const Vec3f> trail;  // oldest first; faded towards the oldest
  std::span<const std::uint8_t> trail_breaks;  // aligned with trail (or empty): a hole before point i
  bool regular = true;
  std::span<const OtherVehicle> others;
  std::optional<State> ghost;  // the state the law sees, drawn muted beside the truth
};

// Colours of the scene: core/scene_colours.hpp (sightline::colors).

// Sizes of the drawn model (m).
inline constexpr float kAxisLength = 0.40f;
inline constexpr float kArmLength = 0.18f;

class SceneRenderer {
 public:
  SceneRenderer();  // needs a current GL 3.3 context; compiles the embedded shaders (throws)
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Clears `vp` of the bound framebuffer (fb_height tall) and draws the scene into it.
  void draw(const SceneInput& scene, const OrbitCamera& camera, const Viewport& vp, int fb_height);

  // The camera matrices of the last draw (for picking and for tests).
  const Mat4f& view_projection() const { return view_projection_; }
  const Viewport& viewport() const { return viewport_; }
  std::size_t vertex_count() const { return vertex_count_; }

  struct Vertex {
    float x, y, z, r, g, b, a;
  };

 private:
  void upload_and_draw(const std::vector<Vertex>& v, unsigned mode);
  // Body, arms, motors and rotor discs at p with attitude R; `muted` for a vehicle not followed.
  void quadrotor(const State& x, bool muted);

  std::uint32_t program_ = 0, vao_ = 0, vbo_ = 0;
  int loc_vp_ = -1, loc_fog_color_ = -1, loc_fog_near_ = -1, loc_fog_far_ = -1;
  std::vector<Vertex> lines_, solid_, translucent_;  // reused every frame
  Mat4f view_projection_ = Mat4f::Identity();
  Viewport viewport_;
  std::size_t vertex_count_ = 0;
};

}  // namespace sightline::gui
