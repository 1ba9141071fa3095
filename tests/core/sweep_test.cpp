// Sweep specs: axes over the scenario's own keys, the grid's order, random runs, the errors that
// name an axis and a value, and the rows' figures against the comparison's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "core/run/simulation.hpp"
#include "core/batch/sweep.hpp"

namespace sightline {
namespace {

std::vector<SweepRun> runs_of(const std::string& yaml) { return build_sweep_runs(parse_sweep_spec(yaml, "spec.yaml")); }

std::string error_of(const std::string& yaml) {
  try {
    runs_of(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::vector<std::string> fields(const std::string& row) {
  std::vector<std::string> out;
  std::stringstream in(row);
  for (std::string f; std::getline(in, f, ',');) out.push_back(f);
  if (!row.empty() && row.back() == ',') out.push_back("");
  return out;
}

TEST(Sweep, TheGridRunsEveryPointWithTheFirstAxisSlowest) {
  const auto runs = runs_of(
      "base: vertical-kick\nduration: 2\naxes:\n  law: [vnhc, vnhc-attract, lee-se3]\n  gains.k_z: [0, 2.5]\n");
  ASSERT_EQ(runs.size(), 6u);
  const char* laws[] = {"vnhc", "vnhc", "vnhc-attract", "vnhc-attract", "lee-se3", "lee-se3"};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].values[0], laws[i]) << i;
    EXPECT_EQ(runs[i].values[1], i % 2 ? "2.5" : "0") << i;
    EXPECT_EQ(law_name(runs[i].scenario.sim.law), laws[i]);
    EXPECT_EQ(runs[i].scenario.gains.k_z, i % 2 ? 2.5 : 0.0);
    EXPECT_EQ(runs[i].scenario.sim.duration, 2.0);
    // The base's own keys stay: the kick's 0.2 m/s.
    EXPECT_EQ(std::get<OrbitPlacement>(runs[i].scenario.initial).vertical_speed, 0.2);
  }
  // A law axis loads each law's defaults for the gains no axis sets, as a scenario file does.
  EXPECT_EQ(runs[4].scenario.gains.k_position, gains_for_law(LawKind::LeeSe3, {}, 0).k_position);
  EXPECT_GT(runs[4].scenario.gains.k_position, 0);
}

TEST(Sweep, LinearAndLogAxesSpanTheirRangeAndReadBackExactly) {
  const auto spec = parse_sweep_spec(
      "base: orbit\naxes:\n  initial.orbit.vertical_speed: {linear: [0.05, 0.5, 10]}\n"
      "  gains.lambda_yaw: {log: [0.1, 10, 5]}\n",
      "spec.yaml");
  ASSERT_EQ(spec.axes.size(), 2u);
  const auto& lin = spec.axes[0].values;
  ASSERT_EQ(lin.size(), 10u);
  EXPECT_EQ(lin.front(), "0.05");
  EXPECT_EQ(lin.back(), "0.5");
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(std::strtod(lin[i].c_str(), nullptr), 0.05 + 0.05 * i, 1e-15) << i;
  const auto& lg = spec.axes[1].values;
  ASSERT_EQ(lg.size(), 5u);
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(std::strtod(lg[i].c_str(), nullptr), std::pow(10.0, -1.0 + 0.5 * i), 1e-14) << i;
  EXPECT_EQ(sweep_run_count(spec), 50u);
  // What the CSV says is the double flown.
  const auto runs = build_sweep_runs(spec);
  for (const SweepRun& r : runs) {
    EXPECT_EQ(std::strtod(r.values[0].c_str(), nullptr), std::get<OrbitPlacement>(r.scenario.initial).vertical_speed);
    EXPECT_EQ(std::strtod(r.values[1].c_str(), nullptr), r.scenario.gains.lambda_yaw);
  }
}

TEST(Sweep, AVectorComponentIsAnAxisAndKeepsTheOtherTwo) {
  const auto runs = runs_of("base: orbit\naxes:\n  disturbance.wind[0]: [0.3]\n  vehicle.inertia[2]: [5]\n");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].scenario.disturbance.wind, Vec3(0.3, 0, 0));
  EXPECT_EQ(runs[0].scenario.vehicle.inertia, Vec3(2, 2, 5));
}

