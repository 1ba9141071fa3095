#include "core/vehicle/actuators.hpp"

#include <numbers>

#include <fmt/format.h>

namespace sightline {

const char* layout_name(RotorLayout l) { return l == RotorLayout::X ? "x" : "plus"; }

std::optional<RotorLayout> parse_layout(const std::string& s) {
  if (s == "x") return RotorLayout::X;
  if (s == "plus" || s == "+") return RotorLayout::Plus;
  return std::nullopt;
}

const char* actuator_model_name(ActuatorModel m) { return m == ActuatorModel::Ideal ? "ideal" : "rotors"; }

std::optional<ActuatorModel> parse_actuator_model(const std::string& s) {
  if (s == "ideal") return ActuatorModel::Ideal;
  if (s == "rotors") return ActuatorModel::Rotors;
  return std::nullopt;
}

std::optional<std::string> actuators_problem(const Actuators& a, double hover_thrust) {
  const auto positive = [](const char* key, double v) -> std::optional<std::string> {
    if (!std::isfinite(v) || !(v > 0)) return fmt::format("actuators.{}: must be a positive number, got {}", key, v);
    return std::nullopt;
  };
  for (const auto& [key, v] : {std::pair{"arm", a.arm}, {"k_thrust", a.k_thrust}, {"k_drag", a.k_drag},
                               {"speed_max", a.speed_max}})
    if (auto p = positive(key, v)) return p;
  if (!std::isfinite(a.speed_min) || a.speed_min < 0)
    return fmt::format("actuators.speed_min: must be >= 0 rad/s, got {}", a.speed_min);
  if (!std::isfinite(a.time_constant) || a.time_constant < 0)
    return fmt::format("actuators.time_constant: must be >= 0 s (0: no motor lag), got {}", a.time_constant);
  if (a.model == ActuatorModel::Ideal) return std::nullopt;  // the limits bind only real rotors
  if (!(a.speed_min < a.speed_max))
    return fmt::format("actuators.speed_min: {} rad/s must be below speed_max = {} rad/s", a.speed_min, a.speed_max);
  if (!(hover_thrust > 0)) return std::nullopt;  // no vehicle to lift yet (a command's first check)
  const double most = 4 * max_rotor_thrust(a), least = 4 * min_rotor_thrust(a);
  if (!(most > hover_thrust))
    return fmt::format("actuators.speed_max: {} rad/s gives four rotors at most {:.6g} N, not above the hover "
                       "thrust m g = {:.6g} N", a.speed_max, most, hover_thrust);
  if (!(least < hover_thrust))
    return fmt::format("actuators.speed_min: {} rad/s gives four rotors at least {:.6g} N, not below the hover "
                       "thrust m g = {:.6g} N (the vehicle could not descend)", a.speed_min, least, hover_thrust);
  return std::nullopt;
}

RotorSet::RotorSet(const Actuators& a) : a_(a), t_min_(min_rotor_thrust(a)), t_max_(max_rotor_thrust(a)) {
  const double first = a.layout == RotorLayout::X ? 45.0 : 0.0;
  const double c = a.k_drag / a.k_thrust;  // drag torque per newton of thrust [m]
  for (int i = 0; i < 4; ++i) {
    const double angle = (first - 90.0 * i) * std::numbers::pi / 180.0;
    const double rx = a.arm * std::cos(angle), ry = a.arm * std::sin(angle);
    // r x (T b3) = (ry T, -rx T, 0), plus the rotor's drag about b3.
    mix_.col(i) << 1.0, ry, -rx, (i % 2 == 0 ? c : -c);
  }
  unmix_ = mix_.inverse();
}

Inputs RotorSet::wrench(const Vec4& thrust) const {
  const Vec4 w = mix_ * thrust;
  return {w(0), w.tail<3>()};
}

Vec4 RotorSet::exact_thrusts(const Inputs& u) const {
  return unmix_ * Vec4(u.f, u.tau.x(), u.tau.y(), u.tau.z());
}

RotorSet::Allocation RotorSet::allocate(const Inputs& u) const {
  // The layouts are symmetric: a thrust added to every rotor changes f alone (unmix_'s first
  // column is 1/4 each), so the torques can be fitted first and the collective after.
  const double range = t_max_ - t_min_;
  bool saturated = false;
  Vec4 tilt = unmix_.col(1) * u.tau.x() + unmix_.col(2) * u.tau.y();
  const double spread = tilt.maxCoeff() - tilt.minCoeff();
  if (spread > range) {
    tilt *= range / spread;
    saturated = true;
  }
  const Vec4 yaw = unmix_.col(3) * u.tau.z();
  double s = 1.0;  // the largest share of the yaw torque whose spread still fits
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (const double dy = yaw(i) - yaw(j); dy > 0) s = std::min(s, (range - (tilt(i) - tilt(j))) / dy);
  if (s < 1.0) {
    s = std::max(s, 0.0);
    saturated = true;
  }
  const Vec4 torques = tilt + s * yaw;
  const double lo = t_min_ - torques.minCoeff(), hi = t_max_ - torques.maxCoeff();
  double collective = 0.25 * u.f;
  if (collective < lo) {
    collective = lo;
    saturated = true;
  } else if (collective > hi) {
    collective = hi;
    saturated = true;
  }
  return {torques + Vec4::Constant(collective), saturated};
}

}  // namespace sightline
