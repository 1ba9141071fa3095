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
  const auto row = [&](int r) { return plant::Q4<double>{mix_(r, 0), mix_(r, 1), mix_(r, 2), mix_(r, 3)}; };
  const auto col = [&](int c) { return plant::Q4<double>{unmix_(0, c), unmix_(1, c), unmix_(2, c), unmix_(3, c)}; };
  plain_ = {row(0), row(1), row(2), row(3), col(1), col(2), col(3), t_min_, t_max_, a.k_thrust,
            a.time_constant > 0 ? 1.0 / a.time_constant : 0.0};
}

namespace {
plant::Q4<double> q4(const Vec4& v) { return {v(0), v(1), v(2), v(3)}; }
Vec4 vec4(const plant::Q4<double>& q) { return {q.a, q.b, q.c, q.d}; }
}  // namespace

Inputs RotorSet::wrench(const Vec4& thrust) const { return kin::inputs_of(plant::rotor_wrench(q4(thrust), plain_)); }

Vec4 RotorSet::exact_thrusts(const Inputs& u) const {
  return unmix_ * Vec4(u.f, u.tau.x(), u.tau.y(), u.tau.z());
}

RotorSet::Allocation RotorSet::allocate(const Inputs& u) const {
  const plant::Allocation<double> a =
      plant::allocate(kin::Wrench<double>{u.f, u.tau.x(), u.tau.y(), u.tau.z()}, plain_);
  return {vec4(a.thrust), a.saturated};
}

Vec4 RotorSet::speeds_of(const Vec4& thrust) const { return vec4(plant::speeds_of(q4(thrust), a_.k_thrust)); }
Vec4 RotorSet::thrusts_of(const Vec4& speed) const { return vec4(plant::thrusts_of(q4(speed), a_.k_thrust)); }

}  // namespace sightline
