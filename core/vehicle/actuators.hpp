// Rotors: what turns the law's commanded (f, tau) into what the airframe feels. Four rotors in
// an X or + layout, each a thrust k_thrust w^2 along b3 and a drag torque k_drag w^2 about it,
// speeds limited to [speed_min, speed_max] and lagging their command by a first-order motor
// (docs/laws.md, "A real vehicle"). Ideal actuators deliver the command exactly, as the paper's.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/vehicle/rotor_allocation.hpp"
#include "core/vehicle/types.hpp"

namespace sightline {

using Vec4 = Eigen::Vector4d;

enum class ActuatorModel : std::uint8_t { Ideal, Rotors };
enum class RotorLayout : std::uint8_t { X, Plus };

// Rotor i sits at arm * (cos a_i, sin a_i) in the b1-b2 plane, a_i = 45, -45, -135, 135 deg (X)
// or 0, -90, 180, 90 deg (+); its drag adds s_i k_drag w_i^2 to tau3, s = +1, -1, +1, -1 (the
// order and directions of RotorPy's quadrotors).
struct Actuators {
  ActuatorModel model = ActuatorModel::Ideal;
  RotorLayout layout = RotorLayout::X;
  double arm = 0.2;            // m, centre to rotor axis
  double k_thrust = 1e-5;      // N/(rad/s)^2
  double k_drag = 1e-7;        // N m/(rad/s)^2
  double speed_min = 0.0;      // rad/s
  double speed_max = 1e4;      // rad/s
  double time_constant = 0.0;  // s, first-order motor lag (0: none)

  bool operator==(const Actuators&) const = default;
};

// Per-rotor thrust limits [N].
inline double min_rotor_thrust(const Actuators& a) { return a.k_thrust * a.speed_min * a.speed_min; }
inline double max_rotor_thrust(const Actuators& a) { return a.k_thrust * a.speed_max * a.speed_max; }

// Names the key and the value of the first bad setting; hover_thrust = m g of the vehicle flown
// (the rotors must lift it; 0: not checked).
std::optional<std::string> actuators_problem(const Actuators& a, double hover_thrust);
const char* layout_name(RotorLayout l);            // "x", "plus"
std::optional<RotorLayout> parse_layout(const std::string& s);
const char* actuator_model_name(ActuatorModel m);  // "ideal", "rotors"
std::optional<ActuatorModel> parse_actuator_model(const std::string& s);

// Whether the airframe feels the command itself, and whether its motors lag it.
inline bool is_ideal(const Actuators& a) { return a.model == ActuatorModel::Ideal; }
inline bool is_lagging(const Actuators& a) { return !is_ideal(a) && a.time_constant > 0; }

// The mixing matrix of one set of rotors and its allocation. Precomputed once per setting, so a
// step spends a few dozen flops on it.
class RotorSet {
 public:
  explicit RotorSet(const Actuators& a = {});

  const Actuators& settings() const { return a_; }
  bool ideal() const { return is_ideal(a_); }
  bool lagging() const { return is_lagging(a_); }

  // (f, tau) of four rotor thrusts.
  Inputs wrench(const Vec4& thrust) const;
  // The exact, unlimited inverse of wrench() (what ideal actuators would need).
  Vec4 exact_thrusts(const Inputs& u) const;

  // Rotor thrusts within [min, max] for a command, by priority: roll and pitch torque first
  // (the tilt steers the thrust, and with it altitude and pointing), then yaw torque, then
  // collective thrust. A torque that does not fit is scaled down, keeping its direction; the
  // collective thrust is moved as little as the torques allow. `saturated` if anything gave.
  struct Allocation {
    Vec4 thrust;
    bool saturated;
  };
  Allocation allocate(const Inputs& u) const;

  double speed_of(double thrust) const { return plant::speed_of(thrust, a_.k_thrust); }
  Vec4 speeds_of(const Vec4& thrust) const;
  Vec4 thrusts_of(const Vec4& speed) const;
  const Eigen::Matrix4d& mix() const { return mix_; }      // [f; tau] = mix() T
  const Eigen::Matrix4d& unmix() const { return unmix_; }  // its inverse
  // The same rotors for core/vehicle/rotor_allocation.hpp, which every method above calls (the
  // fleet's lanes call it too).
  const plant::Rotors<double>& plain() const { return plain_; }

 private:
  Actuators a_;
  Eigen::Matrix4d mix_;    // [f; tau] = mix_ T
  Eigen::Matrix4d unmix_;  // its inverse
  double t_min_, t_max_;
  plant::Rotors<double> plain_;
};

}  // namespace sightline
