// Core budgets of DESIGN.md Sec. 4: one RK4 step per law, one generic solve, batch
// real-time factor, and the cost of a CSV row.
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include <benchmark/benchmark.h>

#include "core/run/csv.hpp"
#include "core/batch/fleet.hpp"
#include "core/laws/lee_se3.hpp"
#include "core/run/session.hpp"
#include "core/run/simulation.hpp"
#include "core/batch/sweep.hpp"
#include "core/laws/vc_solver.hpp"

namespace sightline {
namespace {

// The fleet (core/batch/fleet.hpp) on 2 threads: N vehicles of the vertical kick, each with its own
// kick and k_z, every law; N x steps = 2^20 vehicle-steps per iteration at most. Reported as
// vehicle_steps: steps flown per second of wall time. Budgets (issue 18) at N = 1024: vnhc and vnhc-level >= 5e7,
// vnhc-attract and lee-se3 >= 1e7. The scalar Simulation::step of the same law is
// BM_SimulationStep_Plain below, in the same run.
// What the fleet's vehicles fly on: the paper's ideal vehicle; the Crazyflie's lagging rotors; those
// and a noisy estimate (BM_RealVehicleStep's four noises and gyro bias, each vehicle its own seed).
enum class FleetVehicle { Ideal, Rotors, RotorsNoise };

// N vehicles of the vertical kick, each with its own kick and k_z, for `steps` steps.
std::vector<Scenario> fleet_runs(LawKind law, std::size_t n, std::uint64_t steps, FleetVehicle vehicle) {
  std::vector<Scenario> runs;
  for (std::size_t i = 0; i < n; ++i) {
    Scenario s = builtin_scenario("vertical-kick");
    choose_law(s, law);
    if (vehicle != FleetVehicle::Ideal) apply_vehicle_preset(s, "crazyflie");
    if (vehicle == FleetVehicle::RotorsNoise)
      s.estimate = {.seed = i + 1, .position_noise = 1e-4, .velocity_noise = 1e-4, .attitude_noise = 1e-4,
                    .rate_noise = 1e-4, .gyro_bias = Vec3(1e-4, 0, 0)};
    s.initial = OrbitPlacement{.vertical_speed = 0.05 + 0.5 * double(i % 97) / 97.0};
    if (law == LawKind::Vnhc || law == LawKind::VnhcGeneric) s.gains.k_z = 1.0 + 5.0 * double(i % 13) / 13.0;
    s.sim.duration = double(steps) * s.sim.dt;
    validate(s);
    runs.push_back(s);
  }
  return runs;
}

void fly_fleet_counting(benchmark::State& st, const std::vector<Scenario>& runs) {
  FleetOptions o;
  o.threads = 2;
  double flown = 0;  // steps actually flown: a vehicle that leaves the regular set stops
  for (auto _ : st) {
    const std::vector<FleetResult> r = fly_fleet(runs, o);
    for (const FleetResult& x : r) flown += double(x.steps);
  }
  st.counters["vehicle_steps"] = benchmark::Counter(flown, benchmark::Counter::kIsRate);
  st.SetLabel(std::string(law_name(runs[0].sim.law)) + (fleet_scalar_reason(runs[0]).empty() ? " tiled" : " scalar"));
}

void BM_Fleet(benchmark::State& st) {
  const std::size_t n = std::size_t(st.range(1));
  fly_fleet_counting(st, fleet_runs(kAllLaws[std::size_t(st.range(0))], n, (std::uint64_t(1) << 20) / n,
                                    FleetVehicle::Ideal));
}
BENCHMARK(BM_Fleet)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 6, 1), {64, 1024, 16384}})
    ->ArgNames({"law", "n"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same at N = 1024 on the Crazyflie's rotors with motor lag (four speeds more per vehicle,
// the allocation at every stage), then with the noisy estimate too (noise = 1: a draw per
// vehicle-step): against BM_Fleet/n:1024, the cost of a real vehicle in a tile.
void BM_FleetCrazyflie(benchmark::State& st) {
  fly_fleet_counting(st, fleet_runs(kAllLaws[std::size_t(st.range(0))], 1024, 1024,
                                    st.range(1) ? FleetVehicle::RotorsNoise : FleetVehicle::Rotors));
}
BENCHMARK(BM_FleetCrazyflie)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 6, 1), {0, 1}})
    ->ArgNames({"law", "noise"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Simulation::step of each law on the vertical kick, one thread: the fleet's scalar reference.
void BM_SimulationStep_Plain(benchmark::State& st) {
  const LawKind law = kAllLaws[std::size_t(st.range(0))];
  Scenario s = builtin_scenario("vertical-kick");
  choose_law(s, law);
  if (law == LawKind::Vnhc || law == LawKind::VnhcGeneric) s.gains.k_z = 5.0;
  s.sim.duration = 1e6;
  Simulation sim(s);
  std::int64_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(sim.step());
    if (++k == 1000) {
      st.PauseTiming();
      sim.reset(s);
      k = 0;
      st.ResumeTiming();
    }
  }
  st.SetLabel(std::string(law_name(law)));
}
BENCHMARK(BM_SimulationStep_Plain)->DenseRange(0, 6, 1)->ArgName("law");

// One RK4 step of the closed loop (the law at all four stages) on the vertical kick, each law
// with its defaults (vnhc with k_z = 5, as in the paper's Figs. 3-7). Budgets (issue 8): each
// VNHC law <= 2 us, lee-se3 <= 1 us.
void step_with(benchmark::State& st, LawKind law) {
  Scenario s = builtin_scenario("vertical-kick");
  choose_law(s, law);
  if (law == LawKind::Vnhc || law == LawKind::VnhcGeneric) s.gains.k_z = 5.0;
  const LawContext c{s.vehicle, s.task, s.gains, orbit_reference_through(initial_state(s), s.task)};
  const State x0 = initial_state(s);
  State x = x0;
  std::int64_t n = 0;
  double t = 0;
  const auto calm = [](double) { return Vec3::Zero().eval(); };
  for (auto _ : st) {
    rk4_step(x, t, 1e-3, s.vehicle,
             [&](const KinematicState<double>& k, double tk) { return compute_inputs(law, k, c, tk); }, calm);
    benchmark::DoNotOptimize(x);
    t += 1e-3;
    if (++n == 1000) {  // stay near the orbit, inside the regular set (the paper's law leaves it)
      x = x0;
      n = 0;
      t = 0;
    }
  }
}

void BM_Rk4Step_ClosedForm(benchmark::State& st) { step_with(st, LawKind::Vnhc); }
void BM_Rk4Step_Generic(benchmark::State& st) { step_with(st, LawKind::VnhcGeneric); }
void BM_Rk4Step_LevelClosedForm(benchmark::State& st) { step_with(st, LawKind::VnhcLevel); }
void BM_Rk4Step_LevelGeneric(benchmark::State& st) { step_with(st, LawKind::VnhcLevelGeneric); }
void BM_Rk4Step_Attract(benchmark::State& st) { step_with(st, LawKind::VnhcAttract); }
void BM_Rk4Step_LeeSe3(benchmark::State& st) { step_with(st, LawKind::LeeSe3); }
BENCHMARK(BM_Rk4Step_ClosedForm);
BENCHMARK(BM_Rk4Step_Generic);
BENCHMARK(BM_Rk4Step_LevelClosedForm);
BENCHMARK(BM_Rk4Step_LevelGeneric);
BENCHMARK(BM_Rk4Step_Attract);
BENCHMARK(BM_Rk4Step_LeeSe3);

// One Simulation::step in the README's wind (scenarios/wind.yaml): RK4 with the law, and a
// stateful law's own state, at every stage, plus the sample the step publishes. Budget (issue
// 16): vnhc-station <= 5 us, its roll command's two derivatives through AutoDiff.
void simulation_step_with(benchmark::State& st, LawKind law) {
  Scenario s = builtin_scenario("orbit");
  choose_law(s, law);
  s.disturbance.wind = Vec3(0.3, 0, 0);
  s.disturbance.gust_amplitude = Vec3(0, 0.2, 0);
  s.disturbance.gust_period = 4.0;
  s.sim.duration = 1e6;
  Simulation sim(s);
  std::int64_t n = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(sim.step());
    if (++n == 20000) {  // 20 s: a law that drifts in wind stays inside the regular set
      st.PauseTiming();
      sim.reset(s);
      n = 0;
      st.ResumeTiming();
    }
  }
}
void BM_SimulationStep_Attract(benchmark::State& st) { simulation_step_with(st, LawKind::VnhcAttract); }
void BM_SimulationStep_Station(benchmark::State& st) { simulation_step_with(st, LawKind::VnhcStation); }
BENCHMARK(BM_SimulationStep_Attract);
BENCHMARK(BM_SimulationStep_Station);