// The fast path (no YAML per run) builds exactly the scenario the YAML path builds, on every key
// it takes, over bases of each kind: the built-in orbit, a file with an explicit state and a
// Crazyflie with its rotors. Random draws over wide ranges make some runs invalid: there the
// fast path declines and the YAML path's error is the one reported.
TEST(Sweep, TheFastPathBuildsTheScenarioTheYamlPathBuilds) {
  const std::string explicit_base = ::testing::TempDir() + "sweep_explicit_base.yaml";
  {
    std::ofstream f(explicit_base);
    f << "initial: {position: [0.9, 0.1, 0.58], velocity: [0.1, 0.2, 0], omega: [0, 0, 0.3]}\n"
         "sim: {law: vnhc-attract}\ngains: {k_z: 2}\n";
  }
  const std::string crazyflie_base = ::testing::TempDir() + "sweep_crazyflie_base.yaml";
  {
    std::ofstream f(crazyflie_base);
    f << "vehicle: {preset: crazyflie}\nsim: {law: vnhc-station}\n";
  }
  const std::string common =
      "runs: {random: 400, seed: 11}\nduration: 2\naxes:\n"
      "  vehicle.mass: {log: [0.5, 2]}\n  vehicle.inertia[1]: {linear: [1, 3]}\n"
      "  task.altitude: {linear: [0.3, 0.9]}\n  task.target[0]: [0, 0.1]\n"
      "  gains.k_z: {linear: [0, 8]}\n  gains.lambda_yaw: [1, 2.5, 4]\n"
      "  disturbance.wind[0]: {linear: [-0.5, 0.5]}\n  disturbance.gust_period: [2, 4]\n"
      "  estimate.position_noise: [0, 0.001]\n  estimate.delay: [0, 0.002]\n"
      "  law_model.mass: [0, 1.1]\n  sim.dt: [0.001, 0.002]\n  regularity.min_abs_s3: [0.05, 0.1]\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"base: orbit\n",
       "  law: [vnhc, vnhc-level, vnhc-attract, lee-se3, vnhc-station]\n"
       "  initial.orbit.radius: {linear: [0.5, 1.5]}\n  initial.orbit.vertical_speed: {linear: [-0.3, 0.3]}\n"
       "  initial.orbit.yaw_offset_deg: [0, 5]\n  gains.k_roll: {linear: [0, 3000]}\n"},
      {"base: " + explicit_base + "\n",
       "  initial.position[0]: {linear: [0.5, 1.2]}\n  initial.velocity[2]: [0, 0.1]\n  initial.omega[2]: [0, 0.3]\n"},
      {"base: " + crazyflie_base + "\n",
       "  actuators.time_constant: [0, 0.02, 0.072]\n  actuators.speed_max: {linear: [1500, 3000]}\n"
       "  law_model.inertia[0]: [0, 1.5e-5]\n"},
  };
  int fast = 0, declined_invalid = 0;
  for (const auto& [base, extra] : cases) {
    const SweepSpec spec = parse_sweep_spec(base + common + extra, "spec.yaml");
    const SweepBuilder builder(spec);
    for (std::uint64_t i = 0; i < sweep_run_count(spec); ++i) {
      const std::vector<std::string> values = sweep_run_values(spec, i);
      std::optional<Scenario> reference;
      try {
        reference = builder.yaml_scenario(i, values);
      } catch (const ConfigError&) {
      }
      const std::optional<Scenario> quick = builder.fast_scenario(values);
      if (!reference) {  // invalid: the fast path must not accept it
        EXPECT_FALSE(quick) << base << " run " << i;
        ++declined_invalid;
        continue;
      }
      ASSERT_TRUE(quick) << base << " run " << i << ": the fast path declined a valid run";
      EXPECT_TRUE(*quick == *reference) << base << " run " << i;
      ++fast;
    }
  }
  EXPECT_GT(fast, 400);             // many runs are valid and fast ...
  EXPECT_GT(declined_invalid, 10);  // ... and the wide ranges make some invalid
}

