// Sweep specs: axes over the scenario's own keys, the grid's order, random runs, the errors that
// name an axis and a value, and the rows' figures against the comparison's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

#include "core/simulation.hpp"
#include "core/sweep.hpp"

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
  EXPECT_NEAR(same.settle_time, 3.35, 0.01) << "the README's comparison: vnhc-attract to 1e-6 in 3.35 s";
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
