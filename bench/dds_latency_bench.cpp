// dds_latency_bench: the DDS figures of DESIGN.md Sec. 4 on one page, measured, not asserted.
//   latency - a real-time Runner at 1 kHz (orbit, vnhc-level) with its SimBridge, and a reliable
//             subscriber in another participant of this process (intra-process delivery is off
//             in dds/sightline_qos.xml, so samples cross the transport as between processes):
//             VehicleState.stamp_ns (the sim thread's CLOCK_REALTIME at the end of the step) to
//             the subscriber's on_data_available, over shared memory (the default profile) and
//             over UDPv4 (sightline_participant_udp); median, p99, max, lost, and the publisher
//             thread's CPU; and over SHM once more with DdsOptions::spin_for_push on (opt-in).
//   fleet   - N sightline-sim processes (--realtime --dds, 1 kHz, one --vehicle-id each) and one
//             subscriber to all of them in this process: the same latency, samples lost (seq
//             gaps per vehicle), and the subscriber's CPU (this process's, as % of one core).
//   ddsperf - Cyclone DDS's `ddsperf ping 1000Hz` against `ddsperf pong` for the same time, if
//             ddsperf is installed (package cyclonedds-tools): the round-trip median, for scale.
//   lateness - p99 of the Runner's step start vs its deadline, DDS off and DDS on.
// Usage: dds_latency_bench [--seconds S] [--domain N] [--vehicles N] [--rounds N] [--sim PATH] [--qos FILE]
//                          [latency|shm|secured|fleet|late|ddsperf|lateness|all]...
//   secured - the SHM and UDPv4 rows again, then both with DDS Security (a keystore made by
//             scripts/keystore.sh; the sim's and the observer's enclaves), in the same run.
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "core/run/runner.hpp"
#include "core/run/scenario.hpp"
#include "dds/participant.hpp"
#include "dds/remote_vehicle.hpp"
#include "dds/security.hpp"
#include "dds/sim_bridge.hpp"
#include "sightline.h"

namespace {

using namespace sightline;
using namespace sightline::net;
using Clock = std::chrono::steady_clock;

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return std::int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Stats {
  double median_us = 0, p99_us = 0, max_us = 0;
  std::size_t n = 0;
};
Stats stats_of(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median_us = v[v.size() / 2];
  s.p99_us = v[std::min(v.size() - 1, v.size() * 99 / 100)];
  s.max_us = v.back();
  return s;
}

// Latency of every sample (after `measure_from` is set) and, per vehicle, the seqs seen.
struct StampListener : fdds::DataReaderListener {
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      const std::int64_t now = realtime_ns();
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex);
      ++received;
      if (!measuring) continue;
      latency_us.push_back(double(now - msg.stamp_ns()) / 1000.0);
      if (msg.kind() == wire::SampleKind::SAMPLE_STEP) {
        Seqs& s = seqs[msg.vehicle_id()];
        s.first = std::min(s.first, msg.seq());
        s.last = std::max(s.last, msg.seq());
        ++s.count;
      }
    }
  }
  struct Seqs {
    std::uint64_t first = UINT64_MAX, last = 0, count = 0;
  };
  std::mutex mutex;
  bool measuring = false;
  std::uint64_t received = 0;
  std::vector<double> latency_us;
  std::map<std::string, Seqs> seqs;
  wire::VehicleState msg;

  void start() {
    std::lock_guard lock(mutex);
    latency_us.reserve(1 << 20);
    measuring = true;
  }
  void stop() {
    std::lock_guard lock(mutex);
    measuring = false;
  }
  // Steps missing between the first and last seq seen of each vehicle (a seq is one step).
  std::uint64_t gaps() {
    std::lock_guard lock(mutex);
    std::uint64_t missing = 0;
    for (const auto& [id, s] : seqs)
      if (s.count > 0) missing += (s.last - s.first + 1) - std::min(s.count, s.last - s.first + 1);
    return missing;
  }
};

void print_row(const char* label, const Stats& st, std::uint64_t lost, const std::string& extra) {
  std::printf("%-22s %7zu samples  median %6.1f us  p99 %7.1f us  max %8.1f us  lost %llu  %s\n", label, st.n,
              st.median_us, st.p99_us, st.max_us, (unsigned long long)lost, extra.c_str());
  std::fflush(stdout);
}

