#include "app/gui/camera.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sightline::gui {

namespace {
constexpr float kDeg = 3.14159265358979f / 180.0f;
}

void OrbitCamera::frame(const Vec3& target, double z0, double radius, float aspect) {
  const float r = float(std::max(radius, 0.2));
  center = Vec3f(float(target.x()), float(target.y()), float(0.5 * (target.z() + z0)));
  // The arc, its plane's corners and the target must all project inside 88% of the view.
  std::vector<Vec3f> pts{target.cast<float>()};
  for (int i = 0; i < 48; ++i) {
    const float a = 2 * 3.14159265f * float(i) / 48;
    pts.emplace_back(float(target.x()) + r * std::cos(a), float(target.y()) + r * std::sin(a), float(z0));
  }
  const auto fits = [&] {
    const Mat4f vp = view_projection(aspect);
    for (const Vec3f& p : pts) {
      const Eigen::Vector4f c = vp * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
      if (c.w() <= 0 || std::abs(c.x() / c.w()) > 0.88f || std::abs(c.y() / c.w()) > 0.88f) return false;
    }
    return true;
  };
  float lo = 0.2f, hi = 200.0f;
  for (int it = 0; it < 40; ++it) {
    distance = 0.5f * (lo + hi);
    (fits() ? hi : lo) = distance;
  }
  distance = hi;
}

void OrbitCamera::rotate(float dx, float dy) {
  yaw_deg -= 0.3f * dx;
  pitch_deg = std::clamp(pitch_deg + 0.3f * dy, -85.0f, 85.0f);
}

void OrbitCamera::zoom(float wheel_steps) {
  distance = std::clamp(distance * std::pow(0.9f, wheel_steps), 0.2f, 200.0f);
}

void OrbitCamera::pan(float dx, float dy, float height) {
  const Mat4f v = view();
  const Vec3f right = v.block<1, 3>(0, 0).transpose();
  const Vec3f up = v.block<1, 3>(1, 0).transpose();
  const float scale = 2.0f * distance * std::tan(0.5f * fov_deg * kDeg) / std::max(height, 1.0f);
  center += (-dx * right + dy * up) * scale;
}

Vec3f OrbitCamera::eye() const {
  const float yaw = yaw_deg * kDeg, pitch = pitch_deg * kDeg;
  return center + distance * Vec3f(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

Mat4f OrbitCamera::view() const {
  const Vec3f e = eye();
  const Vec3f f = (center - e).normalized();
  Vec3f s = f.cross(Vec3f::UnitZ());
  if (s.norm() < 1e-6f) s = Vec3f::UnitX();
  s.normalize();
  const Vec3f u = s.cross(f);
  Mat4f m = Mat4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(e);
  m(1, 3) = -u.dot(e);
  m(2, 3) = f.dot(e);
  return m;
}

Mat4f OrbitCamera::projection(float aspect) const {
  const float n = std::max(0.01f, distance * 0.01f), fa = distance * 20.0f + 50.0f;
  const float t = 1.0f / std::tan(0.5f * fov_deg * kDeg);
  Mat4f p = Mat4f::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (fa + n) / (n - fa);
  p(2, 3) = 2.0f * fa * n / (n - fa);
  p(3, 2) = -1.0f;
  return p;
}

std::optional<Eigen::Vector2f> project(const Mat4f& view_projection, const Viewport& vp, const Vec3f& p) {
  const Eigen::Vector4f c = view_projection * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
  if (c.w() <= 1e-6f) return std::nullopt;
  const float nx = c.x() / c.w(), ny = c.y() / c.w();
  return Eigen::Vector2f(float(vp.x) + (0.5f * nx + 0.5f) * float(vp.width),
                         float(vp.y) + (0.5f - 0.5f * ny) * float(vp.height));
}

}  // namespace sightline::gui
