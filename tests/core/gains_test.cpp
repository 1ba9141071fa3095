// The gain table (core/laws/gains.hpp): per-law defaults, the YAML and the stiff limit of each gain,
// and the law switch that a gain too stiff for the new law refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/run/session.hpp"
#include "tests/core/scenario_error.hpp"

namespace sightline {
namespace {

TEST(GainTable, KeysFieldsAndFlagsAreDistinct) {
  std::set<std::string_view> keys;
  std::set<std::string> flags;
  Gains g;
  for (int i = 0; i < kGainCount; ++i) {
    keys.insert(kGainSpecs[i].key);
    flags.insert(cli_flag(kGainSpecs[i]));
    g.*kGainSpecs[i].field = 100.0 + i;  // each row writes its own field
  }
  EXPECT_EQ(keys.size(), std::size(kGainSpecs));
  EXPECT_EQ(flags.size(), std::size(kGainSpecs));
  for (int i = 0; i < kGainCount; ++i) EXPECT_EQ(g.*kGainSpecs[i].field, 100.0 + i) << kGainSpecs[i].key;
  // ... and the rows cover every field of the struct, in its order.
  const double fields[] = {g.k_z, g.k_yaw, g.k_pitch, g.k_roll, g.lambda_z, g.lambda_yaw,
                           g.lambda_pitch, g.lambda_roll, g.k_position, g.k_velocity, g.k_attitude, g.k_rate,
                           g.observer_bandwidth, g.radius_bandwidth, g.momentum_rate};
  static_assert(sizeof(Gains) == sizeof(fields));
  for (int i = 0; i < kGainCount; ++i) EXPECT_EQ(fields[i], 100.0 + i) << i;
  EXPECT_EQ(cli_flag(*find_gain("lambda_pitch")), "--lambda-pitch");
  EXPECT_EQ(find_gain("k_nope"), nullptr);
  for (LawKind law : kAllLaws) {
    int used = 0;
    for (const GainSpec& s : kGainSpecs) used += law_uses(law, s);
    EXPECT_EQ(used, law == LawKind::Vnhc || law == LawKind::VnhcGeneric ? 3
                    : law == LawKind::VnhcAttract                     ? 8
                    : law == LawKind::LeeSe3                          ? 4
                    : law == LawKind::VnhcStation                     ? 11
                                                                      : 5)
        << law_name(law);
  }
}

TEST(LawTable, EachRowNamesKnownGainsInTableOrderAndItsOwnKind) {
  for (const LawSpec& row : law_specs()) {
    EXPECT_EQ(&law_spec(row.kind), &row);
    EXPECT_EQ(parse_law(row.name), row.kind) << row.name;
    // Every key of the row is a gain, and the row lists them in kGainSpecs' order.
    std::string listed, used;
    for (std::size_t at = 0; at < row.gains.size();) {
      const std::size_t end = std::min(row.gains.find(' ', at), row.gains.size());
      const std::string key(row.gains.substr(at, end - at));
      EXPECT_NE(find_gain(key), nullptr) << row.name << ": " << key;
      if (!listed.empty()) listed += ' ';
      listed += key;
      at = end + 1;
    }
    for (const GainSpec& g : kGainSpecs)
      if (law_uses(row.kind, g)) {
        if (!used.empty()) used += ' ';
        used += g.key;
      }
    EXPECT_EQ(listed, used) << row.name;
    EXPECT_FALSE(row.summary.empty());
    EXPECT_EQ(row.state_size > 0, law_has_state(row.kind));
    // A law with a state has all its state functions; a stateless law none.
    const bool stateful = row.state_size > 0;
    EXPECT_EQ(row.initial_state != nullptr, stateful) << row.name;
    EXPECT_EQ(row.state_rate != nullptr, stateful) << row.name;
    EXPECT_EQ(row.describe_state != nullptr, stateful) << row.name;
  }
  EXPECT_EQ(law_spec(LawKind::VnhcStation).state_size, 16);
  for (LawKind law : kAllLaws) {
    if (law != LawKind::VnhcStation) {
      EXPECT_EQ(law_spec(law).state_size, 0) << law_name(law);
    }
  }
}

TEST(GainTable, EachLawHasItsDefaults) {
  EXPECT_EQ(default_gains(LawKind::Vnhc).k_z, 0.0);  // the paper's k = 0 stays the CLI default
  EXPECT_EQ(default_gains(LawKind::Vnhc), Gains{});
  const Gains level = default_gains(LawKind::VnhcLevel);
  EXPECT_EQ(level.k_pitch, 5.0);
  EXPECT_EQ(level.lambda_roll, 5.0);
  EXPECT_EQ(level, default_gains(LawKind::VnhcLevelGeneric));
  const Gains attract = default_gains(LawKind::VnhcAttract);
  EXPECT_EQ(attract.lambda_yaw, 4.0);
  EXPECT_EQ(attract.k_roll, 4.0);
  const Gains station = default_gains(LawKind::VnhcStation);  // DESIGN.md Sec. 2b
  EXPECT_EQ(station.k_z * station.lambda_z, 16.0);
  EXPECT_EQ(station.k_z + station.lambda_z, 8.0);
  EXPECT_EQ(station.k_pitch * station.lambda_pitch, 100.0);
  EXPECT_EQ(station.k_roll + station.lambda_roll, 20.0);
  EXPECT_EQ(station.observer_bandwidth, 40.0);
  EXPECT_EQ(station.radius_bandwidth, 1.5);
  EXPECT_EQ(station.momentum_rate, 3.0);
  for (LawKind law : kAllLaws) EXPECT_FALSE(gains_problem(default_gains(law), 1e-3, law)) << law_name(law);
}

TEST(GainTable, AFileGivesSomeGainsAndTheLawTheRest) {
  const Scenario a = parse_scenario_yaml("sim: {law: vnhc-attract}\n", "a.yaml");
  EXPECT_EQ(a.gains, default_gains(LawKind::VnhcAttract));
  const Scenario b = parse_scenario_yaml("sim: {law: vnhc-attract}\ngains: {k_z: 2, lambda_roll: 1.5}\n", "b.yaml");
  Gains expected = default_gains(LawKind::VnhcAttract);
  expected.k_z = 2.0;
  expected.lambda_roll = 1.5;
  EXPECT_EQ(b.gains, expected);
  // Switching the law keeps what the file gave and takes the new law's defaults for the rest.
  Scenario c = b;
  choose_law(c, LawKind::VnhcLevel);
  EXPECT_EQ(c.gains.k_z, 2.0);
  EXPECT_EQ(c.gains.lambda_roll, 1.5);
  EXPECT_EQ(c.gains.k_yaw, 5.0);
  const Scenario lee = parse_scenario_yaml("sim: {law: lee-se3}\ngains: {k_position: 9, k_rate: 20}\n", "l.yaml");
  EXPECT_EQ(lee.gains.k_position, 9.0);
  EXPECT_EQ(lee.gains.k_rate, 20.0);
  EXPECT_EQ(lee.gains.k_attitude, 64.0);
}

TEST(GainTable, BadGainsInAFileNameTheKey) {
  EXPECT_NE(error_of("gains: {k_rol: 1}\n").find("gains.k_rol: unknown key (allowed here: k_z, k_yaw, k_pitch, k_roll, lambda_z"),
            std::string::npos);
  EXPECT_NE(error_of("gains: {lambda_yaw: -1}\n").find("gains.lambda_yaw must be >= 0"), std::string::npos);
  EXPECT_NE(error_of("gains: {k_attitude: .nan}\n").find("gains.k_attitude"), std::string::npos);
  EXPECT_NE(error_of("sim: {law: lee-sd3}\n").find("unknown law 'lee-sd3'"), std::string::npos);
}

// A rate k obeys k step <= 0.5; a stiffness (k_position, k_attitude, 1/s^2) sqrt(k) step <= 0.5.
TEST(GainTable, TheStiffLimitFollowsTheUnit) {
  const double step = 1e-3;
  Gains g = default_gains(LawKind::LeeSe3);
  g.k_position = 250000.0;  // sqrt = 500, 500 * 1e-3 = 0.5
  EXPECT_FALSE(gains_problem(g, step, LawKind::LeeSe3));
  g.k_position = 250000.0 * (1 + 1e-9);
  const std::string why = gains_problem(g, step, LawKind::LeeSe3).value_or("");
  EXPECT_NE(why.find("gains.k_position"), std::string::npos) << why;
  EXPECT_NE(why.find("sqrt(k)*step"), std::string::npos) << why;
  g = default_gains(LawKind::LeeSe3);
  g.k_velocity = 500.0 * (1 + 1e-9);
  EXPECT_NE(gains_problem(g, step, LawKind::LeeSe3).value_or("").find("gains.k_velocity"), std::string::npos);
  EXPECT_DOUBLE_EQ(max_gain(*find_gain("k_attitude"), 0.004), 125.0 * 125.0);
  EXPECT_DOUBLE_EQ(max_gain(*find_gain("k_roll"), 0.004), 125.0);
}

// A gain the law does not use may hold a value too stiff for dt (each law keeps its defaults at
// any dt); it is checked when a law that uses it is chosen.
TEST(GainTable, OnlyTheGainsInUseMustSuitTheStep) {
  Scenario s = builtin_scenario("orbit");
  s.sim.dt = 0.05;  // k_rate 16 * 0.05 = 0.8 > 0.5, unused by vnhc
  EXPECT_NO_THROW(validate(s));
  s.sim.law = LawKind::LeeSe3;
  try {
    validate(s);
    ADD_FAILURE() << "lee-se3 with k_rate 16 at dt 0.05 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gains.k_rate"), std::string::npos) << e.what();
  }
  // In a running session the switch is refused, and the law stays.
  s.sim.law = LawKind::Vnhc;
  Session session(s, SessionOptions{.realtime = false});
  EXPECT_FALSE(session.submit({1, SetLaw{LawKind::LeeSe3}}).has_value());  // queued
  session.drain(0);
  const auto acks = session.take_acks();
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_FALSE(acks[0].accepted);
  EXPECT_NE(acks[0].reason.find("gains.k_rate"), std::string::npos) << acks[0].reason;
  EXPECT_EQ(session.simulation().scenario().sim.law, LawKind::Vnhc);
  // A law whose gains suit the step is applied.
  EXPECT_FALSE(session.submit({2, SetLaw{LawKind::VnhcLevel}}).has_value());
  session.drain(0);
  const auto ok = session.take_acks();
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_TRUE(ok[0].accepted) << ok[0].reason;
  EXPECT_EQ(session.sample().law, LawKind::VnhcLevel);
}