std::string g_qos;  // --qos

Scenario bench_scenario(double seconds) {
  Scenario s = load_scenario("orbit");
  choose_law(s, LawKind::VnhcLevel);  // holds the orbit for any duration (the paper's law leaves at ~21 s)
  s.sim.duration = seconds + 60;
  return s;
}

// The enclaves of a keystore (scripts/keystore.sh) for a secured row: the sim's for the bridge,
// the observer's for the subscriber. Empty: unsecured.
struct Enclaves {
  std::string sim, reader;
};

DdsOptions secured(DdsOptions o, const std::string& enclave) {
  if (enclave.empty()) return o;
  o.security_dir = enclave;
  if (const std::string problem = prepare_security(o); !problem.empty()) throw std::runtime_error(problem);
  return o;
}

void latency(const char* label, const std::string& profile, int domain, double seconds, bool spin = false,
             const Enclaves& enclaves = {}) {
  DdsOptions plain;
  plain.spin_for_push = spin;
  plain.qos_file = g_qos;
  plain.domain = domain;
  plain.vehicle_id = "bench";
  plain.participant_profile = profile;
  const DdsOptions o = secured(plain, enclaves.sim);
  Runner runner(bench_scenario(seconds), RunnerOptions{});
  Participant sub(secured(plain, enclaves.reader), "bench-sub");
  StampListener listener;
  sub.reader(sub.state_topic, "sightline_state_reader", &listener, fdds::StatusMask::data_available());
  SimBridge bridge(runner, o);
  // A secured match first runs the authentication handshake: give it longer.
  if (!bridge.wait_for_readers(1, std::chrono::seconds(enclaves.sim.empty() ? 10 : 30)))
    throw std::runtime_error("the subscriber did not match");
  runner.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // warm-up: discovery traffic settles
  const BridgeStats before = bridge.stats();
  std::uint64_t received_before;
  {
    std::lock_guard lock(listener.mutex);
    received_before = listener.received;
  }
  listener.start();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  runner.stop();
  bridge.finish();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  listener.stop();
  const BridgeStats after = bridge.stats();
  const std::uint64_t published = after.published - before.published;
  std::uint64_t received;
  {
    std::lock_guard lock(listener.mutex);
    received = listener.received - received_before;
  }
  const std::uint64_t lost = published > received ? published - received : 0;
  char extra[128];
  std::snprintf(extra, sizeof extra, "publisher thread cpu %.1f%% of a core (whole run)",
                100 * after.publisher_cpu_seconds / (seconds + 0.5));
  print_row(label, stats_of(listener.latency_us), lost + after.lost, extra);
}

// N sightline-sim processes (--realtime --dds, 1 kHz), vehicle ids v0 .. v(N-1), for `run` s.
std::vector<pid_t> spawn_sims(const std::string& sim, int vehicles, int domain, double run) {
  std::vector<pid_t> pids;
  for (int i = 0; i < vehicles; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      // (appended, not "v" + to_string(i): GCC 12 reports a false -Wrestrict for that operator+)
      std::string id = "v";
      id += std::to_string(i);
      const std::string dom = std::to_string(domain), dur = std::to_string(run);
      execl(sim.c_str(), sim.c_str(), "--realtime", "--dds", "--quiet", "--law", "vnhc-level", "--duration",
            dur.c_str(), "--domain", dom.c_str(), "--vehicle-id", id.c_str(), (char*)nullptr);
      std::perror(sim.c_str());
      _exit(127);
    }
    pids.push_back(pid);
  }
  return pids;
}

