// The rotors (core/vehicle/actuators.hpp): the mixing matrix's geometry, the exact inverse, and the
// saturating allocation's priority (roll and pitch, then yaw, then collective thrust).
#include <gtest/gtest.h>

#include "core/vehicle/actuators.hpp"

namespace sightline {
namespace {

Actuators crazyflie_rotors() {
  return {.model = ActuatorModel::Rotors, .layout = RotorLayout::X, .arm = 0.046, .k_thrust = 2.3e-8,
          .k_drag = 7.8e-11, .speed_min = 0.0, .speed_max = 2500.0, .time_constant = 0.0};
}

void expect_wrench(const Inputs& got, const Inputs& want, double tol) {
  EXPECT_NEAR(got.f, want.f, tol);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got.tau(i), want.tau(i), tol) << "tau" << i + 1;
}

TEST(Rotors, OneRotorsThrustTurnsTheBodyAboutTheAxesItsPositionSays) {
  for (const RotorLayout layout : {RotorLayout::X, RotorLayout::Plus}) {
    Actuators a = crazyflie_rotors();
    a.layout = layout;
    const RotorSet r(a);
    const double arm = 0.046, c = 7.8e-11 / 2.3e-8;
    // Rotor 1: front-left (X, at 45 deg) or front (+): 1 N of it.
    const Inputs w = r.wrench(Vec4(1, 0, 0, 0));
    EXPECT_DOUBLE_EQ(w.f, 1.0);
    if (layout == RotorLayout::X) {
      EXPECT_NEAR(w.tau.x(), arm / std::sqrt(2.0), 1e-15);   // r_y T: rolls about b1
      EXPECT_NEAR(w.tau.y(), -arm / std::sqrt(2.0), 1e-15);  // -r_x T: pitches b1 down
    } else {
      EXPECT_NEAR(w.tau.x(), 0.0, 1e-15);
      EXPECT_NEAR(w.tau.y(), -arm, 1e-15);
    }
    EXPECT_NEAR(w.tau.z(), c, 1e-18);
    EXPECT_NEAR(r.wrench(Vec4(0, 1, 0, 0)).tau.z(), -c, 1e-18) << "rotors 1 and 2 spin opposite ways";
  }
}

TEST(Rotors, TheExactThrustsDeliverTheCommand) {
  const RotorSet r(crazyflie_rotors());
  const Inputs u{0.31, Vec3(1.2e-4, -0.7e-4, 3e-6)};
  expect_wrench(r.wrench(r.exact_thrusts(u)), u, 1e-15);
  const RotorSet::Allocation a = r.allocate(u);
  EXPECT_FALSE(a.saturated);
  expect_wrench(r.wrench(a.thrust), u, 1e-15);
}

TEST(Rotors, ATorqueBeyondTheRotorsIsScaledKeepingItsDirection) {
  const RotorSet r(crazyflie_rotors());
  const double t_max = 2.3e-8 * 2500.0 * 2500.0;
  const Inputs u{0.29, Vec3(0.02, 0.01, 0.0)};  // far more roll than 0.046 m can give
  const RotorSet::Allocation a = r.allocate(u);
  EXPECT_TRUE(a.saturated);
  EXPECT_GE(a.thrust.minCoeff(), -1e-15);
  EXPECT_LE(a.thrust.maxCoeff(), t_max + 1e-15);
  const Inputs got = r.wrench(a.thrust);
  EXPECT_NEAR(got.tau.y() / got.tau.x(), 0.5, 1e-12) << "the torque's direction is kept";
  // The whole thrust range is spent on the tilt: one rotor at each limit.
  EXPECT_NEAR(a.thrust.maxCoeff() - a.thrust.minCoeff(), t_max, 1e-15);
}

TEST(Rotors, YawGivesBeforeRollAndPitchAndThrustGivesBeforeEitherTorque) {
  const RotorSet r(crazyflie_rotors());
  const double t_max = 2.3e-8 * 2500.0 * 2500.0;
  // Roll that fits, yaw that does not: the roll is delivered exactly, the yaw in part.
  const Inputs yaw_heavy{0.29, Vec3(2e-3, 0.0, 1e-3)};
  const RotorSet::Allocation a = r.allocate(yaw_heavy);
  EXPECT_TRUE(a.saturated);
  const Inputs got = r.wrench(a.thrust);
  EXPECT_NEAR(got.tau.x(), 2e-3, 1e-15);
  EXPECT_GT(got.tau.z(), 0.0);
  EXPECT_LT(got.tau.z(), 1e-3);
  // Thrust beyond four full rotors with a roll torque: the roll is delivered, the thrust gives.
  const Inputs climb{0.6, Vec3(1e-3, 0.0, 0.0)};
  const RotorSet::Allocation b = r.allocate(climb);
  EXPECT_TRUE(b.saturated);
  const Inputs got_b = r.wrench(b.thrust);
  EXPECT_NEAR(got_b.tau.x(), 1e-3, 1e-15);
  EXPECT_LT(got_b.f, 4 * t_max);
  EXPECT_NEAR(b.thrust.maxCoeff(), t_max, 1e-15) << "as much thrust as the roll leaves";
  // And no thrust asked: the rotors idle at their floor, the torque still delivered.
  const RotorSet::Allocation c = r.allocate({0.0, Vec3(1e-4, 0.0, 0.0)});
  EXPECT_TRUE(c.saturated);
  EXPECT_NEAR(r.wrench(c.thrust).tau.x(), 1e-4, 1e-16);
  EXPECT_NEAR(c.thrust.minCoeff(), 0.0, 1e-16);
}

TEST(Rotors, SpeedsAndThrustsAreInverse) {
  const RotorSet r(crazyflie_rotors());
  const Vec4 w(0.0, 100.0, 1800.0, 2500.0);
  const Vec4 back = r.speeds_of(r.thrusts_of(w));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(back(i), w(i), 1e-9);
}

TEST(Rotors, SettingsAreCheckedByKeyAndValue) {
  const double hover = 0.03 * 9.8;
  Actuators a = crazyflie_rotors();
  EXPECT_FALSE(actuators_problem(a, hover));
  a.time_constant = -0.01;
  EXPECT_NE(actuators_problem(a, hover).value_or("").find("actuators.time_constant"), std::string::npos);
  a = crazyflie_rotors();
  a.speed_max = 1700;  // 4 x 2.3e-8 x 1700^2 = 0.266 N < 0.294 N
  const std::string low = actuators_problem(a, hover).value_or("");
  EXPECT_NE(low.find("actuators.speed_max"), std::string::npos) << low;
  EXPECT_NE(low.find("hover"), std::string::npos) << low;
  a = crazyflie_rotors();
  a.k_thrust = std::nan("");
  EXPECT_NE(actuators_problem(a, hover).value_or("").find("actuators.k_thrust"), std::string::npos);
  a = crazyflie_rotors();
  a.model = ActuatorModel::Ideal;
  a.speed_max = 1.0;  // ideal actuators have no limits to check
  EXPECT_FALSE(actuators_problem(a, hover));
}

}  // namespace
}  // namespace sightline
