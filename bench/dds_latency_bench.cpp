// dds_latency_bench: DDS figures of DESIGN.md Sec. 4, measured, not asserted.
//   latency  - from the sim-side push of a step's Sample into the SampleRing (what the sim thread
//              does after each step) to a subscriber's on_data_available, at 1 kHz, over shared
//              memory (default profile) and over UDPv4 (sightline_participant_udp); median, p99,
//              max and losses. Publisher and subscriber are separate participants in this process
//              with intra-process delivery off (dds/sightline_qos.xml), so samples cross the
//              transport exactly as between processes, and both ends read one steady_clock.
//   lateness - p99 of the real-time Runner's step start vs its deadline (Sample::lateness_p99), with DDS
//              off and with DDS on (SimBridge + a reliable subscriber) over the same duration.
// Usage: dds_latency_bench [--seconds S] [--domain N] [--poll-us US] [latency|lateness|all]
//   --poll-us: DdsOptions::publish_poll for the latency runs: the longest the event-driven
//              publisher sleeps with nothing new (default: the DdsOptions default)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "core/runner.hpp"
#include "dds/participant.hpp"
#include "dds/remote_vehicle.hpp"
#include "dds/sim_bridge.hpp"
#include "sightline.h"

namespace {

using namespace sightline;
using namespace sightline::net;
using Clock = std::chrono::steady_clock;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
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

// Records the arrival time of every sample, indexed by seq.
struct ArrivalListener : fdds::DataReaderListener {
  explicit ArrivalListener(std::size_t n) : arrival(n) {
    for (auto& a : arrival) a.store(0, std::memory_order_relaxed);
  }
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo info;
    while (r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      const std::int64_t t = now_ns();
      if (info.valid_data && msg.seq() < arrival.size()) arrival[msg.seq()].store(t, std::memory_order_relaxed);
    }
  }
  std::vector<std::atomic<std::int64_t>> arrival;
  sightline::wire::VehicleState msg;
};

long g_poll_us = long(sightline::net::DdsOptions{}.publish_poll.count());

void latency(const char* label, const std::string& profile, int domain, double seconds) {
  const std::size_t steps = std::size_t(seconds * 1000);
  DdsOptions o;
  o.domain = domain;
  o.vehicle_id = "bench";
  o.participant_profile = profile;
  o.publish_poll = std::chrono::microseconds(g_poll_us);
  SampleRing ring(1 << 16);
  std::vector<std::int64_t> pushed(steps + 1, 0);

  Participant sub(o, "bench-sub");
  ArrivalListener listener(steps + 1);
  fdds::DataReader* reader = sub.reader(sub.state_topic, "sightline_state_reader", &listener,
                                        fdds::StatusMask::data_available());
  (void)reader;
  SimBridge bridge(ring, o);
  // Warm-up: wait (bounded) for the match by sending a sample that is not measured.
  Sample s;
  s.seq = steps;  // warm-up samples use the slot after the measured range
  const auto t0 = Clock::now();
  while (listener.arrival[steps].load() == 0 && Clock::now() - t0 < std::chrono::seconds(10)) {
    ring.push(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // 1 kHz "sim thread": push step n at start + n ms, note when.
  auto next = Clock::now();
  for (std::size_t n = 0; n < steps; ++n) {
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
    s.seq = n;
    s.t = 0.001 * double(n);
    pushed[n] = now_ns();
    ring.push(s);
  }
  ring.flush();
  bridge.finish();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::vector<double> lat;
  std::size_t lost = 0;
  for (std::size_t n = 0; n < steps; ++n) {
    const std::int64_t a = listener.arrival[n].load();
    if (a == 0) {
      ++lost;
      continue;
    }
    lat.push_back(double(a - pushed[n]) / 1000.0);
  }
  const Stats st = stats_of(lat);
  std::printf("latency %-4s poll %3ld us, 1 kHz %5zu samples: median %7.1f us  p99 %7.1f us  max %8.1f us  lost %zu\n", label,
              g_poll_us, st.n, st.median_us, st.p99_us, st.max_us, lost);
}

// Runs a real-time Runner for `seconds`, sampling Sample::lateness_p99 (last 1024 steps)
// every 0.5 s; returns the largest value seen after the first second.
double lateness_run(bool with_dds, int domain, double seconds) {
  Runner runner(load_scenario("orbit"), RunnerOptions{});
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
  if (bridge) {
    bridge->finish();
    std::printf("lateness run with DDS: published %llu, lost %llu, subscriber received %llu\n",
                (unsigned long long)bridge->stats().published, (unsigned long long)bridge->stats().lost,
                (unsigned long long)sub->received());
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 3;
  int domain = 42;
  std::string what = "all";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--domain") && i + 1 < argc) domain = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--poll-us") && i + 1 < argc) g_poll_us = std::atol(argv[++i]);
    else what = argv[i];
  }
  try {
    if (what == "all" || what == "latency") {
      latency("shm", "sightline_participant", domain, seconds);
      latency("udp", "sightline_participant_udp", domain + 1, seconds);
    }
    if (what == "all" || what == "lateness") {
      const double off = lateness_run(false, domain + 2, seconds);
      const double on = lateness_run(true, domain + 2, seconds);
      std::printf("step lateness p99 (worst 1024-step window): DDS off %.1f us, DDS on %.1f us\n", off * 1e6, on * 1e6);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_latency_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
