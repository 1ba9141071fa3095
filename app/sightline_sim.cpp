// sightline-sim: headless simulation of the pointing-altitude law (DESIGN.md Sec. 3).
//   batch (default): the loop runs on this thread as fast as it can and writes every
//                    logged row itself, so no row can be lost;
//   --realtime:      a Runner paces the sim on its own thread; a CSV thread drains the
//                    sample ring (the sim never waits for the disk).
// Exit: 0 ok, 2 bad arguments or scenario, 3 the run left the regular set.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "app/sim_options.hpp"
#include "core/csv.hpp"
#include "core/runner.hpp"
#ifdef SIGHTLINE_HAVE_DDS
#include "dds/sim_bridge.hpp"
#endif

namespace {

using namespace sightline;
using Clock = std::chrono::steady_clock;

constexpr int kExitIoError = 1;  // the CSV could not be written (or, never seen, lost rows)

std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted.store(true); }

struct Options {
  app::ScenarioOptions scenario;
  std::string csv;
  unsigned csv_every = 1;
  bool realtime = false;
  double speed = 1.0;
  bool quiet = false;
  bool dds = false;
  int domain = 0;
  std::string vehicle_id = "sim0";
  bool allow_remote_commands = false;
  unsigned publish_every = 1;
  std::string qos_file;
};

// Peaks over the run, for the closing summary.
struct Summary {
  std::uint64_t steps = 0, rows = 0;
  double max_e_pt = 0, max_e_z = 0, max_mu = 0, min_rho = 1e300, min_s3 = 1e300;
  void add(const Sample& s) {
    max_e_pt = std::max(max_e_pt, s.m.e_pt);
    max_e_z = std::max(max_e_z, s.m.e_z);
    max_mu = std::max({max_mu, std::abs(s.m.mu_z), std::abs(s.m.mu_yaw), std::abs(s.m.mu_pitch)});
    min_rho = std::min(min_rho, s.m.rho);
    min_s3 = std::min(min_s3, std::abs(s.m.s3));
  }
};

// Rows logged: every csv_every-th step, plus the last state of the run.
class RowFilter {
 public:
  RowFilter(CsvWriter* csv, unsigned every) : csv_(csv), every_(every) {}
  void offer(const Sample& s, Summary& sum) {
    if (!row_is_finite(s)) return;  // never write NaN/Inf: the run stops at the last good row
    sum.add(s);
    last_ = s;
    if (s.seq % every_ == 0) write(s);
  }
  void finish() {
    if (last_ && last_->seq != last_written_) write(*last_);
  }

 private:
  void write(const Sample& s) {
    if (csv_) csv_->write(s);
    last_written_ = s.seq;
  }
  CsvWriter* csv_;
  unsigned every_;
  std::optional<Sample> last_;
  std::uint64_t last_written_ = ~std::uint64_t(0);
};

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void update(double t, double total) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    std::fprintf(stderr, "\r  t = %8.3f / %.3f s  (%5.1f%%)", t, total, total > 0 ? 100.0 * t / total : 100.0);
    shown_ = true;
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  bool enabled_, shown_ = false;
  Clock::time_point last_ = Clock::now();
};

#ifdef SIGHTLINE_HAVE_DDS
std::unique_ptr<net::SimBridge> make_bridge(const Options& o, const SampleRing& ring, Runner* runner) {
  if (!o.dds) return nullptr;
  net::DdsOptions d;
  d.domain = o.domain;
  d.vehicle_id = o.vehicle_id;
  d.allow_remote_commands = o.allow_remote_commands;
  d.publish_every = o.publish_every;
  d.qos_file = o.qos_file;
  return std::make_unique<net::SimBridge>(ring, runner, d);
}
#endif