// Keys the fast path does not take (a preset, a seed, the quaternion) still fly, through YAML.
TEST(Sweep, KeysWithoutAFastPathTakeTheYamlPath) {
  const SweepSpec spec = parse_sweep_spec(
      "base: orbit\naxes:\n  vehicle.preset: [paper, crazyflie]\n  estimate.seed: [1, 2]\n", "spec.yaml");
  const SweepBuilder builder(spec);
  const std::vector<std::string> values = sweep_run_values(spec, 3);
  EXPECT_FALSE(builder.fast_scenario(values));
  const Scenario s = builder.scenario(3, values);
  EXPECT_EQ(s.vehicle_preset, "crazyflie");
  EXPECT_EQ(s.estimate.seed, 2u);
  EXPECT_EQ(s.vehicle.mass, 0.03);
}

// Random runs draw from a range itself, so [a, b] needs no point count there; a grid still does.
TEST(Sweep, ARandomAxisRangeNeedsNoPointCount) {
  const SweepSpec spec = parse_sweep_spec(
      "base: orbit\nruns: {random: 50, seed: 3}\naxes:\n  gains.k_z: {linear: [1, 2]}\n"
      "  gains.lambda_z: {log: [0.1, 10]}\n",
      "spec.yaml");
  for (std::uint64_t i = 0; i < 50; ++i) {
    const std::vector<std::string> v = sweep_run_values(spec, i);
    const double kz = std::strtod(v[0].c_str(), nullptr), lz = std::strtod(v[1].c_str(), nullptr);
    EXPECT_GE(kz, 1);
    EXPECT_LE(kz, 2);
    EXPECT_GE(lz, 0.1);
    EXPECT_LE(lz, 10);
  }
  EXPECT_NE(error_of("base: orbit\naxes:\n  gains.k_z: {linear: [1, 2]}\n").find("gains.k_z.linear: expected [a, b, n]"),
            std::string::npos);
  EXPECT_NE(error_of("base: orbit\nruns: {random: 5}\naxes:\n  gains.k_z: {log: [0, 2]}\n")
                .find("gains.k_z.log: a log range needs a > 0 and b > 0, got [0, 2]"),
            std::string::npos);
}

TEST(Sweep, RandomRunsAreReproducibleAndStayInTheirRanges) {
  const std::string spec =
      "base: orbit\nruns: {random: 300, seed: 7}\naxes:\n  law: [vnhc-level, vnhc-attract]\n"
      "  gains.k_z: {linear: [1, 3, 2]}\n  gains.lambda_z: {log: [0.1, 10, 2]}\n";
  const auto a = runs_of(spec), b = runs_of(spec);
  ASSERT_EQ(a.size(), 300u);
  std::set<std::string> laws;
  double lo_kz = 1e9, hi_kz = 0, lo_lz = 1e9, hi_lz = 0;
  int below_one = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].values, b[i].values) << i;
    laws.insert(a[i].values[0]);
    const double kz = a[i].scenario.gains.k_z, lz = a[i].scenario.gains.lambda_z;
    lo_kz = std::min(lo_kz, kz), hi_kz = std::max(hi_kz, kz);
    lo_lz = std::min(lo_lz, lz), hi_lz = std::max(hi_lz, lz);
    below_one += lz < 1.0;
  }
  EXPECT_EQ(laws.size(), 2u);
  EXPECT_GE(lo_kz, 1.0);
  EXPECT_LE(hi_kz, 3.0);
  EXPECT_GT(hi_kz - lo_kz, 1.9) << "uniform over [1, 3]";
  EXPECT_GE(lo_lz, 0.1);
  EXPECT_LE(hi_lz, 10.0);
  EXPECT_NEAR(below_one, 150, 45) << "log-uniform: half below the geometric middle";
  const auto seed7 = runs_of("base: orbit\nruns: {random: 3, seed: 7}\naxes:\n  gains.k_z: {linear: [1, 3, 2]}\n");
  const auto seed8 = runs_of("base: orbit\nruns: {random: 3, seed: 8}\naxes:\n  gains.k_z: {linear: [1, 3, 2]}\n");
  EXPECT_NE(seed7[0].values[0], seed8[0].values[0]) << "another seed, other runs";
}

