// Scenario files: every key optional with the paper's defaults; every mistake is an error
// whose message names the key and the value.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>

#include <string>

#include "core/laws/laws.hpp"
#include "core/run/scenario.hpp"
#include "tests/core/scenario_error.hpp"

namespace sightline {
namespace {

TEST(Scenario, EmptyFileIsThePaperSetup) {
  const Scenario s = parse_scenario_yaml("", "empty.yaml");
  EXPECT_EQ(s.vehicle.mass, 1.0);
  EXPECT_EQ(s.vehicle.gravity, 9.8);
  EXPECT_EQ(s.vehicle.inertia, Vec3(2, 2, 6));
  EXPECT_EQ(s.task.altitude, 0.58);
  EXPECT_EQ(s.sim.dt, 1e-3);
  EXPECT_EQ(s.sim.duration, 10.0);
  EXPECT_EQ(s.sim.law, LawKind::Vnhc);
  ASSERT_TRUE(std::holds_alternative<OrbitPlacement>(s.initial));
  EXPECT_EQ(std::get<OrbitPlacement>(s.initial).radius, 0.9);
}

TEST(Scenario, FullFileIsRead) {
  const Scenario s = parse_scenario_yaml(R"(
vehicle: {mass: 1.5, gravity: 9.81, inertia: [0.02, 0.03, 0.04]}
task:    {target: [1, 2, 0], altitude: 1.2}
initial:
  orbit: {radius: 2.0, angle_deg: 45, speed_scale: 0.5, vertical_speed: 0.3}
gains:   {k_z: 1, k_yaw: 2, k_pitch: 3}
sim:     {dt: 0.002, duration: 4, law: vnhc-generic, control_period: 0.01}
regularity: {min_abs_s3: 0.1, min_rho: 0.2, max_cond: 1000}
)", "full.yaml");
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.vehicle.mass, 1.5);
  EXPECT_EQ(s.vehicle.gravity, 9.81);
  EXPECT_EQ(s.vehicle.inertia, Vec3(0.02, 0.03, 0.04));
  EXPECT_EQ(s.task.target, Vec3(1, 2, 0));
  EXPECT_EQ(s.task.altitude, 1.2);
  const auto& o = std::get<OrbitPlacement>(s.initial);
  EXPECT_EQ(o.radius, 2.0);
  EXPECT_EQ(o.angle_deg, 45.0);
  EXPECT_EQ(o.speed_scale, 0.5);
  EXPECT_EQ(o.vertical_speed, 0.3);
  EXPECT_EQ(s.gains, (Gains{1, 2, 3}));
  EXPECT_EQ(s.sim.dt, 0.002);
  EXPECT_EQ(s.sim.duration, 4.0);
  EXPECT_EQ(s.sim.law, LawKind::VnhcGeneric);
  EXPECT_EQ(s.sim.control_period, 0.01);
  EXPECT_EQ(s.limits.min_abs_s3, 0.1);
  EXPECT_EQ(s.limits.min_rho, 0.2);
  EXPECT_EQ(s.limits.max_cond, 1000);
  const State x = initial_state(s);
  const Vec3 rel = x.p - s.task.target;
  EXPECT_NEAR(rel.head<2>().norm(), 2.0, 1e-14);
  EXPECT_NEAR(std::atan2(rel.y(), rel.x()), M_PI / 4, 1e-14);  // angle_deg 45
  EXPECT_NEAR(x.p.z(), 1.2, 1e-15);
  EXPECT_NEAR(x.v.z(), 0.3, 1e-15);
  // speed_scale 0.5 of sqrt(g (z0 - z*)) = sqrt(9.81 * 1.2), tangential.
  EXPECT_NEAR(x.v.head<2>().norm(), 0.5 * std::sqrt(9.81 * 1.2), 1e-14);
  EXPECT_NEAR(x.v.head<2>().dot(rel.head<2>()), 0.0, 1e-14);
}

// Any placement, speed and vehicle: Omega cancels the yaw and pitch residuals, b1 is on the
// target and b2 horizontal; only mu_z carries the vertical speed.
TEST(Scenario, OrbitPlacementCancelsYawAndPitchResiduals) {
  for (const char* yaml : {"initial: {orbit: {radius: 0.4, angle_deg: -130, speed_scale: 1.7}}",
                           "initial: {orbit: {radius: 3, angle_deg: 200, speed_scale: 0.2, vertical_speed: -0.4}}\n"
                           "task: {target: [1, -2, 0.5], altitude: 2.5}\nvehicle: {mass: 3, inertia: [1, 4, 9]}"}) {
    const Scenario s = parse_scenario_yaml(yaml, "p.yaml");
    const Metrics m = evaluate_metrics(to_kinematic(initial_state(s)), s.vehicle, s.task);
    EXPECT_NEAR(m.mu_yaw, 0.0, 1e-14) << yaml;
    EXPECT_NEAR(m.mu_pitch, 0.0, 1e-14) << yaml;
    EXPECT_NEAR(m.e_pt, 0.0, 1e-14) << yaml;
    EXPECT_NEAR(m.mu_z, std::get<OrbitPlacement>(s.initial).vertical_speed, 1e-15) << yaml;
    EXPECT_NEAR(to_kinematic(initial_state(s)).R(2, 1), 0.0, 1e-14) << "b2 horizontal";
  }
}

// Bug: cond(A) mixed 1/m with 1/J, so the default orbit with the inertia scaled by 1e6 was
// refused. In natural units (f/m, tau/J) it does not depend on the vehicle's units at all.
TEST(Scenario, RegularityDoesNotDependOnTheVehicleUnits) {
  const Scenario base = builtin_scenario("orbit");
  const double cond0 = evaluate_metrics(to_kinematic(initial_state(base)), base.vehicle, base.task).cond;
  EXPECT_GT(cond0, 1.0);
  for (double mass : {1e-9, 1e-3, 1.0, 1e3, 1e9})
    for (double inertia : {1e-9, 1e-3, 1.0, 1e6, 3e8}) {  // J = (1, 1, 3) inertia: the whole accepted range
      Scenario s = base;
      s.vehicle.mass = mass;
      s.vehicle.inertia = Vec3(1, 1, 3) * inertia;
      EXPECT_NO_THROW(validate(s)) << mass << " " << inertia;
      const KinematicState<double> x = to_kinematic(initial_state(s));
      const double cond = evaluate_metrics(x, s.vehicle, s.task).cond;
      EXPECT_NEAR(cond / cond0, 1.0, 1e-12) << mass << " " << inertia;
      double generic = 0;
      vnhc_generic(x, {s.vehicle, s.task, s.gains}, &generic);
      EXPECT_NEAR(generic / cond, 1.0, 1e-9) << "the generic solver reports the same figure";
    }
}

TEST(Scenario, ExplicitStateIsRead) {
  const Scenario s = parse_scenario_yaml(R"(
initial: {position: [1, 0, 0.58], velocity: [0, 1, 0], quaternion: [0.70710678, 0, 0, 0.70710678], omega: [0, 0, 0.5]}
)", "x.yaml");
  const State x = initial_state(s);
  EXPECT_EQ(x.p, Vec3(1, 0, 0.58));
  EXPECT_NEAR(x.q.norm(), 1.0, 1e-15);
  EXPECT_NEAR(x.q.toRotationMatrix()(1, 0), 1.0, 1e-8);
}

struct BadCase {
  const char* yaml;
  std::vector<const char*> must_mention;
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, IsRejectedNamingTheKeyAndValue) {
  const std::string msg = error_of(GetParam().yaml);
  ASSERT_FALSE(msg.empty()) << "accepted: " << GetParam().yaml;
  for (const char* word : GetParam().must_mention)
    EXPECT_NE(msg.find(word), std::string::npos) << "message: " << msg << "\nlacks: " << word;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenario,
    ::testing::Values(
        BadCase{"vehicle: {mass: -1}", {"vehicle.mass", "-1"}},
        BadCase{"vehicle: {mass: 0}", {"vehicle.mass", "0"}},
        BadCase{"vehicle: {mass: heavy}", {"vehicle.mass", "heavy"}},
        BadCase{"vehicle: {mass: .nan}", {"vehicle.mass", "finite"}},
        BadCase{"vehicle: {gravity: .inf}", {"vehicle.gravity", "finite"}},
        BadCase{"vehicle: {inertia: [2, 0, 6]}", {"vehicle.inertia[1]", "0"}},
        BadCase{"vehicle: {inertia: [2, 2]}", {"vehicle.inertia", "3 numbers"}},
        BadCase{"vehicle: {inertia: 2}", {"vehicle.inertia"}},
        BadCase{"vehicle: {inertia: [2, x, 6]}", {"vehicle.inertia[1]", "x"}},
        BadCase{"vehicle: 3", {"vehicle", "mapping"}},
        BadCase{"vehicle: {mas: 1}", {"vehicle.mas", "unknown key"}},
        BadCase{"vehicles: {}", {"vehicles", "unknown key"}},
        BadCase{"task: {altitude: [1]}", {"task.altitude", "number"}},
        BadCase{"task: {target: [0, 0, .nan]}", {"task.target[2]", "finite"}},
        BadCase{"task: {altitude: -1}", {"task.altitude", "-1", "above the target"}},
        BadCase{"initial: {orbit: {radius: 0}}", {"initial.orbit.radius", "0"}},
        BadCase{"initial: {orbit: {radius: -2}}", {"initial.orbit.radius", "-2"}},
        BadCase{"initial: {orbit: {radius: 1, spin: 2}}", {"initial.orbit.spin", "unknown key"}},
        BadCase{"initial: {orbit: {}, position: [1, 0, 0]}", {"initial", "not both"}},
        BadCase{"initial: {quaternion: [1, 1, 0, 0]}", {"initial.quaternion", "unit", "1.41"}},
        BadCase{"initial: {quaternion: [1, 0, 0]}", {"initial.quaternion"}},
        BadCase{"initial: {velocity: [1, 0, .inf]}", {"initial.velocity[2]", "finite"}},
        BadCase{"gains: {k_z: -1}", {"gains.k_z", "-1"}},
        BadCase{"gains: {k_yaw: 1e9}", {"gains.k_yaw", "1000000000", "too stiff"}},
        BadCase{"gains: {k_pitch: fast}", {"gains.k_pitch", "fast"}},
        BadCase{"sim: {dt: 0}", {"sim.dt", "0"}},
        BadCase{"sim: {dt: -0.001}", {"sim.dt", "-0.001"}},
        BadCase{"sim: {dt: .nan}", {"sim.dt", "finite"}},
        BadCase{"sim: {duration: -1}", {"sim.duration", "-1"}},
        BadCase{"sim: {law: pid}", {"sim.law", "pid"}},
        BadCase{"sim: {control_period: 0.0001}", {"sim.control_period", "0.0001"}},
        BadCase{"regularity: {min_rho: -1}", {"regularity.min_rho", "-1"}},
        BadCase{"regularity: {max_cond: 0.5}", {"regularity.max_cond", "0.5"}},
        BadCase{"regularity: {min_abs_s3: 1}", {"regularity.min_abs_s3", "1"}},
        BadCase{"sim: {dt: 0.2}", {"sim.dt", "0.2", "at most 0.1"}},
        BadCase{"sim: {dt: [1, 2]}", {"sim.dt", "number"}},
        BadCase{"[1, 2, 3]", {"mapping"}},
        BadCase{"vehicle: {mass: 1", {"YAML"}},
        BadCase{"vehicle: {[1, 2]: 1}", {"vehicle", "plain names"}},
        BadCase{"vehicle: {mass: 1, mass: -5}", {"vehicle.mass", "twice"}},
        BadCase{"gains: {k_z: 1}\n---\ngains: {k_z: 2}\n", {"more than one YAML document"}},
        BadCase{"initial: {position: [0, 0, 0]}", {"initial", "regular set", "rho"}},
        BadCase{"initial: {quaternion: [0.70710678, 0, 0.70710678, 0]}", {"initial", "regular set", "e3'b3"}},
        BadCase{"initial: {orbit: {angle_deg: 1e308}}", {"initial.orbit", "non-finite"}},
        BadCase{"vehicle: {gravity: 1e308}", {"vehicle.gravity", "1e+308", "supported range"}},
        BadCase{"vehicle: {mass: 1e-320}", {"vehicle.mass", "supported range"}},
        BadCase{"sim: {control_period: 0.0015}", {"sim.control_period", "0.0015", "whole number"}},
        BadCase{"sim: {control_period: 1e300}", {"sim.control_period", "whole number"}},
        BadCase{"gains: {k_z: 500}\nsim: {control_period: 0.05}", {"gains.k_z", "too stiff", "0.05"}}),
    [](const auto& info) {
      std::string name = std::to_string(info.index) + "_";
      for (char ch : std::string(info.param.yaml)) name += std::isalnum((unsigned char)ch) ? ch : '_';
      return name.substr(0, 48);
    });

TEST(Scenario, UnknownBuiltinListsTheChoices) {
  try {
    load_scenario("orbitt");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("orbitt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("vertical-kick"), std::string::npos);
  }
}

TEST(Scenario, MissingFileIsAnError) {
  EXPECT_THROW(load_scenario("/nonexistent/dir/s.yaml"), ConfigError);
}

TEST(Scenario, VerticalKickIsTheOrbitWithVerticalSpeed) {
  const Scenario s = builtin_scenario("vertical-kick");
  const State a = initial_state(s), b = initial_state(builtin_scenario("orbit"));
  EXPECT_DOUBLE_EQ(a.v.z(), 0.2);
  EXPECT_EQ(a.p, b.p);
  EXPECT_EQ(a.v.head<2>(), b.v.head<2>());
}

// Bug (found by tests/fuzz/scenario_yaml_fuzz.cpp): a NUL byte inside a comment, with more
// text after it, sent yaml-cpp's LoadAll into an endless loop that allocated until the process
// was killed. Control characters are not YAML; they are refused first, with their position.
TEST(Scenario, ControlCharactersAreRefusedWithTheirPosition) {
  const char raw[] = "# x\0y]\n,0 wim: {du}\n";
  const std::string nul_in_comment(raw, sizeof raw - 1);  // the NUL inside, not the terminator
  const std::string why = error_of(nul_in_comment);
  EXPECT_NE(why.find("test.yaml: line 1, column 4: control character 0x00 is not allowed"), std::string::npos) << why;
  EXPECT_NE(error_of("sim: {dt: 0.001}\ngains: {k_z: 1\x01}\n").find("line 2, column 15: control character 0x01"),
            std::string::npos);
  EXPECT_NE(error_of("task: {altitude: 1\x7f}\n").find("control character 0x7f"), std::string::npos);
  EXPECT_EQ(error_of("sim:\t{dt: 0.001}\r\ngains: {k_z: 1}\n"), "");  // tab, CR, LF are fine
  // ... and so is UTF-8 (a comment in another script); malformed UTF-8 is refused.
  EXPECT_EQ(error_of("# vitesse \xc3\xa9" "lev\xc3\xa9" "e, \xe2\x86\x92 \xf0\x9f\x9a\x81\nsim: {dt: 0.001}\n"), "");
  EXPECT_NE(error_of("# leavgu\x91" "arget\n").find("line 1, column 9: byte 0x91 (not UTF-8)"), std::string::npos)
      << error_of("# leavgu\x91" "arget\n");
  EXPECT_NE(error_of("# \xc0\xaf\n").find("byte 0xc0 (not UTF-8)"), std::string::npos);          // overlong '/'
  EXPECT_NE(error_of("# \xed\xa0\x80\n").find("byte 0xed (not UTF-8)"), std::string::npos);      // a surrogate
  EXPECT_NE(error_of("x: 1 # \xe2\x86").find("byte 0xe2 (not UTF-8)"), std::string::npos);       // truncated
}

// Bug (fuzzer): a lone ',' made yaml-cpp's LoadAll collect empty documents until memory ran out.
TEST(Scenario, ALoneCommaIsRefusedNotAnEndlessParse) {
  const std::string why = error_of(",");
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("test.yaml:"), std::string::npos) << why;
  EXPECT_EQ(error_of(""), "");  // an empty file is the paper's setup
}

}  // namespace
}  // namespace sightline