// Batch: this thread is the sim thread and writes its own rows.
int run_batch(const Options& o, Scenario sc, CsvWriter* csv, Summary& sum, std::string& stop_reason) {
  Simulation sim(std::move(sc));
  RowFilter rows(csv, o.csv_every);
  Progress progress(!o.quiet);
  const std::uint64_t n = sim.total_steps();
  const double total = sim.scenario().sim.duration;
#ifdef SIGHTLINE_HAVE_DDS
  std::unique_ptr<SampleRing> ring = o.dds ? std::make_unique<SampleRing>(1 << 16) : nullptr;
  if (ring) ring->push(sim.sample());
  auto bridge = ring ? make_bridge(o, *ring, nullptr) : nullptr;
#endif
  rows.offer(sim.sample(), sum);
  int code = app::kExitOk;
  while (sim.steps() < n) {
    if (g_interrupted.load(std::memory_order_relaxed)) {
      stop_reason = "interrupted";
      break;
    }
    const bool ok = sim.step();
    if (ok) {
      rows.offer(sim.sample(), sum);
#ifdef SIGHTLINE_HAVE_DDS
      if (ring) ring->push(sim.sample());
#endif
    }
    if (!ok || !sim.sample().regular()) {
      stop_reason = describe_regularity(sim.sample().regularity, sim.sample().m, sim.scenario().limits);
      code = app::kExitIrregular;
      break;
    }
    if ((sim.steps() & 1023) == 0) progress.update(sim.time(), total);
  }
  progress.done();
  rows.finish();
  sum.steps = sim.steps();
#ifdef SIGHTLINE_HAVE_DDS
  if (bridge) {
    ring->flush();
    bridge->finish();
  }
#endif
  return code;
}

