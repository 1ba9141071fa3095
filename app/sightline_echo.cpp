// sightline-echo: subscribes to sightline/state and prints the samples of one vehicle.
//   human-readable lines by default; --csv PATH|- writes the columns of sightline-sim --csv
//   (core/run/csv.hpp), so the two files compare row by row.
// Every sample is kept: the echo reads with a lossless cursor, so a slow echo slows the stream
// (reliable flow control) instead of losing samples. By default it starts with each sim's
// current state and goes on with the live stream; --history first replays the last second.
// --count counts what is written: every line in the text mode, logged samples (Start and Step)
// in the CSV, which has no status updates. When the first sample heard of a vehicle is not its
// run's start, stderr says which step it is (the samples before were published before this
// reader matched); with --csv, stderr also says when the reader exists (a batch sim started
// after that loses it no row: the echo's participant announces itself as a recorder).
// Exit: 0 ok (--count reached, or SIGINT/SIGTERM), 1 runtime error, 2 bad arguments, 5 --timeout
// passed before --count samples arrived.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <set>
#include <vector>

#include <fmt/format.h>

#include "app/sim_options.hpp"
#include "core/run/csv.hpp"
#include "dds/remote_vehicle.hpp"
#include "app/shutdown.hpp"

namespace {


// `vehicle`: printed first when the echo follows every vehicle on the domain.
void print_human(const sightline::Sample& s, const std::string& vehicle) {
  fmt::print(
      "{}{}t={:.3f} seq={} p=({:.4f},{:.4f},{:.4f}) v=({:.4f},{:.4f},{:.4f}) rho={:.4f} s3={:.4f} e_pt={:.3e} "
      "e_z={:.3e} mu=({:.3e},{:.3e},{:.3e}) f={:.4f} gains=({}) {} law={} z0={} speed={}{}{}{}{}{}{}\n",
      vehicle.empty() ? std::string() : "vehicle=" + vehicle + " ", s.kind == sightline::SampleKind::Update ? "update " : "", s.t, s.seq, s.x.p.x(), s.x.p.y(), s.x.p.z(), s.x.v.x(), s.x.v.y(), s.x.v.z(), s.m.rho, s.m.s3, s.m.e_pt,
      s.m.e_z, s.m.mu_z, s.m.mu_yaw, s.m.mu_pitch, s.u.f, sightline::describe_gains(s.law, s.gains),
      s.regular() ? "regular" : "IRREGULAR", sightline::law_name(s.law), s.task.altitude, s.speed,
      s.paused ? " paused" : "",
      s.disturbance.none() ? std::string() : " wind=" + sightline::describe_disturbance(s.disturbance),
      sightline::law_has_state(s.law)
          ? fmt::format(" wind_est=({:.4f},{:.4f},{:.4f})", s.wind_estimate.x(), s.wind_estimate.y(), s.wind_estimate.z())
          : std::string(),
      s.law_limits == sightline::kLawWithinLimits ? std::string()
                                                   : " LAW LIMIT: " + sightline::describe_law_limits(s.law_limits),
      // A real vehicle: the airframe, its rotors and what the law sees, when not the paper's ideal.
      s.actuators.model == sightline::ActuatorModel::Ideal && s.vehicle_preset == "paper"
          ? std::string()
          : fmt::format(" vehicle={} rotors=({:.4f},{:.4f},{:.4f},{:.4f}) N{}", s.vehicle_preset.empty() ? "custom" : s.vehicle_preset,
                        s.rotor_thrust(0), s.rotor_thrust(1), s.rotor_thrust(2), s.rotor_thrust(3),
                        s.saturated ? " SATURATED" : ""),
      s.estimate.active() || s.law_mass != s.vehicle.mass || s.law_inertia != s.vehicle.inertia
          ? fmt::format(" estimate=(noise {},{},{},{} bias [{},{},{}] delay {} s) law_mass={}", s.estimate.position_noise,
                        s.estimate.velocity_noise, s.estimate.attitude_noise, s.estimate.rate_noise,
                        s.estimate.gyro_bias.x(), s.estimate.gyro_bias.y(), s.estimate.gyro_bias.z(), s.estimate.delay,
                        s.law_mass)
          : std::string());
}

// The first sample heard of a vehicle was not its run's start: the samples before it were
// published before this reader matched, and are not in what it prints or writes. Said on stderr,
// so that a CSV that starts late is never taken for a whole run (holes later on are the
// "missed" counts; this is the hole at the start).
void say_missed_start(const sightline::Sample& s, const std::string& vehicle) {
  std::cerr << fmt::format(
      "sightline-echo: {}the first sample heard is step {} (t = {} s): the samples before it were published "
      "before this reader matched{}\n",
      vehicle.empty() ? std::string() : fmt::format("vehicle '{}': ", vehicle), s.seq, s.t,
      s.seq > 0 ? fmt::format(" (steps 0 to {})", s.seq - 1) : std::string());
}

// Keeps, in order, only the newest sample of each vehicle (Sample::source).
void keep_newest_per_vehicle(std::vector<sightline::Sample>& batch) {
  std::vector<sightline::Sample> newest;
  for (auto it = batch.rbegin(); it != batch.rend(); ++it)
    if (std::none_of(newest.begin(), newest.end(), [&](const sightline::Sample& n) { return n.source == it->source; }))
      newest.push_back(*it);
  batch.assign(newest.rbegin(), newest.rend());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sightline;
  CLI::App app{"sightline-echo: print the samples a Sightline sim publishes on sightline/state"};
  net::DdsOptions dds;
  std::uint64_t count = 0;
  double timeout = 0;
  std::optional<std::string> csv;
  app::add_dds_flags(app, dds, "vehicle_id to follow (empty string: all vehicles)");
  app.footer(app::exit_status_help(app::kEchoExitCodes));
  app.add_option("--count", count, "exit after N samples (0: run until SIGINT/SIGTERM)")->capture_default_str();
  app.add_option("--timeout", timeout, "give up after S seconds (exit 5 if --count was not reached; 0: never)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--history", dds.state_history,
               "start with each sim's last second of samples (up to 1000), oldest first; default: its current "
               "state, then the live stream");
  app.add_option("--csv", csv, "write sightline-sim's CSV columns to PATH ('-': stdout) instead of text lines (one vehicle)");
  if (auto code = app::parse_or_exit(app, argc, argv)) return *code;
  if (const std::string p = net::prepare_security(dds); !p.empty()) {
    std::cerr << "sightline-echo: " << p << "\n";
    return app::kExitBadInput;
  }
  if (csv && dds.vehicle_id.empty()) {  // the CSV has no vehicle column: one file, one vehicle
    std::cerr << "sightline-echo: --csv needs one --vehicle (got '', all vehicles)\n";
    return app::kExitBadInput;
  }

  std::optional<CsvWriter> writer;
  try {
    if (csv) writer.emplace(*csv);
  } catch (const std::exception& e) {  // a path that cannot be opened is a bad argument, as in the sim
    std::cerr << "sightline-echo: " << e.what() << "\n";
    return app::kExitBadInput;
  }
  app::install_shutdown_signals();
  dds.patient_discovery = csv.has_value();  // a recording that starts late has lost rows
  try {
    net::RemoteVehicle remote(dds);
    // The reader exists from here on: a batch sim started after this line loses it no row.
    if (writer)
      std::cerr << fmt::format("sightline-echo: recording vehicle '{}' on domain {} to {}\n", dds.vehicle_id, dds.domain,
                               *csv == "-" ? "stdout" : *csv);
    SampleRing& ring = remote.samples();
    SampleRing::Cursor cursor = ring.lossless_cursor();
    std::vector<Sample> batch;
    std::uint64_t printed = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                 std::chrono::duration<double>(timeout));
    int code = app::kExitOk;
    // Text without --history starts with each vehicle's current state: of the first samples
    // that arrive together (Fast DDS delivers a reader's first live samples in one burst, once
    // a heartbeat has told it that nothing older is coming) only the newest is printed. The CSV
    // keeps every row from the moment of matching.
    bool at_start = !dds.state_history && !writer;
    std::set<std::uint32_t> first_heard;  // the vehicles (Sample::source) a sample was heard of
    while (!app::shutdown_requested()) {
      remote.keep_discovering();  // the Fast DDS 2.9 discovery stall (docs/dds.md, "Known issues")
      batch.clear();
      ring.read(cursor, batch, 4096);
      if (at_start && !batch.empty()) {
        // The listener may still be moving that burst in (its samples come microseconds apart,
        // live ones a step apart): take the rest of it too.
        for (int i = 0; i < 64 && ring.wait_for_new(cursor, std::chrono::microseconds(300)); ++i)
          ring.read(cursor, batch, 4096);
      }
      for (const Sample& s : batch)
        if (first_heard.insert(s.source).second && s.kind != SampleKind::Start)
          say_missed_start(s, dds.vehicle_id.empty() ? remote.vehicle_of(s.source) : dds.vehicle_id);
      if (at_start && !batch.empty()) {
        keep_newest_per_vehicle(batch);
        at_start = false;
      }
      for (const Sample& s : batch) {
        if (count && printed >= count) break;
        if (writer) {
          // sightline-sim writes the logged samples and never a non-finite row.
          if (s.logged() && row_is_finite(s)) writer->write(s);
        } else {
          if (dds.vehicle_id.empty()) {
            const std::string id = remote.vehicle_of(s.source);
            print_human(s, id.empty() ? "?" : id);  // "?": past the 64 vehicles a client tracks
          } else {
            print_human(s, {});
          }
        }
        if (s.logged() || !writer) ++printed;
      }
      if (!writer) std::fflush(stdout);
      if (count && printed >= count) break;
      if (timeout > 0 && std::chrono::steady_clock::now() >= deadline) {
        if (count) {
          std::cerr << fmt::format("sightline-echo: timeout: {} of {} samples after {} s\n", printed, count, timeout);
          code = app::kExitNoAck;
        }
        break;
      }
      // Woken by the next sample (the state printed is as fresh as the link), or after 5 ms to
      // check for a signal and the timeout.
      if (batch.empty()) ring.wait_for_new(cursor, std::chrono::milliseconds(5));
    }
    ring.release(cursor);
    if (writer) writer->flush();
    if (remote.undecodable())
      std::cerr << fmt::format("sightline-echo: warning: {} samples could not be decoded (last: {})\n",
                               remote.undecodable(), remote.last_problem());
    if (cursor.lost)
      std::cerr << fmt::format("sightline-echo: {} samples lost (the reader fell behind)\n", cursor.lost);
    return code;
  } catch (const std::exception& e) {
    std::cerr << "sightline-echo: " << e.what() << "\n";
    return app::kExitIoError;
  }
}
