#include "dds/remote_vehicle.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <unordered_set>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

#include "dds/convert.hpp"
#include "dds/participant.hpp"

namespace sightline::net {

// Threads: Fast DDS listener threads run the callbacks below; the owner's thread calls the
// public functions. state_mutex_ makes the state listener the ring's single writer even if
// Fast DDS calls it from two receive threads; ack_mutex_ guards the ack queue.
struct RemoteVehicle::Impl : fdds::DataWriterListener {
  // One listener per reader: a callback can run before create_datareader() has returned the
  // reader's pointer, so callbacks never compare it. The follow reader (in the followed
  // vehicle's partition) feeds the ring; the fleet reader (default partition) hears everyone.
  struct StateListener : fdds::DataReaderListener {
    Impl* impl;
    bool follow;  // the follow reader's listener, else the fleet reader's
    StateListener(Impl* i, bool f) : impl(i), follow(f) {}
    void on_data_available(fdds::DataReader* r) override { impl->on_state_data(r, follow); }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      (follow ? impl->follow_writers_ : impl->fleet_writers_).store(s.current_count, std::memory_order_relaxed);
      impl->notify_ack_waiters();
    }
  };
  struct AckListener : fdds::DataReaderListener {
    Impl* impl;
    explicit AckListener(Impl* i) : impl(i) {}
    void on_data_available(fdds::DataReader* r) override { impl->on_ack_data(r); }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      impl->ack_writers_.store(s.current_count, std::memory_order_relaxed);
      impl->notify_ack_waiters();
    }
  };

  explicit Impl(const DdsOptions& o) : opts_(o), ring_(1 << 16), followed_(o.vehicle_id) {
    std::random_device rd;
    id_base_ = (std::uint64_t(rd()) << 32 | rd()) & ~std::uint64_t(0xFFFFF);  // room for 2^20 ids
    if (id_base_ == 0) id_base_ = 1u << 20;
    next_id_ = id_base_;
    connect();
  }

  ~Impl() override { disconnect(); }

  void connect() {
    part_ = std::make_unique<Participant>(opts_, "client");
    connect_state_readers();
    ack_reader_ = part_->reader(part_->ack_topic, "sightline_ack_reader", &ack_listener_, kReaderMask);
    try {
      command_writer_ = part_->writer(part_->command_topic, "sightline_command_writer", this,
                                      fdds::StatusMask::publication_matched());
    } catch (const std::runtime_error&) {
      // DDS Security: an identity whose permissions do not grant publishing sightline/command
      // (the observer) reads state only; every command is refused here, and says why.
      if (!opts_.security) throw;
      command_writer_ = nullptr;
      no_commands_reason_ = fmt::format("this identity ({}, enclave {}) may not publish sightline/command: its "
                                        "permissions.p7s does not grant it", opts_.security->subject,
                                        opts_.security->dir);
    }
  }

  const char* state_profile() const {
    return opts_.state_history ? "sightline_state_reader_history" : "sightline_state_reader";
  }

  // Following one vehicle: a reader in its partition (only its sim's samples and history reach
  // us), plus a live fleet reader if asked for. Following all: the fleet reader feeds the ring.
  void connect_state_readers() {
    if (!opts_.vehicle_id.empty()) connect_follow_reader(opts_.vehicle_id);
    if (opts_.vehicle_id.empty() || opts_.watch_fleet)
      fleet_reader_ = part_->reader(part_->state_topic,
                                    opts_.vehicle_id.empty() ? state_profile() : "sightline_state_reader",
                                    &fleet_listener_, kReaderMask);
  }

  // A subscriber in `id`'s partition and the follow reader in it (owner's thread).
  void connect_follow_reader(const std::string& id) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    qos.partition().push_back(vehicle_partition(id).c_str());
    follow_subscriber_ = part_->participant->create_subscriber(qos);
    fdds::DataReaderQos rq;
    if (!follow_subscriber_ ||
        follow_subscriber_->get_datareader_qos_from_profile(state_profile(), rq) != ReturnCode_t::RETCODE_OK ||
        !(follow_reader_ = follow_subscriber_->create_datareader(part_->state_topic, rq, &follow_listener_,
                                                                 kReaderMask)))
      throw std::runtime_error("DDS: cannot create the sightline/state reader for vehicle '" + id + "'");
  }

  // Owner's thread; no listener of the follow reader runs after this returns.
  void disconnect_follow_reader() {
    if (!follow_subscriber_) return;
    abandon_.store(true, std::memory_order_release);  // a listener waiting for a lossless reader gives up
    follow_subscriber_->delete_contained_entities();
    part_->participant->delete_subscriber(follow_subscriber_);
    abandon_.store(false, std::memory_order_release);
    follow_subscriber_ = nullptr;
    follow_reader_ = nullptr;
    follow_writers_ = 0;
  }

  void disconnect() {
    if (!part_) return;
    disconnect_follow_reader();
    abandon_.store(true, std::memory_order_release);  // a listener waiting for a lossless reader gives up
    part_->delete_endpoints();  // no listener call after this
    abandon_.store(false, std::memory_order_release);
    part_.reset();
    fleet_reader_ = nullptr;
    fleet_writers_ = 0;
    ack_writers_ = 0;
    command_readers_ = 0;
  }

  bool state_writer_matched() const {
    return (opts_.vehicle_id.empty() ? fleet_writers_ : follow_writers_).load(std::memory_order_relaxed) > 0;
  }

  // Fast DDS 2.9 workaround (docs/dds.md, "Known issues"): a new participant occasionally never
  // learns some of a remote participant's endpoints. A fresh participant (new GUID) discovers
  // everything again. Samples already received stay in the ring.
  void rediscover() {
    disconnect();
    connect();
    connected_at_ = std::chrono::steady_clock::now();
  }

  void keep_discovering() {
    if (received_.load(std::memory_order_relaxed) > 0 || state_writer_matched()) return;
    if (std::chrono::steady_clock::now() - connected_at_ >= rediscover_after()) rediscover();
  }

  // --- listener callbacks ---------------------------------------------------------------------
  void on_state_data(fdds::DataReader* reader, bool from_follow_reader) {
    fdds::SampleInfo info;
    std::lock_guard lock(state_mutex_);
    while (reader->take_next_sample(&state_msg_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      // The followed vehicle's samples come from its own reader, in order and complete; the
      // fleet reader's copies of them are dropped.
      bool followed = followed_.empty();
      if (from_follow_reader) {
        if (state_msg_.vehicle_id() != followed_) continue;  // a reader of the previous follow()
        followed = true;
      } else if (!followed && state_msg_.vehicle_id() == followed_) {
        continue;
      }
      std::string problem;
      std::optional<Sample> s = from_wire(state_msg_, &problem);
      if (!s) {  // counted and reported, never shown as something it is not
        if (followed) {
          undecodable_.fetch_add(1, std::memory_order_relaxed);
          last_problem_ = std::move(problem);
        }
        continue;
      }
      s->source = note_in_fleet(state_msg_.vehicle_id(), *s);
      if (!followed) continue;
      // latest() never goes back in time: history that arrives after a newer sample (the fleet's,
      // at follow()) is plotted from the ring but is not the current state.
      if (!latest_ || s->stamp_ns >= latest_->stamp_ns || s->seq == 0) latest_ = *s;
      if (!first_) first_ = *s;
      // Waits only if the owner holds a lossless cursor (echo --count): the back-pressure then
      // reaches the sim through reliable flow control instead of a lost sample.
      ring_.push_waiting(*s, abandon_);
      ring_.flush();  // readers hold the ring's lock briefly; keeps written() current
      received_.fetch_add(1, std::memory_order_release);
    }
    state_cv_.notify_all();
  }

  // state_mutex_ held. Every vehicle heard on the domain, its newest sample (bounded: ids past
  // kMaxFleet are not listed, so a peer inventing ids cannot grow our memory).
  // Returns the vehicle's source number (Sample::source, 1-based in order of first hearing; 0
  // past the bound).
  std::uint32_t note_in_fleet(const std::string& id, const Sample& s) {
    auto it = std::find_if(fleet_.begin(), fleet_.end(), [&](const FleetMember& m) { return m.vehicle_id == id; });
    if (it == fleet_.end()) {
      if (fleet_.size() >= kMaxFleet) return 0;
      std::uint32_t fresh;
      {
        std::lock_guard sources_lock(sources_mutex_);
        sources_.push_back(id);
        fresh = std::uint32_t(sources_.size());
      }
      it = fleet_.insert(std::upper_bound(fleet_.begin(), fleet_.end(), id,
                                          [](const std::string& a, const FleetMember& m) { return a < m.vehicle_id; }),
                         FleetMember{id, s, 0, {}});
      it->latest.source = fresh;
    }
    const std::uint32_t source = it->latest.source;  // assigned once, at first hearing
    it->latest = s;
    it->latest.source = source;
    ++it->received;
    if (opts_.watch_fleet) {
      if (it->recent.size() >= kMaxRecent) it->recent.erase(it->recent.begin(), it->recent.begin() + kMaxRecent / 4);
      it->recent.push_back(TrailPoint{s.t, s.seq, s.kind, s.x.p});
    }
    return source;
  }

  // Not under state_mutex_: the listener may hold that one while it waits for a lossless reader
  // (the echo), and that reader calls this for every line it prints.
  std::string vehicle_of(std::uint32_t source) const {
    std::lock_guard lock(sources_mutex_);
    return source >= 1 && source <= sources_.size() ? sources_[source - 1] : std::string();
  }

  std::vector<FleetMember> fleet() const {
    std::lock_guard lock(state_mutex_);
    std::vector<FleetMember> out;
    out.reserve(fleet_.size());
    for (const FleetMember& m : fleet_) out.push_back(FleetMember{m.vehicle_id, m.latest, m.received, {}});
    return out;
  }

  std::vector<FleetMember> take_fleet() {
    std::lock_guard lock(state_mutex_);  // (the listener waits meanwhile: move the points, never copy them)
    std::vector<FleetMember> out;
    out.reserve(fleet_.size());
    for (FleetMember& m : fleet_) out.push_back(FleetMember{m.vehicle_id, m.latest, m.received, std::exchange(m.recent, {})});
    return out;
  }

  // Owner's thread. From now on the ring and latest() hold `id`'s samples, and commands name it:
  // a new follow reader in its partition (with its history when asked for); latest() starts
  // from its newest sample heard by the fleet reader.
  void follow(const std::string& id) {
    if (part_) disconnect_follow_reader();
    {
      std::lock_guard lock(state_mutex_);
      followed_ = id;
      opts_.vehicle_id = id;
      const auto it = std::find_if(fleet_.begin(), fleet_.end(), [&](const FleetMember& m) { return m.vehicle_id == id; });
      latest_.reset();
      first_.reset();
      if (it != fleet_.end()) latest_ = it->latest;
      received_.store(0, std::memory_order_release);
    }
    if (part_ && id.empty() && !fleet_reader_)  // following everyone: the fleet reader feeds the ring
      fleet_reader_ = part_->reader(part_->state_topic, state_profile(), &fleet_listener_, kReaderMask);
    if (part_ && !id.empty()) {
      if (fleet_reader_ && !opts_.watch_fleet) {  // it fed the ring while following everyone
        abandon_.store(true, std::memory_order_release);
        part_->subscriber->delete_datareader(fleet_reader_);
        abandon_.store(false, std::memory_order_release);
        fleet_reader_ = nullptr;
        fleet_writers_ = 0;
      }
      connect_follow_reader(id);
    }
    connected_at_ = std::chrono::steady_clock::now();
  }

  void on_ack_data(fdds::DataReader* reader) {
    fdds::SampleInfo info;
    wire::CommandAck ack;
    std::lock_guard lock(ack_mutex_);
    while (reader->take_next_sample(&ack, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::uint64_t id = ack.command_id();
      if (id < id_base_ || id >= next_id_) continue;  // not ours (other clients' acks, history)
      acks_.push_back(Ack{CommandAck{id, ack.accepted(), ack.reason()}, ack.vehicle_id()});
      if (acks_.size() > kMaxAcks) acks_.pop_front();
    }
    ack_cv_.notify_all();
  }

  void notify_ack_waiters() {
    std::lock_guard lock(ack_mutex_);
    ack_cv_.notify_all();
  }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    command_readers_.store(s.current_count, std::memory_order_relaxed);
    notify_ack_waiters();
  }

  // --- commands -------------------------------------------------------------------------------
  struct Ack {
    CommandAck ack;
    std::string responder;  // vehicle_id of the sim that answered
  };

  // Asynchronous sending (the GUI): the command is resent every kResend from poll_ack() until
  // the target answers or kPendingLifetime passes (a command written before discovery matched
  // the sim's reader would otherwise be lost). Owner thread only.
  std::uint64_t send(const CommandBody& body) {
    std::uint64_t id;
    {
      std::lock_guard lock(ack_mutex_);
      id = next_id_++;
      if (auto problem = wire_problem(body, opts_.vehicle_id)) {  // refused here, never sent
        acks_.push_back(Ack{CommandAck{id, false, *problem}, opts_.vehicle_id});
        return id;
      }
      if (!command_writer_) {
        acks_.push_back(Ack{CommandAck{id, false, no_commands_reason_}, opts_.vehicle_id});
        return id;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    pending_.push_back(Pending{to_wire(body, id, opts_.vehicle_id), now + kResend, now + kPendingLifetime});
    command_writer_->write(&pending_.back().cmd);  // never under ack_mutex_: the ack may come back on this thread
    return id;
  }

  std::optional<CommandAck> poll_ack() {
    std::optional<CommandAck> result;
    {
      std::lock_guard lock(ack_mutex_);
      while (!acks_.empty() && !result) {
        Ack a = std::move(acks_.front());
        acks_.pop_front();
        if (a.responder != opts_.vehicle_id) continue;  // another sim refusing
        if (!mark_answered(a.ack.id)) continue;        // duplicate (retransmission)
        result = a.ack;
      }
      std::erase_if(pending_, [&](const Pending& p) { return answered_.count(p.cmd.command_id()) > 0; });
    }
    const auto now = std::chrono::steady_clock::now();
    std::erase_if(pending_, [&](const Pending& p) { return now >= p.expires; });
    for (Pending& p : pending_)
      if (command_writer_ && now >= p.resend_at) {
        command_writer_->write(&p.cmd);
        p.resend_at = now + kResend;
      }
    return result;
  }

  bool channel_ready() const {
    return command_readers_.load(std::memory_order_relaxed) > 0 && ack_writers_.load(std::memory_order_relaxed) > 0;
  }

  bool wait_command_channel(std::chrono::milliseconds timeout) {
    if (!command_writer_) return false;
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      const auto attempt_end = std::min(deadline, Clock::now() + rediscover_after());
      {
        std::unique_lock lock(ack_mutex_);
        if (ack_cv_.wait_until(lock, attempt_end, [&] { return channel_ready(); })) return true;
      }
      if (Clock::now() + rediscover_after() / 2 >= deadline) return false;
      rediscover();
    }
  }

  std::optional<CommandAck> send_and_wait(const CommandBody& body, std::chrono::milliseconds timeout) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + timeout;
    wait_command_channel(timeout);  // a command sent before matching would be lost
    std::uint64_t id;
    {
      std::lock_guard lock(ack_mutex_);
      id = next_id_++;
    }
    if (auto problem = wire_problem(body, opts_.vehicle_id)) return CommandAck{id, false, *problem};
    if (!command_writer_) return CommandAck{id, false, no_commands_reason_};
    const wire::Command c = to_wire(body, id, opts_.vehicle_id);
    std::optional<CommandAck> foreign;  // a refusal from a sim that is not the target
    std::unordered_set<std::string> foreign_responders;
    auto resend_at = Clock::now();
    const auto sent_at = resend_at;
    for (;;) {
      const auto now = Clock::now();
      if (now >= resend_at) {
        // Resent until answered: the sim answers a repeated id again without applying it twice.
        command_writer_->write(const_cast<wire::Command*>(&c));
        resend_at = now + kResend;
      }
      std::unique_lock lock(ack_mutex_);
      for (auto it = acks_.begin(); it != acks_.end();) {
        if (it->ack.id != id) {
          ++it;
          continue;
        }
        if (it->responder == opts_.vehicle_id) {
          CommandAck a = it->ack;
          mark_answered(id);
          acks_.erase(it);
          // Drop retransmission duplicates of this id.
          std::erase_if(acks_, [&](const Ack& x) { return x.ack.id == id; });
          return a;
        }
        if (!foreign) foreign = it->ack;
        foreign_responders.insert(it->responder);
        it = acks_.erase(it);
      }
      // Every sim we reach said the target is not theirs, and discovery had kForeignGrace to
      // show us more sims: no point waiting.
      const int readers = command_readers_.load(std::memory_order_relaxed);
      if (foreign && readers > 0 && int(foreign_responders.size()) >= readers && Clock::now() >= sent_at + kForeignGrace)
        return foreign;
      if (Clock::now() >= deadline) return foreign;
      ack_cv_.wait_until(lock, std::min(deadline, resend_at));
    }
  }

  // ack_mutex_ held. Remembers the last kMaxAnswered answered ids (enough to drop the
  // retransmission duplicates of recent commands; memory stays flat over a long session).
  bool mark_answered(std::uint64_t id) {
    if (!answered_.insert(id).second) return false;
    answered_order_.push_back(id);
    if (answered_order_.size() > kMaxAnswered) {
      answered_.erase(answered_order_.front());
      answered_order_.pop_front();
    }
    return true;
  }

  std::optional<Sample> settled_latest(std::chrono::milliseconds timeout) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + timeout;
    if (!wait_for_state(timeout)) return std::nullopt;
    if (!opts_.state_history) return latest();  // live: the first sample is already the current state
    // The first samples are the writer's TRANSIENT_LOCAL history (up to a second old): let the
    // burst finish (20 ms without a new sample, as when the sim is paused) or, with a live
    // 1 kHz stream, take the newest after 300 ms.
    const auto first = Clock::now();
    auto last_change = first;
    std::uint64_t seen = received_.load(std::memory_order_acquire);
    while (Clock::now() - last_change < std::chrono::milliseconds(20) &&
           Clock::now() - first < std::chrono::milliseconds(300) && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (const std::uint64_t n = received_.load(std::memory_order_acquire); n != seen) {
        seen = n;
        last_change = Clock::now();
      }
    }
    return latest();
  }

  std::optional<Sample> latest() const {
    std::lock_guard lock(state_mutex_);
    return latest_;
  }

  bool wait_for_state(std::chrono::milliseconds timeout) const {
    std::unique_lock lock(state_mutex_);
    return state_cv_.wait_for(lock, timeout, [&] { return latest_.has_value(); });
  }

  // Data and matches: what every reader's listener here takes.
  static inline const fdds::StatusMask kReaderMask =
      fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched();
  static constexpr std::size_t kMaxAcks = 1024;
  static constexpr std::size_t kMaxAnswered = 1024;
  static constexpr std::chrono::milliseconds kResend{250};
  static constexpr std::chrono::milliseconds kRediscover{1500};
  // A secured match first runs the PKI-DH handshake and the permissions exchange; a rebuild in
  // the middle of it would start it over (seen: a busy GUI never matched at 1.5 s).
  static constexpr std::chrono::milliseconds kRediscoverSecured{6000};
  // DdsOptions::patient_discovery: at 30 % loss, one endpoint announcement in three is lost and
  // repaired a second later; 6 s leaves five repairs.
  static constexpr std::chrono::milliseconds kRediscoverPatient{6000};
  std::chrono::milliseconds rediscover_after() const {
    return opts_.security || opts_.patient_discovery ? std::max(kRediscoverSecured, kRediscoverPatient) : kRediscover;
  }
  static constexpr std::chrono::milliseconds kForeignGrace{1000};
  static constexpr std::chrono::milliseconds kPendingLifetime{10000};

  struct Pending {
    wire::Command cmd;
    std::chrono::steady_clock::time_point resend_at, expires;
  };
  std::vector<Pending> pending_;  // owner thread (send, poll_ack)

  DdsOptions opts_;
  SampleRing ring_;
  StateListener follow_listener_{this, true};
  StateListener fleet_listener_{this, false};
  AckListener ack_listener_{this};
  std::unique_ptr<Participant> part_;  // owner's thread (connect/disconnect)
  fdds::Subscriber* follow_subscriber_ = nullptr;  // owner's thread; in the followed vehicle's partition
  fdds::DataReader* follow_reader_ = nullptr;        // the followed vehicle's samples (ring, latest)
  fdds::DataReader* fleet_reader_ = nullptr;         // every vehicle (following all, or watch_fleet)
  fdds::DataReader* ack_reader_ = nullptr;
  fdds::DataWriter* command_writer_ = nullptr;  // null: this secured identity may not command
  std::string no_commands_reason_;

  std::atomic<int> follow_writers_{0}, fleet_writers_{0}, ack_writers_{0}, command_readers_{0};
  std::atomic<std::uint64_t> received_{0}, undecodable_{0};
  std::atomic<bool> abandon_{false};
  std::chrono::steady_clock::time_point connected_at_ = std::chrono::steady_clock::now();

  mutable std::mutex state_mutex_;
  mutable std::condition_variable state_cv_;
  wire::VehicleState state_msg_;  // guarded by state_mutex_ (take buffer)
  std::optional<Sample> latest_;  // guarded by state_mutex_
  std::optional<Sample> first_;   // guarded by state_mutex_: the first sample since connecting / follow()
  std::string last_problem_;      // guarded by state_mutex_
  std::string followed_;          // guarded by state_mutex_ (the listener's copy of opts_.vehicle_id)
  std::vector<FleetMember> fleet_;  // guarded by state_mutex_; sorted by vehicle_id
  mutable std::mutex sources_mutex_;  // taken after state_mutex_ (note_in_fleet) or alone (vehicle_of)
  std::vector<std::string> sources_;  // guarded by sources_mutex_; vehicle ids by Sample::source - 1
  static constexpr std::size_t kMaxFleet = 64;
  static constexpr std::size_t kMaxRecent = 4096;  // FleetMember::recent, per vehicle

  std::mutex ack_mutex_;
  std::condition_variable ack_cv_;
  std::uint64_t id_base_ = 0;           // const after construction
  std::uint64_t next_id_ = 0;           // guarded by ack_mutex_
  std::deque<Ack> acks_;                // guarded by ack_mutex_
  std::unordered_set<std::uint64_t> answered_;  // guarded by ack_mutex_
  std::deque<std::uint64_t> answered_order_;    // guarded by ack_mutex_ (oldest first)
};