// One Simulation::step of each law on the Crazyflie: ideal actuators and the truth (real = 0),
// against its lagging rotors and a noisy state (real = 1). Budget (issue 17): rotors plus noise
// add <= 5 % to any law's step.
void BM_RealVehicleStep(benchmark::State& st) {
  const LawKind law = kAllLaws[st.range(0)];
  Scenario s = builtin_scenario("orbit");
  apply_vehicle_preset(s, "crazyflie");
  choose_law(s, law);
  s.gains.observer_bandwidth = 5;  // what vnhc-station needs under the 72 ms motor lag
  if (st.range(1) == 0)
    s.actuators.model = ActuatorModel::Ideal;
  else
    s.estimate = {.seed = 1, .position_noise = 1e-4, .velocity_noise = 1e-4, .attitude_noise = 1e-4,
                  .rate_noise = 1e-4, .gyro_bias = Vec3(1e-4, 0, 0)};
  s.sim.duration = 1e6;
  Simulation sim(s);
  std::int64_t n = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(sim.step());
    if (++n == 2000) {  // 2 s: vnhc drifts off the orbit on this airframe; each run stays regular
      st.PauseTiming();
      sim.reset(s);
      n = 0;
      st.ResumeTiming();
    }
  }
  st.SetLabel(std::string(law_name(law)) + (st.range(1) ? " rotors+noise" : " ideal"));
}
BENCHMARK(BM_RealVehicleStep)->ArgsProduct({benchmark::CreateDenseRange(0, 6, 1), {0, 1}})->ArgNames({"law", "real"});

