// Orbit camera of the 3D view (z up): yaw/pitch/distance about a centre point, perspective
// projection, and the world-to-pixel projection tests use to find things in screenshots.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "core/vehicle/types.hpp"

namespace sightline::gui {

using Vec3f = Eigen::Vector3f;
using Mat4f = Eigen::Matrix4f;

// A rectangle of the framebuffer in pixels, origin top-left (ImGui's convention).
struct Viewport {
  int x = 0, y = 0, width = 1, height = 1;
  float aspect() const { return height > 0 ? float(width) / float(height) : 1.0f; }
};

class OrbitCamera {
 public:
  Vec3f center{0, 0, 0.3f};
  float yaw_deg = -55.0f;   // azimuth of the eye about the centre, from +x
  float pitch_deg = 32.0f;  // elevation of the eye
  float distance = 3.0f;
  float fov_deg = 40.0f;    // vertical
  bool follow = false;      // keep the centre on the vehicle

  // Default framing: the whole line-of-sight arc (radius r at altitude z0 about the target)
  // and the target fit in a viewport of the given aspect.
  void frame(const Vec3& target, double z0, double radius, float aspect);

  // Mouse gestures, in pixels of a viewport `height` tall.
  void rotate(float dx, float dy);
  void zoom(float wheel_steps);
  void pan(float dx, float dy, float height);

  Vec3f eye() const;
  Mat4f view() const;
  Mat4f projection(float aspect) const;
  Mat4f view_projection(float aspect) const { return projection(aspect) * view(); }
};

// World point -> framebuffer pixel (x right, y down); nullopt if behind the camera.
std::optional<Eigen::Vector2f> project(const Mat4f& view_projection, const Viewport& vp, const Vec3f& p);

}  // namespace sightline::gui