RemoteVehicle::RemoteVehicle(const DdsOptions& options) : impl_(std::make_unique<Impl>(options)) {}
RemoteVehicle::~RemoteVehicle() = default;

SampleRing& RemoteVehicle::samples() { return impl_->ring_; }
const SampleRing& RemoteVehicle::samples() const { return impl_->ring_; }
void RemoteVehicle::keep_discovering() { impl_->keep_discovering(); }
std::optional<Sample> RemoteVehicle::settled_latest(std::chrono::milliseconds timeout) {
  return impl_->settled_latest(timeout);
}
std::uint64_t RemoteVehicle::undecodable() const { return impl_->undecodable_.load(std::memory_order_relaxed); }
std::string RemoteVehicle::last_problem() const {
  std::lock_guard lock(impl_->state_mutex_);
  return impl_->last_problem_;
}
bool RemoteVehicle::state_writer_matched() const { return impl_->state_writer_matched(); }
std::uint64_t RemoteVehicle::send(const CommandBody& body) { return impl_->send(body); }
std::optional<CommandAck> RemoteVehicle::poll_ack() { return impl_->poll_ack(); }
std::optional<CommandAck> RemoteVehicle::send_and_wait(const CommandBody& body, std::chrono::milliseconds timeout) {
  return impl_->send_and_wait(body, timeout);
}
bool RemoteVehicle::command_channel_ready() const { return impl_->channel_ready(); }
bool RemoteVehicle::wait_command_channel(std::chrono::milliseconds timeout) {
  return impl_->wait_command_channel(timeout);
}
std::optional<Sample> RemoteVehicle::latest() const { return impl_->latest(); }
std::optional<Sample> RemoteVehicle::first() const {
  std::lock_guard lock(impl_->state_mutex_);
  return impl_->first_;
}
bool RemoteVehicle::wait_for_state(std::chrono::milliseconds timeout) const { return impl_->wait_for_state(timeout); }
void RemoteVehicle::rediscover() { impl_->rediscover(); }
std::vector<FleetMember> RemoteVehicle::fleet() const { return impl_->fleet(); }
std::vector<FleetMember> RemoteVehicle::take_fleet() { return impl_->take_fleet(); }
std::string RemoteVehicle::vehicle_of(std::uint32_t source) const { return impl_->vehicle_of(source); }
void RemoteVehicle::follow(const std::string& vehicle_id) { impl_->follow(vehicle_id); }
std::uint64_t RemoteVehicle::received() const { return impl_->received_.load(std::memory_order_acquire); }

}  // namespace sightline::net
