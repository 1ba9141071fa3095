// A real vehicle under the laws: the Crazyflie preset with its rotors, a kick that saturates
// them and the recovery, a law whose mass is 10 % wrong, and the scenario keys that set them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/run/simulation.hpp"
#include "tests/core/scenario_error.hpp"
#include "tests/core/test_support.hpp"

namespace sightline {
namespace {

Scenario crazyflie(LawKind law) {
  Scenario s = builtin_scenario("orbit");
  EXPECT_TRUE(apply_vehicle_preset(s, "crazyflie"));
  choose_law(s, law);
  return s;
}

TEST(RealVehicle, TheCrazyfliePresetIsTheIdentifiedAirframe) {
  const Scenario s = crazyflie(LawKind::VnhcAttract);
  EXPECT_EQ(s.vehicle.mass, 0.03);
  EXPECT_EQ(s.vehicle.inertia, Vec3(1.43e-5, 1.43e-5, 2.89e-5));
  EXPECT_EQ(s.actuators.model, ActuatorModel::Rotors);
  EXPECT_EQ(s.actuators.arm, 0.046);
  EXPECT_EQ(s.actuators.k_thrust, 2.3e-8);
  EXPECT_EQ(s.actuators.k_drag, 7.8e-11);
  EXPECT_EQ(s.actuators.speed_max, 2500.0);
  EXPECT_EQ(s.actuators.time_constant, 0.072);
  // And the paper's stays ideal.
  const Scenario paper = builtin_scenario("orbit");
  EXPECT_EQ(paper.actuators.model, ActuatorModel::Ideal);
  EXPECT_EQ(paper.vehicle_preset, "paper");
}

TEST(RealVehicle, OnTheOrbitTheRotorsCarryTheWeightWithinTheirLimits) {
  Simulation sim(crazyflie(LawKind::VnhcAttract));
  const double t_max = 2.3e-8 * 2500.0 * 2500.0;
  double peak_error = 0;
  for (int i = 0; i < 5000; ++i) {
    ASSERT_TRUE(sim.step());
    const Sample& s = sim.sample();
    ASSERT_FALSE(s.saturated) << "t = " << s.t;
    ASSERT_GT(s.rotor_thrust.minCoeff(), 0.0);
    ASSERT_LT(s.rotor_thrust.maxCoeff(), t_max);
    peak_error = std::max({peak_error, std::abs(s.m.e_pt), std::abs(s.m.e_z)});
  }
  // The orbit is a relative equilibrium with constant thrust: the lag has nothing to lag.
  EXPECT_LT(peak_error, 1e-9);
  // The rotors lift more than the weight (the thrust leans toward the target).
  const Sample& s = sim.sample();
  EXPECT_GT(s.rotor_thrust.sum(), 0.03 * 9.8);
  EXPECT_NEAR(s.rotor_thrust.sum(), s.u.f, 1e-9);
}

// The GUI's "Done when": the Crazyflie kicked, a rotor at its limit, and the recovery.
TEST(RealVehicle, AKickSaturatesARotorAndTheVehicleRecovers) {
  // lee-se3 (the law that handles the 72 ms motor lag best; docs/laws.md) falling at 1 m/s and
  // pitched 30 deg: the law asks for more thrust and pitch torque than the rotors have.
  Scenario s = crazyflie(LawKind::LeeSe3);
  s.sim.duration = 10;
  Simulation sim(s);
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(sim.step());
  sim.apply_kick({Vec3(0, 0, -1.0), Vec3(0.0, 30.0 * std::numbers::pi / 180, 0.0)});
  double first_saturated = -1, last_saturated = -1, late_error = 0;
  test::run(sim, [&](const Sample& x) {
    if (x.saturated) {
      if (first_saturated < 0) first_saturated = x.t;
      last_saturated = x.t;
    }
    if (x.t >= 8) late_error = std::max({late_error, std::abs(x.m.e_pt), std::abs(x.m.e_z)});
  });
  ASSERT_EQ(sim.steps(), sim.total_steps()) << "left the regular set at t = " << sim.time();
  EXPECT_GE(first_saturated, 0.5) << "a rotor saturated after the kick";
  EXPECT_LT(last_saturated, 3.0) << "and came off its limit";
  EXPECT_LT(late_error, 1e-3) << "back on the task";
}

TEST(RealVehicle, AMotorLagIsAStateThatFollowsTheCommand) {
  Scenario s = crazyflie(LawKind::LeeSe3);
  Simulation sim(s);
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(sim.step());
  const double before = sim.sample().rotor_thrust.sum();
  sim.apply_kick({Vec3(0, 0, -0.5), Vec3::Zero()});  // falling: the law asks for more thrust
  const double asked = sim.sample().u.f;
  ASSERT_GT(asked, before * 1.05);
  EXPECT_NEAR(sim.sample().rotor_thrust.sum(), before, 1e-12) << "the motors have not moved yet";
  ASSERT_TRUE(sim.step());
  const double after_one = sim.sample().rotor_thrust.sum();
  EXPECT_GT(after_one, before);
  // One step of a 72 ms lag moves the speed about dt / tau of the way.
  EXPECT_LT(after_one - before, 0.05 * (asked - before));
}

TEST(RealVehicle, TheStationLawHoldsTheAltitudeWithATenPercentMassError) {
  for (const double believed : {0.9, 1.1}) {
    Scenario s = builtin_scenario("vertical-kick");
    choose_law(s, LawKind::VnhcStation);
    s.law_model.mass = believed;
    s.sim.duration = 20;
    Simulation sim(s);
    double late_e_z = 0;
    test::run(sim, [&](const Sample& x) {
      if (x.t >= 15) late_e_z = std::max(late_e_z, std::abs(x.m.e_z));
    });
    ASSERT_EQ(sim.steps(), sim.total_steps());
    EXPECT_LE(late_e_z, 1e-4) << "believed mass " << believed;
    // The observer takes the error for a vertical force: (m_law - m) g of it, here about 1 N.
    EXPECT_NEAR(sim.sample().wind_estimate.z(), (believed - 1.0) * 9.8, 0.02) << believed;
    EXPECT_EQ(sim.sample().law_mass, believed);
  }
  // Without an observer vnhc-attract keeps an altitude offset.
  Scenario s = builtin_scenario("vertical-kick");
  choose_law(s, LawKind::VnhcAttract);
  s.law_model.mass = 1.1;
  s.sim.duration = 20;
  Simulation sim(s);
  test::run(sim, [](const Sample&) {});
  EXPECT_GT(std::abs(sim.sample().m.e_z), 1e-2);
}

// A proportional altitude loop that believes the mass m_law commands f = m_law (g - K e) and
// settles where that lifts the true mass: e = (m_law - m) g / (m_law K), K = k_z lambda_z for
// vnhc-attract (mu = e' + lambda e, mu' = -k mu) and k_position for lee-se3.
TEST(RealVehicle, TheProportionalLawsKeepTheOffsetTheirGainsPredict) {
  for (const LawKind law : {LawKind::VnhcAttract, LawKind::LeeSe3}) {
    Scenario s = builtin_scenario("vertical-kick");
    choose_law(s, law);
    s.law_model.mass = 1.1;
    s.sim.duration = 30;
    const double stiffness = law == LawKind::LeeSe3 ? s.gains.k_position : s.gains.k_z * s.gains.lambda_z;
    ASSERT_GT(stiffness, 0);
    const double expected = (1.1 - s.vehicle.mass) * s.vehicle.gravity / (1.1 * stiffness);
    Simulation sim(s);
    test::run(sim, [](const Sample&) {});
    ASSERT_EQ(sim.steps(), sim.total_steps()) << law_name(law);
    EXPECT_NEAR(std::abs(sim.sample().m.e_z), expected, 0.02 * expected) << law_name(law);
  }
}

TEST(RealVehicle, ScenarioKeysSetTheVehicleTheRotorsTheEstimateAndTheModel) {
  const Scenario s = parse_scenario_yaml(R"(
vehicle: {preset: crazyflie, mass: 0.032}
actuators: {layout: plus, time_constant: 0.03, speed_max: 2600}
estimate: {seed: 12345678901234, position_noise: 0.001, attitude_noise: 0.002, gyro_bias: [0.01, 0, 0], delay: 0.004}
law_model: {mass: 0.035, inertia: [1.5e-5, 1.5e-5, 3e-5]}
sim: {law: vnhc-attract}
)", "cf.yaml");
  EXPECT_EQ(s.vehicle.mass, 0.032);
  EXPECT_EQ(s.vehicle.inertia.x(), 1.43e-5) << "the preset's, where the file says nothing";
  EXPECT_EQ(s.actuators.layout, RotorLayout::Plus);
  EXPECT_EQ(s.actuators.time_constant, 0.03);
  EXPECT_EQ(s.actuators.speed_max, 2600);
  EXPECT_EQ(s.actuators.k_thrust, 2.3e-8);
  EXPECT_EQ(s.estimate.seed, 12345678901234u);
  EXPECT_EQ(s.estimate.attitude_noise, 0.002);
  EXPECT_EQ(s.estimate.gyro_bias, Vec3(0.01, 0, 0));
  EXPECT_EQ(s.estimate.delay, 0.004);
  EXPECT_EQ(s.law_model.mass, 0.035);
  EXPECT_EQ(law_vehicle(s.vehicle, s.law_model).inertia, Vec3(1.5e-5, 1.5e-5, 3e-5));
}

TEST(RealVehicle, BadSettingsAreRefusedNamingTheKey) {
  const auto error = [](const std::string& yaml) { return error_of(yaml); };
  EXPECT_NE(error("actuators: {model: rotors, time_constant: -0.01}").find("actuators.time_constant"),
            std::string::npos);
  const std::string weak = error("vehicle: {preset: crazyflie}\nactuators: {speed_max: 1700}");
  EXPECT_NE(weak.find("actuators.speed_max"), std::string::npos) << weak;
  EXPECT_NE(weak.find("hover thrust"), std::string::npos) << weak;
  EXPECT_NE(error("estimate: {delay: 0.0015}").find("estimate.delay"), std::string::npos);
  EXPECT_NE(error("estimate: {velocity_noise: .nan}").find("estimate.velocity_noise"), std::string::npos);
  EXPECT_NE(error("estimate: {seed: -3}").find("estimate.seed"), std::string::npos);
  EXPECT_NE(error("vehicle: {preset: hummingbird}").find("vehicle.preset"), std::string::npos);
  EXPECT_NE(error("actuators: {layout: hexa}").find("actuators.layout"), std::string::npos);
  EXPECT_NE(error("law_model: {mass: -1}").find("law_model.mass"), std::string::npos);
  EXPECT_NE(error("vehicle: {preset: crazyflie}\nactuators: {time_constant: 0.001}").find("actuators.time_constant"),
            std::string::npos);
}

TEST(RealVehicle, SettingsChangedInFlightAreValidatedAndKeepTheRun) {
  Simulation sim(crazyflie(LawKind::VnhcAttract));
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(sim.step());
  Actuators weak = sim.scenario().actuators;
  weak.speed_max = 1000;
  EXPECT_THROW(sim.set_actuators(weak), ConfigError);
  EXPECT_EQ(sim.scenario().actuators.speed_max, 2500) << "a refused setting changes nothing";
  EXPECT_THROW(sim.set_estimate({.delay = 0.0005}), ConfigError);
  sim.set_estimate({.seed = 3, .attitude_noise = 1e-3});
  EXPECT_EQ(sim.steps(), 200u);
  EXPECT_NE(sim.sample().seen.q.coeffs(), sim.state().q.coeffs());
  sim.set_vehicle_preset("paper");
  EXPECT_EQ(sim.steps(), 0u) << "a new airframe starts its run afresh";
  EXPECT_EQ(sim.scenario().vehicle.mass, 1.0);
  EXPECT_THROW(sim.set_vehicle_preset("nope"), ConfigError);
}

}  // namespace
}  // namespace sightline