TEST(Sweep, BadSpecsNameTheAxisAndTheValue) {
  EXPECT_NE(error_of("base: orbit\naxes:\n  gains.k_zz: [1]\n").find("k_zz"), std::string::npos);
  EXPECT_NE(error_of("base: orbit\naxes:\n  gains.k_z: []\n").find("axes.gains.k_z: an empty list"), std::string::npos);
  EXPECT_NE(error_of("base: orbit\naxes:\n  gains.k_z: {linear: [0, 1, 0]}\n").find("number of points"),
            std::string::npos);
  EXPECT_NE(error_of("base: orbit\naxes:\n  gains.k_z: {log: [0, 1, 3]}\n").find("a > 0"), std::string::npos);
  EXPECT_NE(error_of("base: orbit\nwhat: 1\naxes:\n  gains.k_z: [1]\n").find("unknown key 'what'"), std::string::npos);
  EXPECT_NE(error_of("base: nowhere.yaml\naxes:\n  gains.k_z: [1]\n").find("base"), std::string::npos);
  EXPECT_NE(error_of("base: orbit\naxes: {}\n").find("at least one axis"), std::string::npos);
  EXPECT_NE(error_of("base: orbit\naxes:\n  law: [vnhc, pid]\n").find("unknown law 'pid'"), std::string::npos);
  EXPECT_NE(error_of("base: orbit\naxes:\n  disturbance.wind[3]: [1]\n").find("[0], [1] or [2]"), std::string::npos);
  // A gain that only one grid point makes too stiff: found before anything flies.
  const std::string stiff = error_of("base: orbit\naxes:\n  gains.k_z: [1, 600]\n");
  EXPECT_NE(stiff.find("run 1 (gains.k_z = 600)"), std::string::npos) << stiff;
  EXPECT_NE(stiff.find("too stiff"), std::string::npos) << stiff;
}

TEST(Sweep, TheBuiltinsYamlIsTheBuiltinScenario) {
  for (std::string_view name : kBuiltinScenarios) {
    const Scenario a = builtin_scenario(std::string(name));
    const Scenario b = parse_scenario_yaml(builtin_scenario_yaml(std::string(name)), std::string(name));
    const State xa = initial_state(a), xb = initial_state(b);
    EXPECT_EQ(xa.p, xb.p) << name;
    EXPECT_EQ(xa.v, xb.v) << name;
    EXPECT_EQ(xa.q.coeffs(), xb.q.coeffs()) << name;
    EXPECT_EQ(xa.omega, xb.omega) << name;
    EXPECT_EQ(b.name, name);
  }
}