void BM_GenericSolve(benchmark::State& st) {
  const Scenario s = builtin_scenario("vertical-kick");
  const KinematicState<double> x = to_kinematic(initial_state(s));
  const PointingAltitudeTask task{s.task};
  const Vec3 k(1, 2, 3);
  for (auto _ : st) benchmark::DoNotOptimize(solve_virtual_constraint(task, x, s.vehicle, k));
}
BENCHMARK(BM_GenericSolve);

void BM_SimulationStep_WithMetrics(benchmark::State& st) {
  Scenario s = builtin_scenario("orbit");
  Simulation sim(s);
  for (auto _ : st) {
    if (sim.steps() == 1000) sim.reset(s);
    benchmark::DoNotOptimize(sim.step());
  }
}
BENCHMARK(BM_SimulationStep_WithMetrics);

// Batch: 10 s of the orbit, no CSV. Reports the real-time factor.
void BM_BatchOrbit10s(benchmark::State& st) {
  const Scenario s = builtin_scenario("orbit");
  double sim_time = 0;
  for (auto _ : st) {
    Simulation sim(s);
    while (sim.steps() < sim.total_steps() && sim.step()) {
    }
    sim_time += sim.time();
  }
  st.counters["real_time_factor"] = benchmark::Counter(sim_time, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BatchOrbit10s)->Unit(benchmark::kMillisecond);

// The same 10 s through the one driver as sightline-sim batch runs it: a Session stepped in
// chunks of 1024, every Sample (status included) through the ring to a lossless reader on the
// same thread.
void BM_SessionBatchOrbit10s(benchmark::State& st) {
  const Scenario s = builtin_scenario("orbit");
  SessionOptions o;
  o.realtime = false;
  o.stop_at_duration = true;
  o.ring_capacity = 4096;
  o.ring_staging = 256;
  double sim_time = 0;
  std::vector<Sample> out;
  out.reserve(2048);
  for (auto _ : st) {
    Session session(s, o);
    SampleRing::Cursor c = session.samples().lossless_cursor();
    while (!session.done()) {
      session.advance(0.0, 1024);
      out.clear();
      session.samples().read(c, out);
      benchmark::DoNotOptimize(out.data());
    }
    sim_time += session.simulation().time();
    session.samples().release(c);
  }
  st.counters["real_time_factor"] = benchmark::Counter(sim_time, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SessionBatchOrbit10s)->Unit(benchmark::kMillisecond);

void BM_CsvRow(benchmark::State& st) {
  Simulation sim(builtin_scenario("orbit"));
  std::string out;
  for (auto _ : st) {
    out.clear();
    append_csv_row(out, sim.sample());
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_CsvRow);

// A sweep run's setup (issue 27: <= 20 us): its scenario from the base and its axis values, on
// the fast path (no YAML) and on the YAML path it replaced, for the spec of the 2048-run sweep
// of docs/sweeps.md (two random axes over vnhc-level's kick).
void sweep_setup(benchmark::State& st, bool fast) {
  const SweepSpec spec = parse_sweep_spec(
      "base: vertical-kick\nduration: 2\nruns: {random: 2048, seed: 3}\naxes:\n  law: [vnhc-level]\n"
      "  initial.orbit.vertical_speed: {linear: [0.05, 0.5]}\n  gains.k_z: {linear: [1, 8]}\n",
      "bench.yaml");
  const SweepBuilder builder(spec);
  std::vector<std::vector<std::string>> values;
  for (std::uint64_t i = 0; i < 2048; ++i) values.push_back(sweep_run_values(spec, i));
  std::uint64_t i = 0;
  for (auto _ : st) {
    const std::uint64_t k = i++ % 2048;
    Scenario s = fast ? builder.scenario(k, values[k]) : builder.yaml_scenario(k, values[k]);
    benchmark::DoNotOptimize(s);
  }
}
void BM_SweepRunSetup(benchmark::State& st) { sweep_setup(st, true); }
void BM_SweepRunSetupYaml(benchmark::State& st) { sweep_setup(st, false); }
BENCHMARK(BM_SweepRunSetup);
BENCHMARK(BM_SweepRunSetupYaml);

// End to end, process start included (wall time): sightline-sweep on a one-run spec (<= 30 ms)
// and on the 2048 x 2 s vnhc-level sweep, beside one scalar sightline-sim flying the same
// 4.1 million steps (the sweep must be >= 10x faster).
int run_tool(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
std::string spec_file(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}
void BM_SweepProcess(benchmark::State& st) {
  const bool one = st.range(0) == 1;
  const std::string spec = one ? spec_file("bench_sweep_one.yaml",
                                           "base: orbit\nduration: 0.01\nruns: {random: 1, seed: 3}\naxes:\n"
                                           "  gains.k_z: {linear: [1, 2]}\n")
                               : spec_file("bench_sweep_2048.yaml",
                                           "base: vertical-kick\nduration: 2\nruns: {random: 2048, seed: 3}\naxes:\n"
                                           "  law: [vnhc-level]\n  initial.orbit.vertical_speed: {linear: [0.05, 0.5]}\n"
                                           "  gains.k_z: {linear: [1, 8]}\n");
  const std::string out = (std::filesystem::temp_directory_path() / "bench_sweep_out").string();
  for (auto _ : st)
    if (run_tool({SIGHTLINE_BIN_DIR "/sightline-sweep", spec, "--out", out, "-q"}) != 0) st.SkipWithError("sweep failed");
  st.SetLabel(one ? "1 run of 0.01 s" : "2048 runs x 2 s, vnhc-level");
}
BENCHMARK(BM_SweepProcess)->Arg(1)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_ScalarBatchProcess(benchmark::State& st) {
  for (auto _ : st)
    if (run_tool({SIGHTLINE_BIN_DIR "/sightline-sim", "--scenario", "vertical-kick", "--law", "vnhc-level", "--duration",
                  "4096", "-q"}) != 0)
      st.SkipWithError("sim failed");
  st.SetLabel("4096 s of vnhc-level: the sweep's 4.1e6 steps in one sim");
}
BENCHMARK(BM_ScalarBatchProcess)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace sightline

BENCHMARK_MAIN();