// Waits for the sims; returns how many did not exit 0.
int reap(const std::vector<pid_t>& pids) {
  int failed = 0;
  for (pid_t p : pids) {
    int status = 0;
    waitpid(p, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failed;
  }
  return failed;
}

// CPU seconds (user + system) a process has used so far, from /proc/PID/stat; 0 if it is gone.
double cpu_seconds_of(pid_t pid) {
  FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (!f) return 0;
  std::array<char, 1024> buf{};
  const std::size_t n = std::fread(buf.data(), 1, buf.size() - 1, f);
  std::fclose(f);
  buf[n] = 0;
  const char* p = std::strrchr(buf.data(), ')');  // the command name may hold spaces
  if (!p) return 0;
  unsigned long utime = 0, stime = 0;
  // Fields after ')': state(3) ... utime(14) stime(15).
  if (std::sscanf(p + 2, "%*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lu %lu", &utime, &stime) != 2) return 0;
  return double(utime + stime) / double(sysconf(_SC_CLK_TCK));
}

// N sims, each its own process, and one subscriber here.
void fleet(const std::string& sim, int vehicles, int domain, double seconds) {
  DdsOptions o;
  o.domain = domain;
  Participant sub(o, "bench-fleet");
  StampListener listener;
  sub.reader(sub.state_topic, "sightline_state_reader", &listener, fdds::StatusMask::data_available());
  const double run = seconds + 3;  // 1.5 s to start and match, 1.5 s to spare
  const std::vector<pid_t> pids = spawn_sims(sim, vehicles, domain, run);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const double cpu0 = process_cpu_seconds();
  std::vector<double> sim_cpu0;
  for (pid_t p : pids) sim_cpu0.push_back(cpu_seconds_of(p));
  const auto t0 = Clock::now();
  listener.start();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  listener.stop();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = process_cpu_seconds() - cpu0;
  double sims_cpu = 0, sim_max = 0;
  for (std::size_t i = 0; i < pids.size(); ++i) {
    const double c = cpu_seconds_of(pids[i]) - sim_cpu0[i];
    sims_cpu += c;
    sim_max = std::max(sim_max, c);
  }
  std::uint64_t received;
  {
    std::lock_guard lock(listener.mutex);
    received = listener.latency_us.size();
  }
  const int failed = reap(pids);
  std::size_t seen;
  {
    std::lock_guard lock(listener.mutex);
    seen = listener.seqs.size();
  }
  char label[64], extra[400];
  // The share of the whole machine that these processes took (the subscriber's and every sim's
  // CPU over the wall time and the cores): near 1 the machine itself is the limit.
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  const double machine = (cpu + sims_cpu) / (wall * double(std::max(1L, cores)));
  std::snprintf(label, sizeof label, "fleet %d x 1 kHz", vehicles);
  std::snprintf(extra, sizeof extra,
                "vehicles seen %zu/%d, sims failed %d, subscriber cpu %.1f%% of a core (%.1f us per sample), "
                "sims %.1f%% together (max %.1f%%): %.0f%% of the machine's %ld cores%s",
                seen, vehicles, failed, 100 * cpu / wall, received ? 1e6 * cpu / double(received) : 0.0,
                100 * sims_cpu / wall, 100 * sim_max / wall, 100 * machine, cores,
                machine > 0.9 ? " -- the machine is the limit" : "");
  print_row(label, stats_of(listener.latency_us), listener.gaps(), extra);
}

// A late joiner: N sims have flown for 2 s (their writers hold a full second of history) when a
// client (RemoteVehicle, as sightline-echo and the GUI use it) starts following v1. Per round:
// time from the client's construction to its first sample of v1, that sample's age
// (CLOCK_REALTIME - stamp_ns; without history the newest sample at that moment, which is what
// sightline-echo prints first), and the time to 1000 samples of v1; median and max over rounds.
void late_joiner(const std::string& sim, int vehicles, int domain, int rounds, bool history) {
  const double run = 2.5 + rounds * 2.5;
  const std::vector<pid_t> pids = spawn_sims(sim, vehicles, domain, run);
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  std::vector<double> created_ms, matched_ms, first_ms, age_ms, thousand_ms;
  int timeouts = 0;
  for (int r = 0; r < rounds; ++r) {
    DdsOptions o;
    o.domain = domain;
    o.vehicle_id = "v1";
    o.state_history = history;
    const auto t0 = Clock::now();
    RemoteVehicle client(o);
    const auto ms_since_t0 = [&] { return 1e3 * std::chrono::duration<double>(Clock::now() - t0).count(); };
    created_ms.push_back(ms_since_t0());
    const auto deadline = t0 + std::chrono::seconds(2);
    bool have_first = false, matched = false;
    while (Clock::now() < deadline) {
      client.keep_discovering();
      if (!matched && client.state_writer_matched()) {
        matched_ms.push_back(ms_since_t0());
        matched = true;
      }
      if (!have_first) {
        if (client.first()) {
          first_ms.push_back(ms_since_t0());
          // What sightline-echo prints first: history, the oldest; live, the newest of the first
          // burst (it takes samples while they come less than 300 us apart, as the echo does).
          for (std::uint64_t n = client.received(), i = 0; !history && i < 64; ++i) {
            std::this_thread::sleep_for(std::chrono::microseconds(300));
            if (client.received() == n) break;
            n = client.received();
          }
          const std::optional<Sample> s = history ? client.first() : client.latest();
          age_ms.push_back(double(realtime_ns() - s->stamp_ns) / 1e6);
          have_first = true;
        }
      }
      if (client.received() >= 1000) {
        thousand_ms.push_back(ms_since_t0());
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (client.received() < 1000) ++timeouts;
    if (std::getenv("SIGHTLINE_BENCH_VERBOSE"))
      std::printf("  round %d: participant %.1f matched %.1f first %.1f ms\n", r, created_ms.back(),
                  matched ? matched_ms.back() : -1.0, have_first ? first_ms.back() : -1.0);
  }
  const int failed = reap(pids);
  const Stats c = stats_of(created_ms), m = stats_of(matched_ms), f = stats_of(first_ms), a = stats_of(age_ms),
              k = stats_of(thousand_ms);
  // (Stats holds whatever unit it was given: milliseconds here.)
  std::printf("late joiner, %2d sims%s %d rounds, median/max [ms]: participant %.1f/%.1f, a writer matched "
              "%.1f/%.1f, first sample of v1 %.1f/%.1f (its age %.1f/%.1f), 1000 samples %.1f/%.1f; %d rounds short "
              "of 1000 in 2 s; sims failed %d\n",
              vehicles, history ? ", history" : "", rounds, c.median_us, c.max_us, m.median_us, m.max_us, f.median_us,
              f.max_us, a.median_us, a.max_us, k.median_us, k.max_us, timeouts, failed);
  std::fflush(stdout);
}

// Cyclone's ddsperf ping/pong round trip at 1 kHz; the median of its per-second reports.
void ddsperf(int domain, double seconds) {
  if (std::system("command -v ddsperf > /dev/null 2>&1") != 0) {
    std::printf("ddsperf                not installed (apt-get install cyclonedds-tools); skipped\n");
    return;
  }
  const std::string secs = std::to_string(int(seconds + 1.5)), dom = std::to_string(domain);
  const std::string pong = "ddsperf -D " + std::to_string(int(seconds + 3)) + " -i " + dom + " pong > /dev/null 2>&1 &";
  const std::string ping = "ddsperf -D " + secs + " -i " + dom + " ping 1000Hz 2>&1";
  std::system(pong.c_str());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  FILE* p = popen(ping.c_str(), "r");
  if (!p) return;
  std::vector<double> medians, p99s;
  std::array<char, 512> line{};
  while (std::fgets(line.data(), int(line.size()), p)) {
    const char* m = std::strstr(line.data(), " 50% ");
    const char* q = std::strstr(line.data(), " 99% ");
    if (m && q) {
      medians.push_back(std::atof(m + 5));
      p99s.push_back(std::atof(q + 5));
    }
  }
  pclose(p);
  if (medians.size() > 1) medians.erase(medians.begin()), p99s.erase(p99s.begin());  // the first second warms up
  const Stats m = stats_of(medians), q = stats_of(p99s);
  std::printf("ddsperf round trip     %7zu reports  median %6.1f us  p99 %7.1f us  (Cyclone DDS 1 kHz ping/pong, "
              "UDP loopback; one way is about half)\n",
              m.n, m.median_us, q.median_us);
  std::fflush(stdout);
}

// Runs a real-time Runner for `seconds`, sampling Sample::lateness_p99 (last 1024 steps)
// every 0.5 s; returns the largest value seen after the first second.
double lateness_run(bool with_dds, int domain, double seconds) {
  Runner runner(bench_scenario(seconds), RunnerOptions{});
  std::unique_ptr<RemoteVehicle> sub;
  std::unique_ptr<SimBridge> bridge;
  if (with_dds) {
    DdsOptions o;
    o.domain = domain;
    o.vehicle_id = "bench-lateness";
    sub = std::make_unique<RemoteVehicle>(o);
    bridge = std::make_unique<SimBridge>(runner, o);
  }
  runner.start();
  double worst = 0;
  SampleRing::Cursor latest = runner.samples().cursor(true);
  std::vector<Sample> batch;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  const auto warm = Clock::now() + std::chrono::seconds(1);
  while (Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    batch.clear();
    runner.samples().read(latest, batch);
    if (!batch.empty() && Clock::now() > warm) worst = std::max(worst, batch.back().lateness_p99);
  }
  runner.stop();
  if (bridge) bridge->finish();
  return worst;
}

std::string default_sim_path(const char* argv0) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::canonical("/proc/self/exe", ec);
  const std::filesystem::path dir = ec ? std::filesystem::path(argv0).parent_path() : self.parent_path();
  return (dir / "sightline-sim").string();
}

// A fresh keystore from scripts/keystore.sh (openssl) in a temporary directory; its path.
std::string make_keystore() {
  char dir[] = "/tmp/sightline-bench-keystore-XXXXXX";
  if (!mkdtemp(dir)) throw std::runtime_error("cannot make a temporary directory for the keystore");
  const std::string cmd = std::string("bash '") + SIGHTLINE_SOURCE_DIR + "/scripts/keystore.sh' '" + dir + "' > /dev/null";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("scripts/keystore.sh failed: " + cmd);
  return dir;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10;
  int domain = 42, vehicles = 10, late_rounds = 8;
  std::string sim = default_sim_path(argv[0]);
  std::vector<std::string> what;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (!std::strcmp(argv[i], "--seconds") && has_value) seconds = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--domain") && has_value) domain = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--vehicles") && has_value) vehicles = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--rounds") && has_value) late_rounds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--sim") && has_value) sim = argv[++i];
    else if (!std::strcmp(argv[i], "--qos") && has_value) g_qos = argv[++i];
    else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf("usage: %s [--seconds S=10] [--domain N=42] [--vehicles N=10] [--rounds N=8] [--sim PATH] [--qos FILE] "
                  "[latency|shm|secured|fleet|late|ddsperf|lateness|all]...\n",
                  argv[0]);
      return 0;
    } else what.push_back(argv[i]);
  }
  if (what.empty()) what.push_back("all");
  if (seconds <= 0 || vehicles < 1 || late_rounds < 1 || domain < 0 || domain > 227) {
    std::fprintf(stderr, "dds_latency_bench: --seconds must be > 0, --vehicles and --rounds >= 1, --domain in [0, 227]\n");
    return 2;
  }
  const auto wants = [&](const char* w) { return std::find(what.begin(), what.end(), w) != what.end() || what[0] == "all"; };
  try {
    std::printf("dds_latency_bench: %.0f s per row, 1 kHz, reliable; latency = subscriber callback - stamp_ns\n", seconds);
    if (wants("latency") || wants("secured")) {
      latency("step -> sub, SHM", "sightline_participant", domain, seconds);
      latency("step -> sub, UDPv4", "sightline_participant_udp", domain + 1, seconds);
    }
    if (wants("latency")) latency("SHM, publisher spins", "sightline_participant", domain, seconds, true);
    if (wants("latency") || wants("secured")) {
      // DDS Security (encrypted data, discovery and liveliness): the same rows, in the same run.
      const std::string keystore = make_keystore();
      const Enclaves enclaves{keystore + "/enclaves/sim", keystore + "/enclaves/observer"};
      latency("SHM, secured", "sightline_participant", domain + 6, seconds, false, enclaves);
      latency("UDPv4, secured", "sightline_participant_udp", domain + 7, seconds, false, enclaves);
      std::filesystem::remove_all(keystore);
    }
    if (std::find(what.begin(), what.end(), "shm") != what.end()) {
      latency("step -> sub, SHM", "sightline_participant", domain, seconds);
      latency("SHM, publisher spins", "sightline_participant", domain, seconds, true);
    }
    if (wants("ddsperf")) ddsperf(domain + 2, seconds);
    if (wants("fleet")) fleet(sim, vehicles, domain + 3, seconds);
    if (wants("late")) {
      for (const int n : {3, 10}) {
        late_joiner(sim, n, domain + 5, late_rounds, false);
        late_joiner(sim, n, domain + 5, late_rounds, true);
      }
    }
    if (wants("lateness")) {
      const double off = lateness_run(false, domain + 4, seconds);
      const double on = lateness_run(true, domain + 4, seconds);
      std::printf("step lateness p99 (worst 1024-step window): DDS off %.1f us, DDS on %.1f us\n", off * 1e6, on * 1e6);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_latency_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