TEST(Sweep, ARowHoldsTheComparisonsFiguresAndNoNaN) {
  const auto runs = runs_of("base: vertical-kick\nduration: 5\naxes:\n  law: [vnhc, vnhc-attract]\n");
  ASSERT_EQ(runs.size(), 2u);
  const char* header = "law,regular,exit_time,exit_monitor,max_e_pt,rms_e_pt,max_e_z,rms_e_z,t_settle,min_abs_s3,"
                       "radius_min,radius_max,peak_f,peak_tau,saturated_time";
  EXPECT_EQ(sweep_csv_header(parse_sweep_spec("base: orbit\naxes:\n  law: [vnhc]\n", "s")), header);
  // vnhc leaves the regular set 2.071 s after the kick (the paper's law; flight_laws_test).
  const RunSummary left = summarize_scenario(runs[0].scenario, {});
  const auto f = fields(sweep_csv_row(runs[0].values, left));
  ASSERT_EQ(f.size(), 15u);
  EXPECT_EQ(f[1], "0");
  EXPECT_NEAR(std::strtod(f[2].c_str(), nullptr), 2.071, 1e-9);
  EXPECT_EQ(f[3], "s3");
  EXPECT_EQ(f[8], "") << "never settled: an empty field";
  // vnhc-attract recovers: the figures are summarize_run's, to the last bit.
  const RunSummary held = summarize_scenario(runs[1].scenario, {});
  const RunSummary same = summarize_run(runs[1].scenario, LawKind::VnhcAttract);
  const auto g = fields(sweep_csv_row(runs[1].values, held));
  ASSERT_EQ(g.size(), 15u);
  EXPECT_EQ(g[1], "1");
  EXPECT_EQ(g[2], "");
  EXPECT_EQ(g[3], "");
  EXPECT_EQ(std::strtod(g[4].c_str(), nullptr), same.max_e_pt);
  EXPECT_EQ(std::strtod(g[7].c_str(), nullptr), same.rms_e_z);
  EXPECT_EQ(std::strtod(g[8].c_str(), nullptr), same.settle_time);
  EXPECT_NEAR(same.settle_time, 3.35, 0.01) << "docs/cli.md's comparison: vnhc-attract to 1e-6 in 3.35 s";
  for (const auto& row : {f, g})
    for (const std::string& x : row) {
      EXPECT_EQ(x.find("nan"), std::string::npos);
      EXPECT_EQ(x.find("inf"), std::string::npos);
    }
  // The threshold is the spec's: at 1e-3 vnhc-attract settles sooner.
  const RunSummary loose = summarize_scenario(runs[1].scenario, {.settle_threshold = 1e-3});
  EXPECT_LT(loose.settle_time, held.settle_time - 0.5);
}

TEST(Sweep, ARunRebuiltFromItsRowIsTheRunFlown) {
  // What the GUI does with a clicked cell: the row's axis values back into the base.
  const std::string dir = std::string(SIGHTLINE_SOURCE_DIR) + "/scenarios";
  const SweepSpec spec = parse_sweep_spec(
      "base: wind.yaml\nduration: 4\naxes:\n  law: [vnhc-attract, lee-se3]\n  disturbance.wind[1]: [0.1, 0.2]\n",
      dir + "/spec.yaml");  // a file base, relative to the spec's folder
  const auto runs = build_sweep_runs(spec);
  ASSERT_EQ(runs.size(), 4u);
  for (const SweepRun& r : runs) {
    const Scenario s = sweep_scenario(spec, r.values);
    EXPECT_EQ(s.sim.law, r.scenario.sim.law);
    EXPECT_EQ(s.disturbance.wind, r.scenario.disturbance.wind);
    EXPECT_EQ(s.disturbance.wind.x(), 0.3) << "the base file's own wind";
    EXPECT_EQ(s.gains.k_position, r.scenario.gains.k_position);
    EXPECT_EQ(s.sim.duration, 4.0);
  }
  const std::string copy = resolved_spec_yaml("base: wind.yaml\naxes: {law: [vnhc]}\n", spec);
  EXPECT_NE(copy.find("base: " + dir + "/wind.yaml"), std::string::npos) << copy;
  EXPECT_THROW(sweep_scenario(spec, {"vnhc"}), ConfigError);
}

}  // namespace
}  // namespace sightline