TEST(GainTable, DisturbanceBlockIsRead) {
  const Scenario s = parse_scenario_yaml(
      "disturbance: {wind: [0.3, 0, 0], gust_amplitude: [0, 0.2, 0], gust_period: 4}\n", "w.yaml");
  EXPECT_EQ(s.disturbance.wind, Vec3(0.3, 0, 0));
  EXPECT_EQ(s.disturbance.gust_amplitude, Vec3(0, 0.2, 0));
  EXPECT_EQ(s.disturbance.gust_period, 4.0);
  EXPECT_EQ(parse_scenario_yaml("disturbance: {wind: [1, 0, 0]}\n", "d.yaml").disturbance.gust_period, 2.0);  // DESIGN default
  EXPECT_NE(error_of("disturbance: {wind_force: [1, 0, 0]}\n").find("disturbance.wind_force: unknown key"), std::string::npos);
  EXPECT_NE(error_of("disturbance: {gust_period: 0}\n").find("disturbance.gust_period must be a positive"), std::string::npos);
  EXPECT_NE(error_of("disturbance: {wind: [1, .inf, 0]}\n").find("disturbance.wind"), std::string::npos);
}

// Bug (docs/dds.md's session): `sightline-cmd reset vertical-kick` flew the built-in's own
// defaults, the paper's law at k = 0, so the sim left the regular set 2 s later. A built-in
// reset by name keeps the law and gains in force, as the GUI's scenario picker does; a
// ResetScenario built in-process flies exactly the scenario it carries.
TEST(GainTable, ABuiltinResetByNameKeepsTheLawAndGainsInForce) {
  Scenario s = builtin_scenario("orbit");
  choose_law(s, LawKind::VnhcAttract);
  s.gains.k_z = 3.5;
  Session session(s, SessionOptions{.realtime = false});
  ASSERT_FALSE(session.submit({1, ResetNamed{"vertical-kick"}}).has_value());
  session.drain(0);
  auto acks = session.take_acks();
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_TRUE(acks[0].accepted) << acks[0].reason;
  EXPECT_EQ(session.sample().law, LawKind::VnhcAttract);
  EXPECT_EQ(session.sample().gains.k_z, 3.5);
  EXPECT_GT(std::abs(session.sample().x.v.z()), 0.1) << "the kick's initial state";

  ASSERT_FALSE(session.submit({2, ResetScenario{builtin_scenario("vertical-kick")}}).has_value());
  session.drain(0);
  acks = session.take_acks();
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(session.sample().law, LawKind::Vnhc);
  EXPECT_EQ(session.sample().gains.k_z, builtin_scenario("vertical-kick").gains.k_z);
}

}  // namespace
}  // namespace sightline
