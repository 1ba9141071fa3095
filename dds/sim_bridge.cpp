#include "dds/sim_bridge.hpp"

#include <pthread.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <deque>
#include <mutex>
#include <iostream>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fmt/format.h>

#include "dds/arrival_predictor.hpp"
#include "dds/convert.hpp"
#include "dds/participant.hpp"

namespace sightline::net {

// Threads:
//   publisher thread (ours) - the only reader of `cursor_`, the only user of state_writer_ until
//                             it is joined; writes the acks of commands the sim thread applied;
//   Fast DDS listener thread(s) - on_data_available: decode, validate, Session::submit, and the
//                             ack of an immediate refusal.
// command_mutex_ serializes both (and guards recent_).
struct SimBridge::Impl : fdds::DataReaderListener {
  static constexpr int kOrigin = 1;  // our submissions (Session::submit's origin)

  // A state reader that matches is sent our current state again (as an Update: the same state
  // as the sample before it) if no new sample follows within kResendAfterQuiet, so a client
  // without history sees a paused sim too.
  struct StateWriterListener : fdds::DataWriterListener {
    Impl* impl;
    explicit StateWriterListener(Impl* i) : impl(i) {}
    void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
      if (s.current_count_change < 0) {  // how far the stream was then: a reader that left before its end missed some
        std::lock_guard lock(impl->left_mutex_);
        impl->left_at_.push_back(impl->published_.load(std::memory_order_relaxed));
      }
      if (s.current_count_change <= 0) return;
      {
        std::lock_guard lock(impl->discovery_mutex_);
        impl->matched_.insert(eprosima::fastrtps::rtps::iHandle2GUID(s.last_subscription_handle).guidPrefix);
      }
      impl->reader_joined_.store(true, std::memory_order_release);
      impl->ring_.wake_readers();
    }
  };

  // Hears the recorders on the domain (participants whose user data is kRecorderUserData and
  // our vehicle id, or no id: every vehicle), for the batch start's hold.
  struct DiscoveryListener : ParticipantListener {
    Impl* impl;
    explicit DiscoveryListener(Impl* i) : impl(i) {}
    void on_participant_discovery(fdds::DomainParticipant*,
                                  eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
      using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
      const auto& data = info.info.m_userData.data_vec();
      const std::string tag(data.begin(), data.end());
      if (!tag.starts_with(kRecorderUserData)) return;
      const std::string follows = tag.substr(kRecorderUserData.size());
      if (!follows.empty() && follows != impl->opts_.vehicle_id) return;
      std::lock_guard lock(impl->discovery_mutex_);
      if (info.status == Info::DISCOVERED_PARTICIPANT)
        impl->recorders_.insert(info.info.m_guid.guidPrefix);
      else if (info.status == Info::REMOVED_PARTICIPANT || info.status == Info::DROPPED_PARTICIPANT)
        impl->recorders_.erase(info.info.m_guid.guidPrefix);
    }
  };

