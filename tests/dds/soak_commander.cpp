// soak_commander: a load generator for scripts/soak.sh and the command storm (dds.e2e_storm).
// One participant sends RATE commands a second, drawn at random from a mix of valid and invalid
// ones, to one sim, and counts the answers: every command must be answered (accepted or
// refused) exactly once. It also reads the sim's own step lateness p99 from the state it sends.
//   soak_commander --domain N --vehicle ID [--rate HZ] [--seconds S] [--report-every S]
//                  [--mix soak|storm] [--reset SCENARIO] [--seed N]
// Prints `commander: ...` lines (every --report-every seconds, and a final one); exit 0 when
// every command was answered, 1 when some were not within 12 s of the last send, 2 bad flags.
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <unordered_set>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/shutdown.hpp"
#include "app/sim_options.hpp"
#include "dds/remote_vehicle.hpp"

namespace {

using namespace sightline;

struct Counts {
  std::uint64_t sent = 0, accepted = 0, refused = 0, duplicates = 0;
  double lateness_p99_max = 0;  // over the report interval [s]
};

// The soak's mix: mostly valid gains, some kicks, resets and pause/resume pairs, and one in five
// invalid (negative or non-finite gains, an unknown scenario, a zero speed). The storm's: valid
// gains and invalid ones only, so the vehicle keeps flying its orbit at any rate.
class CommandMix {
 public:
  CommandMix(bool storm, std::string reset, unsigned seed) : storm_(storm), reset_(std::move(reset)), gen_(seed) {}

  CommandBody next() {
    if (paused_) {  // a pause is always followed by a resume, so the lossless reader keeps reading
      paused_ = false;
      return Resume{};
    }
    const int pick = std::uniform_int_distribution<int>(0, 99)(gen_);
    Gains g;
    std::uniform_real_distribution<double> gain(1.0, 10.0);
    g.k_z = gain(gen_);
    g.k_yaw = gain(gen_);
    g.k_pitch = gain(gen_);
    if (storm_) {
      if (pick < 50) g.k_z = pick % 2 ? -1.0 : std::numeric_limits<double>::quiet_NaN();
      return SetGains{g};
    }
    if (pick < 55) return SetGains{g};
    if (pick < 65) {
      std::uniform_real_distribution<double> small(-0.02, 0.02);
      return ApplyKick{Kick{Vec3(small(gen_), small(gen_), small(gen_)), Vec3(small(gen_), small(gen_), small(gen_))}};
    }
    if (pick < 70) return ResetNamed{reset_};
    if (pick < 75) {
      paused_ = true;
      return Pause{};
    }
    if (pick < 80) return SetSpeed{1.0};
    if (pick < 87) {
      g.k_z = -1.0;
      return SetGains{g};
    }
    if (pick < 94) {
      g.k_yaw = std::numeric_limits<double>::infinity();
      return SetGains{g};
    }
    if (pick < 97) return ResetNamed{"no-such-scenario"};
    return SetSpeed{0.0};
  }

 private:
  bool storm_;
  std::string reset_;
  bool paused_ = false;
  std::mt19937 gen_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soak_commander: commands at a steady rate to one sim; counts the answers"};
  net::DdsOptions dds;
  app::add_dds_flags(app, dds, "vehicle id of the sim to command");
  double rate = 10, seconds = 0, report_every = 60;
  std::string mix = "soak", reset = "orbit";
  unsigned seed = std::random_device{}();
  app.add_option("--rate", rate, "commands a second")->check(CLI::Range(0.1, 100000.0));
  app.add_option("--seconds", seconds, "stop sending after S seconds (0: at SIGINT/SIGTERM)")->check(CLI::NonNegativeNumber);
  app.add_option("--report-every", report_every, "seconds between report lines")->check(CLI::PositiveNumber);
  app.add_option("--mix", mix, "soak (gains, kicks, resets, pauses, invalid ones) or storm (gains, half invalid)")
      ->check(CLI::IsMember({"soak", "storm"}));
  app.add_option("--reset", reset, "the scenario the soak mix resets to (a built-in, or a YAML file in the sim's directory)");
  app.add_option("--seed", seed, "random seed (default: random)");
  if (auto code = app::parse_or_exit(app, argc, argv)) return *code;
  if (const std::string p = net::prepare_security(dds); !p.empty()) {
    std::cerr << "soak_commander: " << p << "\n";
    return 2;
  }
  app::install_shutdown_signals();

  using Clock = std::chrono::steady_clock;
  net::RemoteVehicle remote(dds);
  if (!remote.wait_command_channel(std::chrono::seconds(30))) {
    std::cerr << "soak_commander: no sim " << dds.vehicle_id << " to command on domain " << dds.domain << " after 30 s\n";
    return 1;
  }
  CommandMix commands(mix == "storm", reset, seed);
  Counts c, interval;
  std::unordered_set<std::uint64_t> outstanding;
  const auto start = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  auto next_send = start, next_report = start + std::chrono::duration_cast<Clock::duration>(
                                                    std::chrono::duration<double>(report_every));
  const auto report = [&](const char* what) {
    const double t = std::chrono::duration<double>(Clock::now() - start).count();
    std::cout << fmt::format("commander: {} t={:.0f}s sent={} answered={} accepted={} refused={} unanswered={} "
                             "duplicates={} lateness_p99_max_ms={:.3f}\n",
                             what, t, c.sent, c.accepted + c.refused, c.accepted, c.refused, outstanding.size(),
                             c.duplicates, interval.lateness_p99_max * 1e3)
              << std::flush;
    interval = Counts{};
  };
  const auto take_acks = [&] {
    while (std::optional<CommandAck> a = remote.poll_ack()) {
      if (outstanding.erase(a->id) == 0) {
        ++c.duplicates;  // RemoteVehicle drops repeats of recent ids; an older repeat shows here
        continue;
      }
      ++(a->accepted ? c.accepted : c.refused);
    }
  };
  const bool timed = seconds > 0;
  const auto stop_at = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (!app::shutdown_requested() && (!timed || Clock::now() < stop_at)) {
    const auto now = Clock::now();
    // Behind schedule (a busy machine): send what is due, up to a tenth of a second's worth.
    for (int burst = 0; next_send <= now && burst < std::max(1.0, rate / 10); ++burst) {
      outstanding.insert(remote.send(commands.next()));
      ++c.sent;
      next_send += period;
    }
    if (next_send < now - std::chrono::milliseconds(100)) next_send = now;
    take_acks();
    if (const std::optional<Sample> s = remote.latest(); s && std::isfinite(s->lateness_p99))
      interval.lateness_p99_max = std::max(interval.lateness_p99_max, s->lateness_p99);
    if (now >= next_report) {
      report("report");
      next_report += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(report_every));
    }
    std::this_thread::sleep_until(std::min(next_send, Clock::now() + std::chrono::milliseconds(5)));
  }
  // RemoteVehicle resends an unanswered command for 10 s: wait a little longer than that.
  const auto give_up = Clock::now() + std::chrono::seconds(12);
  while (!outstanding.empty() && Clock::now() < give_up) {
    take_acks();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  report("final");
  return outstanding.empty() ? 0 : 1;
}
