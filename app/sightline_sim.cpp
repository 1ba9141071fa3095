// sightline-sim: headless simulation of the pointing-altitude law (DESIGN.md Sec. 3).
// One driver for both modes, a core Session; this thread reads its sample ring into the CSV
// with a lossless cursor.
//   batch (default): this thread steps the Session as fast as possible, a chunk at a time; with
//                    --dds it also waits for the publisher and its reliable readers, so no row
//                    or sample is lost;
//   --realtime:      a Runner (core/run/runner.hpp) paces the Session against the wall clock on
//                    the sim thread, which never waits for anyone.
// Exit: 0 ok, 1 I/O failure, 2 bad arguments or scenario, 3 the run left the regular set.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "app/shutdown.hpp"
#include "app/sim_options.hpp"
#include "core/run/csv.hpp"
#include "core/run/runner.hpp"
#ifdef SIGHTLINE_HAVE_DDS
#include "dds/ros2_bridge.hpp"
#include "dds/sim_bridge.hpp"
#endif

namespace {

using namespace sightline;
using Clock = std::chrono::steady_clock;

struct Options {
  app::ScenarioOptions scenario;
  std::string csv;
  unsigned csv_every = 1;
  bool realtime = false;
  double speed = 1.0;
  int rt_priority = 0;  // 0: the sim thread keeps the normal scheduling policy
  bool quiet = false;
  bool dds = false;
  net::DdsOptions net;
  bool ros2 = false;
  net::Ros2Options ros2_opts;
  int wait_readers = 0;
  double wait_readers_timeout = 10.0;
};

// Peaks over the run, for the closing summary.
struct Summary {
  std::uint64_t steps = 0, rows = 0;
  double max_e_pt = 0, max_e_z = 0, max_mu = 0, min_rho = 1e300, min_s3 = 1e300;
  std::uint32_t law_limits = 0;  // every LawLimitFlag seen
  double first_limit_t = -1;
  std::uint64_t saturated_steps = 0;  // the rotors gave (allocation saturated)
  double first_saturated_t = -1, last_saturated_t = -1;
#ifdef SIGHTLINE_HAVE_DDS
  std::optional<net::Ros2Stats> ros2;
#endif
  void add(const Sample& s) {
    if (s.saturated) {
      if (saturated_steps++ == 0) first_saturated_t = s.t;
      last_saturated_t = s.t;
    }
    if (s.law_limits != 0 && law_limits == 0) first_limit_t = s.t;
    law_limits |= s.law_limits;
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

// Runs the scenario and logs its samples; returns the exit code. One Session either way: with
// --realtime a Runner owns it on the sim thread; in batch this thread steps it as fast as it
// can, a chunk at a time, and writes the rows in between (no thread hand-off to pay for).
int run(const Options& o, Scenario sc, CsvWriter* csv, Summary& sum, std::string& stop_reason) {
  SessionOptions so;
  so.realtime = o.realtime;
  so.speed = o.speed;
  so.stop_at_duration = true;
  if (!o.realtime) {  // the sim waits for its lossless readers: a small ring is enough (and quick to map)
    so.ring_capacity = 4096;
    so.ring_staging = 256;
  }
  constexpr std::size_t kBatchChunk = 1024;  // steps per turn, well inside the ring: our own cursor never blocks us
  const double total = sc.sim.duration;
  const auto* orbit = std::get_if<OrbitPlacement>(&sc.initial);
  const double orbit_radius = orbit ? orbit->radius : 0.0;
  std::unique_ptr<Runner> runner;
  std::unique_ptr<Session> batch_session;
  if (o.realtime)
    runner = std::make_unique<Runner>(std::move(sc), so);
  else
    batch_session = std::make_unique<Session>(std::move(sc), so);
  Session& session = runner ? runner->session() : *batch_session;
  SampleRing::Cursor cursor = session.samples().lossless_cursor();
#ifdef SIGHTLINE_HAVE_DDS
  std::unique_ptr<net::SimBridge> bridge;
  if (o.dds) {
    net::DdsOptions d = o.net;
    d.hold_for_readers = o.wait_readers;
    bridge = std::make_unique<net::SimBridge>(session, d);
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(o.wait_readers_timeout));
    while (o.wait_readers > 0 && !bridge->wait_for_readers(o.wait_readers, std::chrono::milliseconds(100))) {
      if (app::shutdown_requested() || Clock::now() >= deadline) {
        std::cerr << fmt::format("sightline-sim: --wait-readers: fewer than {} readers of sightline/state "
                                 "on domain {} after {} s\n", o.wait_readers, o.net.domain, o.wait_readers_timeout);
        return app::kExitIoError;
      }
    }
  }
  std::unique_ptr<net::Ros2Bridge> ros2;
  if (o.ros2) {
    net::Ros2Options r = o.ros2_opts;
    r.arc_radius = orbit_radius;
    ros2 = std::make_unique<net::Ros2Bridge>(session.samples(), o.net, r);
  }
#endif
  RowFilter rows(csv, o.csv_every);
  Progress progress(!o.quiet);
  std::vector<Sample> batch;
  batch.reserve(4096);
  if (runner) {
    runner->start();
    if (o.rt_priority > 0)
      if (const std::string problem = runner->set_realtime_priority(o.rt_priority); !problem.empty())
        std::cerr << fmt::format("sightline-sim: warning: --rt-priority {}: {}; the sim thread keeps normal "
                                 "scheduling (grant CAP_SYS_NICE or raise `ulimit -r`)\n", o.rt_priority, problem);
  }
  const auto t0 = Clock::now();
  Sample last = {};
  for (bool done = false; !done;) {
    if (runner) {
      done = runner->finished();  // read before draining, so nothing written before it is missed
    } else {
      const double now = std::chrono::duration<double>(Clock::now() - t0).count();
      session.drain(now);
      session.advance(now, kBatchChunk);
      done = session.done();
    }
    if (app::shutdown_requested()) {
      session.request_stop();
      stop_reason = "interrupted";
      done = true;
    }
    batch.clear();
    while (session.samples().read(cursor, batch, 4096) > 0) {
      for (const Sample& s : batch)
        if (s.logged()) rows.offer(s, sum);
      last = batch.back();
      batch.clear();
    }
    progress.update(last.t, total);
    if (runner && !done) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (runner)
    runner->stop();
  else
    session.finish();
  session.samples().release(cursor);
  progress.done();
  rows.finish();
  sum.steps = last.seq;
  int code = app::kExitOk;
  if (cursor.lost > 0) {  // never expected (the ring holds a minute); say so rather than hide it
    std::cerr << fmt::format("sightline-sim: error: the CSV writer lost {} samples\n", cursor.lost);
    code = app::kExitIoError;
  }
#ifdef SIGHTLINE_HAVE_DDS
  if (ros2) {
    ros2->finish();
    sum.ros2 = ros2->stats();
  }
  if (bridge) {
    bridge->finish();
    const net::BridgeStats st = bridge->stats();
    if (st.lost > 0) {
      std::cerr << fmt::format("sightline-sim: error: {} of {} samples did not reach sightline/state{}\n", st.lost,
                               st.lost + st.published,
                               o.realtime ? " (a reader fell behind; batch mode waits for readers)" : "");
      if (!o.realtime) code = app::kExitIoError;
    }
    if (!o.realtime && st.readers_left_early > 0)  // the run goes on without them: the CSV is whole
      std::cerr << fmt::format("sightline-sim: warning: {} reader(s) of sightline/state left before the end of the "
                               "run and missed the rest (a killed reader is noticed when its 10 s lease ends)\n",
                               st.readers_left_early);
    if (st.unacknowledged) {
      std::cerr << "sightline-sim: error: a reader of sightline/state had not acknowledged every sample 10 s after "
                   "the run (batch mode promises each of them every sample)\n";
      code = app::kExitIoError;
    }
  }
#endif
  if (!last.regular()) {
    stop_reason = describe_regularity(last.regularity, last.m, last.limits);
    return app::kExitIrregular;
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "sightline-sim: simulate a quadrotor that locks its body axis b1 on the line of sight to a\n"
      "target at a held altitude, under one of seven control laws (--law: the paper's virtual-\n"
      "constraint law and six others), and write its CSV. Exit status: after the flags.",
      "sightline-sim"};
  app.get_formatter()->column_width(34);
  app.footer(app::exit_status_help(app::kSimExitCodes));
  app::add_scenario_options(app, o.scenario);
  app.add_option("--csv", o.csv, "write the CSV here ('-' for stdout); columns: docs/formats.md, 'CSV'");
  app.add_option("--csv-every", o.csv_every, "log every N-th step (the first and last state are always logged)")
      ->check(CLI::Range(1u, 1000000000u))
      ->capture_default_str();
  CLI::Option* realtime_flag = app.add_flag("--realtime", o.realtime, "pace the simulation against the wall clock (default: batch, as fast as possible)");
  app.add_option("--speed", o.speed, "with --realtime: sim seconds per wall second")
      ->check(CLI::Range(kMinSpeed, kMaxSpeed))
      ->capture_default_str();
  app.add_option("--rt-priority", o.rt_priority,
                 "with --realtime: run the sim thread under SCHED_FIFO at this priority (1-99; needs root, "
                 "CAP_SYS_NICE or an rtprio limit; refused: a warning, and normal scheduling)")
      ->check(CLI::Range(1, 99))
      ->needs(realtime_flag);
  app.add_flag("-q,--quiet", o.quiet, "no progress line and no summary");
#ifdef SIGHTLINE_HAVE_DDS
  app.add_flag("--dds", o.dds, "publish every sample on DDS topic sightline/state while running");
  app::add_dds_flags(app, o.net, "DDS key of this vehicle (commands must name it)");
  app.add_flag("--allow-remote-commands", o.net.allow_remote_commands,
               "accept validated commands from sightline/command (with --realtime); without it they are refused");
  app.add_option("--publish-every", o.net.publish_every, "publish every N-th step (1-1000000)")
      ->check(CLI::Range(1u, 1000000u))
      ->capture_default_str();
  app.add_option("--wait-readers", o.wait_readers,
                 "with --dds: wait (up to --wait-readers-timeout) for N readers of sightline/state "
                 "before the first step, so a batch run's readers get every sample")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--wait-readers-timeout", o.wait_readers_timeout, "seconds --wait-readers waits (exit 1 after)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app::add_ros2_flags(app, o.ros2, o.ros2_opts);
#endif
  if (auto code = app::parse_or_exit(app, argc, argv)) return *code;
#ifdef SIGHTLINE_HAVE_DDS
  if (const std::string p = app::ros2_flags_problem(o.ros2, o.net); !p.empty()) {
    std::cerr << "sightline-sim: " << p << "\n";
    return app::kExitBadInput;
  }
  if (o.dds || o.ros2)
    if (const std::string p = net::prepare_security(o.net); !p.empty()) {
      std::cerr << "sightline-sim: " << p << "\n";
      return app::kExitBadInput;
    }
#endif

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

  app::install_shutdown_signals();
  std::string stop_reason;
  Summary sum;
  int code = 0;
  const auto wall0 = Clock::now();
  try {
    code = run(o, sc, csv.get(), sum, stop_reason);
    if (csv) csv->flush();
  } catch (const std::exception& e) {  // a write failed mid-run (disk full, closed pipe)
    std::cerr << "sightline-sim: " << e.what() << "\n";
    return app::kExitIoError;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();

  if (!o.quiet) {
    std::FILE* out = o.csv == "-" ? stderr : stdout;
    const double t = double(sum.steps) * sc.sim.dt;
    fmt::print(out,
               "scenario {}  law {}  dt {} s  gains {}{}\n"
               "simulated {:.3f} s in {} steps, {:.3f} s wall ({:.0f}x real time){}\n"
               "max e_pt {:.3e}  max e_z {:.3e}  max |mu| {:.3e}  min rho {:.4f}  min |s3| {:.4f}\n",
               sc.name, law_name(sc.sim.law), sc.sim.dt, describe_gains(sc.sim.law, sc.gains),
               sc.disturbance.none() ? std::string() : "  wind " + describe_disturbance(sc.disturbance),
               t, sum.steps, wall, wall > 0 ? t / wall : 0.0,
               csv ? fmt::format(", {} rows -> {}", csv->rows(), o.csv) : std::string(),
               sum.max_e_pt, sum.max_e_z, sum.max_mu, sum.min_rho, sum.min_s3);
    if (sum.law_limits != 0)
      fmt::print(out, "{} reached its limits (from t = {:.3f} s): {}\n", law_name(sc.sim.law), sum.first_limit_t,
                 describe_law_limits(sum.law_limits));
    if (sum.saturated_steps > 0)
      fmt::print(out, "rotors saturated in {} steps, from t = {:.3f} s to t = {:.3f} s (the law asked for more than "
                 "they give: the allocation kept roll and pitch first, then yaw, then thrust)\n",
                 sum.saturated_steps, sum.first_saturated_t, sum.last_saturated_t);
#ifdef SIGHTLINE_HAVE_DDS
    if (sum.ros2)
      fmt::print(out, "ros2: {} steps on /{}/{}/odom, /tf, wrench, task and /clock, {} marker arrays; "
                 "its thread used {:.3f} s of CPU ({:.2f} % of a core)\n",
                 sum.ros2->published, net::ros2_relative(o.ros2_opts.ros_namespace),
                 o.net.vehicle_id, sum.ros2->markers, sum.ros2->cpu_seconds,
                 wall > 0 ? 100 * sum.ros2->cpu_seconds / wall : 0.0);
    if (sum.ros2 && sum.ros2->skipped > 0)  // it reads the newest 1024: it fell that far behind
      fmt::print(out, "ros2: {} samples skipped (the bridge reads only the newest; ROS 2 is a view, not the record)\n",
                 sum.ros2->skipped);
#endif
  }
  if (code == app::kExitIrregular)
    std::cerr << fmt::format("sightline-sim: left the regular set at t = {:.4f} s: {}\n",
                             double(sum.steps) * sc.sim.dt, stop_reason);
  else if (stop_reason == "interrupted")
    std::cerr << "sightline-sim: interrupted; the CSV holds every step up to here\n";
  return code;
}