  Impl(SampleRing& ring, Session* session, const DdsOptions& options)
      : ring_(ring), session_(session), opts_(options), lossless_(session && !session->realtime()),
        created_(std::chrono::steady_clock::now()), discovery_listener_(this), part_(options, "sim", &discovery_listener_) {
    if (opts_.publish_every == 0) throw std::runtime_error("publish_every must be at least 1");
    if (opts_.vehicle_id.size() > kMaxWireString)
      throw std::runtime_error(fmt::format("vehicle id longer than {} characters", kMaxWireString));
    // Before any writer exists: a client following this vehicle matches only our writers.
    fdds::PublisherQos pub_qos = part_.publisher->get_qos();
    pub_qos.partition().push_back("");  // the default partition: every other reader
    pub_qos.partition().push_back(vehicle_partition(opts_.vehicle_id).c_str());
    if (part_.publisher->set_qos(pub_qos) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("DDS: cannot set the sim's publisher partition");
    state_writer_ = part_.writer(part_.state_topic, lossless_ ? "sightline_state_writer_batch" : "sightline_state_writer",
                                 &state_writer_listener_, fdds::StatusMask::publication_matched());
    ack_writer_ = part_.writer(part_.ack_topic, "sightline_ack_writer");
    command_reader_ = part_.reader(part_.command_topic, "sightline_command_reader", this,
                                   fdds::StatusMask::data_available());
    // From the oldest sample held: sample 0 of a fresh Session.
    cursor_ = lossless_ ? ring_.lossless_cursor() : ring_.cursor(false);
    publisher_ = std::thread([this] { publish_loop(); });
  }

  ~Impl() override {
    stop_.store(true, std::memory_order_release);
    ring_.wake_readers();
    if (publisher_.joinable()) publisher_.join();
    ring_.release(cursor_);
    part_.delete_endpoints();  // no listener call after this returns
  }

  bool wait_for_readers(int count, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      fdds::PublicationMatchedStatus st;
      state_writer_->get_publication_matched_status(st);
      if (st.current_count >= count) return true;
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  void finish() {
    finishing_.store(true, std::memory_order_release);
    ring_.wake_readers();
    if (publisher_.joinable()) publisher_.join();
    ring_.release(cursor_);
    // Reliable subscribers get everything before the writer goes away.
    const ReturnCode_t acked =
        state_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(lossless_ ? 10 : 2, 0));
    // Batch promises every sample to every reader that was there: a reader that has not
    // acknowledged them all by now (a lossy link, a stalled reader) makes the run fail loudly.
    if (lossless_ && acked != ReturnCode_t::RETCODE_OK) {
      fdds::PublicationMatchedStatus st;
      state_writer_->get_publication_matched_status(st);
      if (st.current_count > 0) unacknowledged_.store(true, std::memory_order_relaxed);
    }
  }

  // Batch: a full writer history (KEEP_ALL) makes write() wait for the readers' acks; retry
  // while someone is matched, so a reliable reader gets every sample.
  bool write_state(wire::VehicleState& msg) {
    for (;;) {
      // (write(void*) answers a bool; this overload tells a timeout from an error.)
      const ReturnCode_t rc = state_writer_->write(&msg, fdds::HANDLE_NIL);
      if (rc == ReturnCode_t::RETCODE_OK) return true;
      if (!lossless_ || stop_.load(std::memory_order_acquire)) return false;
      fdds::PublicationMatchedStatus st;
      state_writer_->get_publication_matched_status(st);
      if (st.current_count == 0) return false;
    }
  }

  // True once every recorder heard of has a reader matched with our state writer.
  bool recorders_matched() {
    std::lock_guard lock(discovery_mutex_);
    return std::all_of(recorders_.begin(), recorders_.end(), [&](const auto& p) { return matched_.count(p) > 0; });
  }

  // Batch: a reader that was running when this sim started gets every sample. The first write
  // waits kBatchDiscoveryGrace (two of every participant's announcement periods: each running
  // participant is heard of by then, on a loaded machine too), then for each recorder heard of
  // to match (a condition, up to kRecorderMatchTimeout more: a recorder that matches later
  // says so itself). Meanwhile the sim thread steps into the ring; the cost is the grace, in
  // wall time only (docs/dds.md). finish() does not cut it short: a run shorter than the grace
  // is held all the same.
  void hold_for_discovery() {
    const auto grace_end = created_ + kBatchDiscoveryGrace, give_up = grace_end + kRecorderMatchTimeout;
    for (;;) {
      if (stop_.load(std::memory_order_acquire)) return;
      const auto now = std::chrono::steady_clock::now();
      if (now >= grace_end && recorders_matched()) return;
      if (now >= give_up) {
        std::lock_guard lock(discovery_mutex_);
        std::cerr << fmt::format("warning: {} recorder(s) heard of did not match sightline/state within {} s; "
                                 "publishing without them\n",
                                 std::count_if(recorders_.begin(), recorders_.end(),
                                               [&](const auto& p) { return matched_.count(p) == 0; }),
                                 std::chrono::duration<double>(kBatchDiscoveryGrace + kRecorderMatchTimeout).count());
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  void publish_loop() {
    prctl(PR_SET_TIMERSLACK, 1000UL);  // 1 us: the wake-up after a push is not delayed by slack
    pthread_setname_np(pthread_self(), "sl-publisher");  // for top -H, perf, gdb
    // A sample written before its reader matched would reach it only through the durability
    // history; holding the first write until the readers are there makes "every sample" hold.
    while (opts_.hold_for_readers > 0 && !stop_.load(std::memory_order_acquire) &&
           !finishing_.load(std::memory_order_acquire) &&
           !wait_for_readers(opts_.hold_for_readers, std::chrono::milliseconds(50))) {
    }
    if (lossless_) hold_for_discovery();
    std::vector<Sample> batch;
    batch.reserve(kBatch);
    wire::VehicleState msg;  // the last sample written (sent again to a reader that joins)
    msg.vehicle_id(opts_.vehicle_id);
    bool have_msg = false, join_pending = false;
    auto last_write = std::chrono::steady_clock::now();
    for (;;) {
      const bool finishing = finishing_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_acquire)) break;
      batch.clear();
      const std::size_t n = ring_.read(cursor_, batch, kBatch);
      if (n > 0) predictor_.arrived(ArrivalPredictor::Clock::now());
      bool wrote = false;
      for (const Sample& s : batch) {
        // Every status change is published; of the steps, every publish_every-th.
        if (s.kind == SampleKind::Step && s.seq % opts_.publish_every != 0) continue;
        to_wire(s, msg);
        wrote = true;
        if (write_state(msg))
          published_.fetch_add(1, std::memory_order_relaxed);
        else
          write_failed_.fetch_add(1, std::memory_order_relaxed);
      }
      const auto now = std::chrono::steady_clock::now();
      if (wrote) {
        have_msg = true;
        last_write = now;
        join_pending = false;  // a fresh sample reaches the new reader anyway
      }
      if (reader_joined_.exchange(false, std::memory_order_acq_rel)) join_pending = true;
      bool resent = false;
      // Only once the stream has been quiet for a while (a paused sim): a sample written at the
      // instant of matching usually precedes the reader's own match, is dropped and repaired,
      // and every live sample after it would wait for that repair (~65 ms measured).
      if (join_pending && have_msg && now - last_write >= kResendAfterQuiet) {
        const wire::SampleKind kind = msg.kind();
        msg.kind(wire::SampleKind::SAMPLE_UPDATE);
        resent = write_state(msg);
        if (resent) resent_.fetch_add(1, std::memory_order_relaxed);
        msg.kind(kind);
        join_pending = false;
      }
      lost_.store(cursor_.lost + write_failed_.load(std::memory_order_relaxed), std::memory_order_relaxed);
      const bool acked = answer_applied();
      if (n == 0 && !acked && !resent) {
        if (finishing) break;  // everything written before finish() has been published
        wait_for_next_push();
      }
    }
    answer_applied();
    timespec cpu{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
    publisher_cpu_ns_.store(std::uint64_t(cpu.tv_sec) * 1'000'000'000u + std::uint64_t(cpu.tv_nsec),
                            std::memory_order_relaxed);
  }

  // Event-driven: the sim thread's next push wakes us; publish_poll only bounds the sleep (for
  // the acks of commands refused without a new sample, and for stop). In real time, when the
  // step period is known, we sleep only until just before the next push is due and spin
  // across it, which takes the futex wake-up off the step -> subscriber path.
  void wait_for_next_push() {
    if (!lossless_ && opts_.spin_for_push) {
      if (const std::optional<ArrivalPredictor::Window> w = predictor_.next_window()) {
        const auto now = ArrivalPredictor::Clock::now();
        if (now < w->begin) {
          // Sleep until the window opens; back to the loop either way (a push, stop/finish,
          // or the window), which comes here again and spins once inside the window.
          ring_.wait_for_new(cursor_, std::chrono::duration_cast<std::chrono::microseconds>(w->begin - now));
          return;
        }
        if (now < w->end) {
          ring_.spin_for_new(cursor_, w->end);
          return;
        }
      }
    }
    ring_.wait_for_new(cursor_, opts_.publish_poll);
  }

  // Acks for the commands the sim thread has applied or refused since the last call.
  bool answer_applied() {
    if (!session_) return false;
    std::vector<CommandAck> acks = session_->take_acks(kOrigin);
    if (acks.empty()) return false;
    std::lock_guard lock(command_mutex_);
    for (const CommandAck& a : acks) answer(a);
    return true;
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

  // command_mutex_ held.
  void handle(const wire::Command& cmd) {
    // A retransmission (the sender did not see our ack yet): answer again, apply once. A command
    // still waiting for the sim thread is answered when it is applied.
    for (const auto& [id, ack] : recent_) {
      if (id == cmd.command_id()) {
        if (ack) ack_writer_->write(const_cast<wire::CommandAck*>(&*ack));
        return;
      }
    }
    recent_.emplace_back(cmd.command_id(), std::nullopt);
    if (recent_.size() > kRecent) recent_.pop_front();
    if (std::optional<CommandAck> refusal = decide(cmd)) answer(*refusal);
  }

  // command_mutex_ held. Writes the ack and remembers it for retransmissions.
  void answer(const CommandAck& a) {
    wire::CommandAck ack;
    ack.command_id(a.id);
    ack.vehicle_id(opts_.vehicle_id);
    ack.accepted(a.accepted);
    ack.reason(clip_for_wire(a.reason));  // a longer string would be dropped by the receiver
    (a.accepted ? accepted_ : refused_).fetch_add(1, std::memory_order_relaxed);
    for (auto& [id, stored] : recent_)
      if (id == a.id) stored = ack;
    ack_writer_->write(&ack);
  }

  // An immediate refusal, or nullopt: submitted, the ack comes once the sim thread applied it.
  std::optional<CommandAck> decide(const wire::Command& cmd) {
    CommandAck ack{cmd.command_id(), false, {}};
    if (cmd.target_vehicle() != opts_.vehicle_id) {
      ack.reason = fmt::format("unknown vehicle '{}' (this sim is '{}')", cmd.target_vehicle(), opts_.vehicle_id);
      return ack;
    }
    if (!opts_.allow_remote_commands) {
      ack.reason = "remote commands are disabled (start the sim with --allow-remote-commands)";
      return ack;
    }
    if (!session_) {
      ack.reason = "this publisher has no simulation to command";
      return ack;
    }
    if (!session_->realtime()) {
      ack.reason = "this sim runs in batch mode and takes no commands (use --realtime)";
      return ack;
    }
    std::string problem;
    std::optional<CommandBody> body = from_wire(cmd, &problem);
    if (!body) {
      ack.reason = std::move(problem);
      return ack;
    }
    // Session::submit runs command_problem (finite, >= 0, k dt <= 0.5, ranges) and queues.
    return session_->submit(Command{cmd.command_id(), std::move(*body)}, kOrigin);
  }

  BridgeStats stats() const {
    BridgeStats s;
    s.published = published_.load(std::memory_order_relaxed);
    s.lost = lost_.load(std::memory_order_relaxed);
    s.resent = resent_.load(std::memory_order_relaxed);
    s.commands_accepted = accepted_.load(std::memory_order_relaxed);
    s.commands_refused = refused_.load(std::memory_order_relaxed);
    s.publisher_cpu_seconds = 1e-9 * double(publisher_cpu_ns_.load(std::memory_order_relaxed));
    s.unacknowledged = unacknowledged_.load(std::memory_order_relaxed);
    {
      std::lock_guard lock(left_mutex_);
      s.readers_left_early = std::size_t(std::count_if(left_at_.begin(), left_at_.end(),
                                                       [&](std::uint64_t at) { return at < s.published; }));
    }
    return s;
  }

  static constexpr std::size_t kBatch = 256;
  static constexpr std::chrono::milliseconds kResendAfterQuiet{20};
  static constexpr std::size_t kRecent = 256;

  // Batch start (hold_for_discovery): the wait for readers that were there before us.
  static constexpr std::chrono::milliseconds kBatchDiscoveryGrace{500};
  static constexpr std::chrono::seconds kRecorderMatchTimeout{10};

  SampleRing& ring_;
  Session* session_;  // null: publish-only (tests); only its thread-safe members are used
  DdsOptions opts_;
  const bool lossless_;
  const std::chrono::steady_clock::time_point created_;
  std::mutex discovery_mutex_;  // guards recorders_ and matched_ (Fast DDS threads, the publisher)
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> recorders_, matched_;
  DiscoveryListener discovery_listener_;  // before part_: the participant calls it from its start
  Participant part_;
  fdds::DataWriter* state_writer_ = nullptr;
  fdds::DataWriter* ack_writer_ = nullptr;
  fdds::DataReader* command_reader_ = nullptr;

  SampleRing::Cursor cursor_;  // publisher thread
  ArrivalPredictor predictor_;  // publisher thread
  std::thread publisher_;
  std::atomic<bool> stop_{false}, finishing_{false};
  std::atomic<bool> reader_joined_{false};  // set by the writer listener, taken by the publisher
  StateWriterListener state_writer_listener_{this};
  std::atomic<std::uint64_t> published_{0}, lost_{0}, write_failed_{0}, resent_{0};
  std::atomic<std::uint64_t> publisher_cpu_ns_{0};  // set when the publisher thread ends
  std::atomic<bool> unacknowledged_{false};          // set by finish()
  mutable std::mutex left_mutex_;
  std::vector<std::uint64_t> left_at_;  // guarded by left_mutex_: published_ when a state reader unmatched

  std::mutex command_mutex_;
  // Ids seen lately and their ack (nullopt: submitted, not yet applied); guarded by command_mutex_.
  std::deque<std::pair<std::uint64_t, std::optional<wire::CommandAck>>> recent_;
  std::atomic<std::uint64_t> accepted_{0}, refused_{0};
};

SimBridge::SimBridge(Session& session, const DdsOptions& options)
    : impl_(std::make_unique<Impl>(session.samples(), &session, options)) {}

SimBridge::SimBridge(Runner& runner, const DdsOptions& options) : SimBridge(runner.session(), options) {}

SimBridge::SimBridge(SampleRing& samples, const DdsOptions& options)
    : impl_(std::make_unique<Impl>(samples, nullptr, options)) {}

SimBridge::~SimBridge() = default;

void SimBridge::finish() { impl_->finish(); }

bool SimBridge::wait_for_readers(int count, std::chrono::milliseconds timeout) {
  return impl_->wait_for_readers(count, timeout);
}

BridgeStats SimBridge::stats() const { return impl_->stats(); }

}  // namespace sightline::net
