#include "dds/sim_bridge.hpp"

#include <sys/prctl.h>

#include <algorithm>
#include <atomic>
#include <deque>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fmt/format.h>

#include "dds/convert.hpp"
#include "dds/participant.hpp"

namespace sightline::net {

// Threads:
//   publisher thread (ours) - the only reader of `cursor_`, the only user of state_writer_ until
//                             it is joined;
//   Fast DDS listener thread(s) - on_data_available: decode, validate, Runner::submit, ack.
//                             command_mutex_ serializes them (and guards recent_).
struct SimBridge::Impl : fdds::DataReaderListener {
  Impl(const SampleRing& samples, Runner* runner, const DdsOptions& options)
      : ring_(samples), runner_(runner), opts_(options), part_(options, "sim") {
    if (opts_.publish_every == 0) opts_.publish_every = 1;
    state_writer_ = part_.writer(part_.state_topic, "sightline_state_writer");
    ack_writer_ = part_.writer(part_.ack_topic, "sightline_ack_writer");
    command_reader_ = part_.reader(part_.command_topic, "sightline_command_reader", this,
                                   fdds::StatusMask::data_available());
    cursor_ = ring_.cursor(false);  // from the oldest sample held: sample 0 of a fresh Runner
    publisher_ = std::thread([this] { publish_loop(); });
  }

  ~Impl() override {
    stop_.store(true, std::memory_order_release);
    if (publisher_.joinable()) publisher_.join();
    part_.delete_endpoints();  // no listener call after this returns
  }

  void finish() {
    finishing_.store(true, std::memory_order_release);
    if (publisher_.joinable()) publisher_.join();
    // Reliable subscribers get everything before the writer goes away.
    state_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  }

  void publish_loop() {
    prctl(PR_SET_TIMERSLACK, 10000UL);  // 10 us: sleeps of publish_poll stay close to it
    std::vector<Sample> batch;
    batch.reserve(kBatch);
    wire::VehicleState msg;
    msg.vehicle_id(opts_.vehicle_id);
    for (;;) {
      const bool finishing = finishing_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_acquire)) break;
      batch.clear();
      const std::size_t n = ring_.read(cursor_, batch, kBatch);
      for (const Sample& s : batch) {
        if (s.seq % opts_.publish_every != 0) continue;
        to_wire(s, msg);
        if (state_writer_->write(&msg))
          published_.fetch_add(1, std::memory_order_relaxed);
        else
          write_failed_.fetch_add(1, std::memory_order_relaxed);
      }
      lost_.store(cursor_.lost + write_failed_.load(std::memory_order_relaxed), std::memory_order_relaxed);
      if (n == 0) {
        if (finishing) break;  // everything written before finish() has been published
        std::this_thread::sleep_for(opts_.publish_poll);
      }
    }
  }

  // --- commands ------------------------------------------------------------------------------
  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard lock(command_mutex_);
    wire::Command cmd;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&cmd, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      handle(cmd);
    }
  }

  void handle(const wire::Command& cmd) {
    // A retransmission (the sender did not see our ack yet): answer again, apply once.
    for (const auto& [id, ack] : recent_) {
      if (id == cmd.command_id()) {
        ack_writer_->write(const_cast<wire::CommandAck*>(&ack));
        return;
      }
    }
    wire::CommandAck ack;
    ack.command_id(cmd.command_id());
    ack.vehicle_id(opts_.vehicle_id);
    const CommandAck result = decide(cmd);
    ack.accepted(result.accepted);
    ack.reason(result.reason);
    (result.accepted ? accepted_ : refused_).fetch_add(1, std::memory_order_relaxed);
    recent_.emplace_back(cmd.command_id(), ack);
    if (recent_.size() > kRecent) recent_.pop_front();
    ack_writer_->write(&ack);
  }

  CommandAck decide(const wire::Command& cmd) {
    CommandAck ack{cmd.command_id(), false, {}};
    if (cmd.target_vehicle() != opts_.vehicle_id) {
      ack.reason = fmt::format("unknown vehicle '{}' (this sim is '{}')", cmd.target_vehicle(), opts_.vehicle_id);
      return ack;
    }
    if (!opts_.allow_remote_commands) {
      ack.reason = "remote commands are disabled (start the sim with --allow-remote-commands)";
      return ack;
    }
    if (!runner_) {
      ack.reason = "this sim runs in batch mode and takes no commands (use --realtime)";
      return ack;
    }
    std::string problem;
    std::optional<CommandBody> body = from_wire(cmd, &problem);
    if (!body) {
      ack.reason = std::move(problem);
      return ack;
    }
    // Runner::submit runs command_problem (finite, >= 0, k dt <= 0.5, ranges) and queues.
    return runner_->submit(Command{cmd.command_id(), std::move(*body)});
  }

  BridgeStats stats() const {
    BridgeStats s;
    s.published = published_.load(std::memory_order_relaxed);
    s.lost = lost_.load(std::memory_order_relaxed);
    s.commands_accepted = accepted_.load(std::memory_order_relaxed);
    s.commands_refused = refused_.load(std::memory_order_relaxed);
    return s;
  }

  static constexpr std::size_t kBatch = 256;
  static constexpr std::size_t kRecent = 256;

  const SampleRing& ring_;
  Runner* runner_;
  DdsOptions opts_;
  Participant part_;
  fdds::DataWriter* state_writer_ = nullptr;
  fdds::DataWriter* ack_writer_ = nullptr;
  fdds::DataReader* command_reader_ = nullptr;

  SampleRing::Cursor cursor_;  // publisher thread
  std::thread publisher_;
  std::atomic<bool> stop_{false}, finishing_{false};
  std::atomic<std::uint64_t> published_{0}, lost_{0}, write_failed_{0};

  std::mutex command_mutex_;
  std::deque<std::pair<std::uint64_t, wire::CommandAck>> recent_;  // guarded by command_mutex_
  std::atomic<std::uint64_t> accepted_{0}, refused_{0};
};

SimBridge::SimBridge(const SampleRing& samples, Runner* runner, const DdsOptions& options)
    : impl_(std::make_unique<Impl>(samples, runner, options)) {}

SimBridge::~SimBridge() = default;

void SimBridge::finish() { impl_->finish(); }

BridgeStats SimBridge::stats() const { return impl_->stats(); }

}  // namespace sightline::net