// Real time: the Runner owns the sim thread; this thread drains the ring into the CSV.
int run_realtime(const Options& o, Scenario sc, CsvWriter* csv, Summary& sum, std::string& stop_reason) {
  RunnerOptions ro;
  ro.realtime = true;
  ro.speed = o.speed;
  ro.stop_at_duration = true;
  const double total = sc.sim.duration;
  Runner runner(std::move(sc), ro);
  SampleRing::Cursor cursor = runner.samples().cursor();
#ifdef SIGHTLINE_HAVE_DDS
  auto bridge = make_bridge(o, runner.samples(), &runner);
#endif
  RowFilter rows(csv, o.csv_every);
  Progress progress(!o.quiet);
  std::vector<Sample> batch;
  batch.reserve(4096);
  runner.start();
  Sample last;
  for (bool done = false; !done;) {
    done = runner.finished();  // read before draining, so nothing published before it is missed
    if (g_interrupted.load()) {
      runner.stop();
      stop_reason = "interrupted";
      done = true;
    }
    batch.clear();
    while (runner.samples().read(cursor, batch, 4096) > 0) {
      for (const Sample& s : batch) rows.offer(s, sum);
      last = batch.back();
      batch.clear();
    }
    progress.update(last.t, total);
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  runner.stop();
  progress.done();
  rows.finish();
#ifdef SIGHTLINE_HAVE_DDS
  if (bridge) bridge->finish();
#endif
  Snapshot snap;
  runner.read_snapshot(snap);
  sum.steps = snap.sample.seq;
  if (cursor.lost > 0)  // never expected (the ring holds a minute); say so rather than hide it
    std::cerr << fmt::format("sightline-sim: error: the CSV writer lost {} samples\n", cursor.lost);
  if (!snap.sample.regular()) {
    stop_reason = describe_regularity(snap.sample.regularity, snap.sample.m, snap.status.limits);
    return app::kExitIrregular;
  }
  return cursor.lost > 0 ? kExitIoError : app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "sightline-sim: simulate a quadrotor under the virtual-constraint pointing-altitude law\n"
      "(b1 locked on the line of sight to a target, altitude held) and write its CSV.\n"
      "Exit status: 0 ok, 2 bad arguments or scenario, 3 the run left the regular set\n"
      "(|e3'b3|, rho or cond(A) past their thresholds); the CSV up to that point is complete.",
      "sightline-sim"};
  app.get_formatter()->column_width(34);
  app::add_scenario_options(app, o.scenario);
  app.add_option("--csv", o.csv, "write the CSV here ('-' for stdout); columns: README, 'CSV'");
  app.add_option("--csv-every", o.csv_every, "log every N-th step (the first and last state are always logged)")
      ->check(CLI::Range(1u, 1000000000u))
      ->capture_default_str();
  app.add_flag("--realtime", o.realtime, "pace the simulation against the wall clock (default: batch, as fast as possible)");
  app.add_option("--speed", o.speed, "with --realtime: sim seconds per wall second")
      ->check(CLI::Range(kMinSpeed, kMaxSpeed))
      ->capture_default_str();
  app.add_flag("-q,--quiet", o.quiet, "no progress line and no summary");
#ifdef SIGHTLINE_HAVE_DDS
  app.add_flag("--dds", o.dds, "publish every sample on DDS topic sightline/state while running");
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--vehicle-id", o.vehicle_id, "DDS key of this vehicle")->capture_default_str();
  app.add_flag("--allow-remote-commands", o.allow_remote_commands,
               "accept validated commands from sightline/command (with --realtime); without it they are refused");
  app.add_option("--publish-every", o.publish_every, "publish every N-th step")
      ->check(CLI::Range(1u, 1000000u))
      ->capture_default_str();
  app.add_option("--qos", o.qos_file,
                 "Fast DDS XML profile file to load instead of the built-in one (README, 'DDS')")
      ->check(CLI::ExistingFile);
#endif
  if (auto code = app::parse_or_exit(app, argc, argv)) return *code;

  Scenario sc;
  std::unique_ptr<CsvWriter> csv;
  try {
    if (!std::isfinite(o.speed)) throw ConfigError(fmt::format("--speed: must be a finite number, got {}", o.speed));
    sc = app::resolve_scenario(o.scenario);
    if (!o.csv.empty()) csv = std::make_unique<CsvWriter>(o.csv);
  } catch (const std::exception& e) {  // bad flags, bad scenario, a CSV path that cannot be opened
    std::cerr << "sightline-sim: " << e.what() << "\n";
    return app::kExitBadInput;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::string stop_reason;
  Summary sum;
  int code = 0;
  const auto wall0 = Clock::now();
  try {
    code = o.realtime ? run_realtime(o, sc, csv.get(), sum, stop_reason)
                      : run_batch(o, sc, csv.get(), sum, stop_reason);
    if (csv) csv->flush();
  } catch (const std::exception& e) {  // a write failed mid-run (disk full, closed pipe)
    std::cerr << "sightline-sim: " << e.what() << "\n";
    return kExitIoError;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();

  if (!o.quiet) {
    std::FILE* out = o.csv == "-" ? stderr : stdout;
    const double t = double(sum.steps) * sc.sim.dt;
    fmt::print(out,
               "scenario {}  law {}  dt {} s  gains k_z {} k_yaw {} k_pitch {}\n"
               "simulated {:.3f} s in {} steps, {:.3f} s wall ({:.0f}x real time){}\n"
               "max e_pt {:.3e}  max e_z {:.3e}  max |mu| {:.3e}  min rho {:.4f}  min |s3| {:.4f}\n",
               sc.name, law_name(sc.sim.law), sc.sim.dt, sc.gains.k_z, sc.gains.k_yaw, sc.gains.k_pitch,
               t, sum.steps, wall, wall > 0 ? t / wall : 0.0,
               csv ? fmt::format(", {} rows -> {}", csv->rows(), o.csv) : std::string(),
               sum.max_e_pt, sum.max_e_z, sum.max_mu, sum.min_rho, sum.min_s3);
  }
  if (code == app::kExitIrregular)
    std::cerr << fmt::format("sightline-sim: left the regular set at t = {:.4f} s: {}\n",
                             double(sum.steps) * sc.sim.dt, stop_reason);
  else if (stop_reason == "interrupted")
    std::cerr << "sightline-sim: interrupted; the CSV holds every step up to here\n";
  return code;
}
