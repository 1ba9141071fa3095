// sightline/command -> validation -> Runner::submit -> sightline/command_ack, against a
// real-time Runner: valid commands take effect (visible in the published state), invalid ones
// are refused with a reason and leave the sim flying with its previous values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <vector>

#include "core/run/runner.hpp"
#include "dds/remote_vehicle.hpp"
#include "dds/sim_bridge.hpp"
#include "dds_test_util.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include "dds/participant.hpp"

namespace sightline::net {
namespace {

using std::chrono::milliseconds;
constexpr milliseconds kAckTimeout{10000};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class DdsCommands : public ::testing::Test {
 protected:
  // batch: a batch-mode Runner (realtime off; started paused, it only has to refuse).
  void start(bool allow_remote, bool realtime = true, int domain_offset = 10) {
    opts_.domain = test::unique_domain(domain_offset);
    opts_.vehicle_id = test::unique_vehicle("cmd");
    opts_.allow_remote_commands = allow_remote;
    Scenario s = load_scenario("orbit");
    s.gains = initial_;
    RunnerOptions ro;
    ro.realtime = realtime;
    ro.start_paused = !realtime;
    runner_ = std::make_unique<Runner>(s, ro);
    bridge_ = std::make_unique<SimBridge>(*runner_, opts_);
    remote_ = std::make_unique<RemoteVehicle>(opts_);
    runner_->start();
    ASSERT_TRUE(remote_->wait_for_state(kAckTimeout));
  }
  void TearDown() override {
    remote_.reset();
    if (runner_) runner_->stop();
    bridge_.reset();
    runner_.reset();
  }

  CommandAck send(const CommandBody& b) {
    auto ack = remote_->send_and_wait(b, kAckTimeout);
    EXPECT_TRUE(ack) << "no ack for " << command_name(b);
    return ack.value_or(CommandAck{});
  }

  // Waits for a published sample satisfying pred; returns it.
  template <class Pred>
  std::optional<Sample> wait_state(Pred pred) {
    std::optional<Sample> hit;
    test::wait_until(
        [&] {
          auto s = remote_->latest();
          if (s && pred(*s)) hit = s;
          return hit.has_value();
        },
        kAckTimeout);
    return hit;
  }

  // The sim keeps flying: published seq advances by at least 100 steps, still regular.
  void expect_still_flying_with(const Gains& g) {
    const std::uint64_t seq0 = remote_->latest()->seq;
    auto later = wait_state([&](const Sample& s) { return s.seq >= seq0 + 100; });
    ASSERT_TRUE(later) << "the sim stopped publishing";
    EXPECT_TRUE(later->regular());
    EXPECT_EQ(later->gains, g);
    EXPECT_TRUE(std::isfinite(later->x.p.norm()));
  }

  Gains initial_{0.5, 0.5, 0.5};
  DdsOptions opts_;
  std::unique_ptr<Runner> runner_;
  std::unique_ptr<SimBridge> bridge_;
  std::unique_ptr<RemoteVehicle> remote_;
};

TEST_F(DdsCommands, ValidGainsChangeThePublishedState) {
  start(true, true, 11);
  const Gains g{2.0, 3.0, 4.0};
  const CommandAck ack = send(SetGains{g});
  EXPECT_TRUE(ack.accepted) << ack.reason;
  EXPECT_TRUE(ack.reason.empty());
  const auto s = wait_state([&](const Sample& x) { return x.gains == g; });
  ASSERT_TRUE(s) << "the new gains never showed up in sightline/state";
  expect_still_flying_with(g);
  EXPECT_EQ(bridge_->stats().commands_accepted, 1u);
}

TEST_F(DdsCommands, InvalidCommandsAreRefusedWithAReason) {
  start(true, true, 12);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    CommandBody body;
    const char* reason_part;
  };
  const ResetNamed unknown{"no-such-scenario"};
  const std::vector<Case> cases = {
      {SetGains{Gains{nan, 1, 1}}, "k_z"},
      {SetGains{Gains{1, -1, 1}}, "k_yaw"},
      {SetGains{Gains{1, 1, 1e6}}, "k_pitch"},  // k dt = 1000 > 0.5
      {SetSpeed{std::numeric_limits<double>::infinity()}, "speed"},
      {StepOnce{0}, "step.count"},
      {unknown, "unknown scenario 'no-such-scenario'"},
      {ResetNamed{"/etc/hostname"}, "without '..'"},
      {ResetNamed{"../x.yaml"}, "without '..'"},
  };
  for (const Case& c : cases) {
    const CommandAck ack = send(c.body);
    EXPECT_FALSE(ack.accepted) << command_name(c.body);
    EXPECT_TRUE(contains(ack.reason, c.reason_part)) << command_name(c.body) << ": '" << ack.reason << "'";
  }
  EXPECT_EQ(bridge_->stats().commands_refused, cases.size());
  EXPECT_EQ(bridge_->stats().commands_accepted, 0u);
  expect_still_flying_with(initial_);
}

// vnhc-station over the wire: the switch, its gains validated like the others, and its state and
// estimate in every published sample.
TEST_F(DdsCommands, TheStationLawItsGainsAndItsStateTravel) {
  start(true, true, 19);
  const CommandAck law = send(SetLaw{LawKind::VnhcStation});
  ASSERT_TRUE(law.accepted) << law.reason;
  Gains g = initial_;
  g.observer_bandwidth = 1e4;  // 1e4 * dt = 10 > 0.5
  const CommandAck stiff = send(SetGains{g});
  EXPECT_FALSE(stiff.accepted);
  EXPECT_TRUE(contains(stiff.reason, "observer_bandwidth")) << stiff.reason;
  EXPECT_TRUE(contains(stiff.reason, "vnhc-station")) << stiff.reason;
  g.observer_bandwidth = 30;
  g.radius_bandwidth = 1.0;
  const CommandAck ok = send(SetGains{g});
  ASSERT_TRUE(ok.accepted) << ok.reason;
  const auto s = wait_state([&](const Sample& x) {
    return x.law == LawKind::VnhcStation && x.gains == g && x.seq > 200;
  });
  ASSERT_TRUE(s) << "vnhc-station with the new gains never showed up in sightline/state";
  EXPECT_TRUE(s->regular());
  EXPECT_LT((s->law_state.head<3>() - s->x.v).norm(), 1e-6) << "v_hat tracks v: the observer runs";
  EXPECT_EQ(s->wind_estimate, s->law_state.segment<3>(3)) << "no wind: the estimate is its state";
}

// A real vehicle over the wire: each setting travels, is validated against the vehicle flown
// and shows up in sightline/state; a preset restarts the run on its airframe.
TEST_F(DdsCommands, TheRotorsTheEstimateTheModelAndThePresetTravel) {
  start(true, true, 23);
  const CommandAck cf = send(SetVehiclePreset{"crazyflie"});
  ASSERT_TRUE(cf.accepted) << cf.reason;
  const auto flying = wait_state([](const Sample& x) { return x.vehicle_preset == "crazyflie" && x.seq > 20; });
  ASSERT_TRUE(flying) << "the Crazyflie never showed up in sightline/state";
  EXPECT_EQ(flying->vehicle.mass, 0.03);
  EXPECT_EQ(flying->actuators.model, ActuatorModel::Rotors);
  EXPECT_NEAR(flying->rotor_thrust.sum(), flying->u.f, 1e-6) << "the rotors carry the thrust (within the lag)";
  EXPECT_EQ(flying->gains, initial_) << "law and gains kept";

  Actuators weak = flying->actuators;
  weak.speed_max = 1700;  // below the Crazyflie's hover thrust
  const CommandAck w = send(SetActuators{weak});
  EXPECT_FALSE(w.accepted);
  EXPECT_TRUE(contains(w.reason, "actuators.speed_max")) << w.reason;
  EXPECT_TRUE(contains(w.reason, "hover")) << w.reason;
  Actuators lagless = flying->actuators;
  lagless.time_constant = -1;
  const CommandAck neg = send(SetActuators{lagless});
  EXPECT_FALSE(neg.accepted);
  EXPECT_TRUE(contains(neg.reason, "actuators.time_constant")) << neg.reason;
  lagless.time_constant = 0.02;
  ASSERT_TRUE(send(SetActuators{lagless}).accepted);

  const CommandAck half = send(SetEstimate{EstimateModel{.delay = 0.0005}});
  EXPECT_FALSE(half.accepted);
  EXPECT_TRUE(contains(half.reason, "estimate.delay")) << half.reason;
  const CommandAck nan = send(SetEstimate{EstimateModel{.rate_noise = std::nan("")}});
  EXPECT_FALSE(nan.accepted);
  EXPECT_TRUE(contains(nan.reason, "estimate.rate_noise")) << nan.reason;
  const EstimateModel noisy{.seed = 5, .position_noise = 1e-3, .delay = 0.002};
  ASSERT_TRUE(send(SetEstimate{noisy}).accepted);
  const CommandAck bad_mass = send(SetLawModel{LawModel{.mass = -0.03}});
  EXPECT_FALSE(bad_mass.accepted);
  EXPECT_TRUE(contains(bad_mass.reason, "law_model.mass")) << bad_mass.reason;
  ASSERT_TRUE(send(SetLawModel{LawModel{.mass = 0.033}}).accepted);
  const CommandAck nope = send(SetVehiclePreset{"hummingbird"});
  EXPECT_FALSE(nope.accepted);
  EXPECT_TRUE(contains(nope.reason, "vehicle.preset")) << nope.reason;

  const auto s = wait_state([&](const Sample& x) {
    return x.actuators == lagless && x.estimate == noisy && x.law_mass == 0.033 && x.seq > flying->seq;
  });
  ASSERT_TRUE(s) << "the settings never showed up together in sightline/state";
  EXPECT_EQ(s->vehicle.mass, 0.03) << "the truth stays the preset's";
  EXPECT_GT((s->seen.p - s->x.p).norm(), 1e-5) << "the law sees a noisy, delayed position";
}

TEST_F(DdsCommands, UnknownVehicleIsRefused) {
  start(true, true, 13);
  DdsOptions other = opts_;
  other.vehicle_id = "not-" + opts_.vehicle_id;
  RemoteVehicle stranger(other);
  const auto ack = stranger.send_and_wait(SetGains{Gains{1, 1, 1}}, kAckTimeout);
  ASSERT_TRUE(ack);
  EXPECT_FALSE(ack->accepted);
  EXPECT_TRUE(contains(ack->reason, "unknown vehicle '" + other.vehicle_id + "'")) << ack->reason;
  expect_still_flying_with(initial_);
}

TEST_F(DdsCommands, WithoutAllowRemoteCommandsEverythingIsRefused) {
  start(false, true, 14);
  const ResetNamed reset{"orbit"};
  for (const CommandBody& b : std::vector<CommandBody>{SetGains{Gains{1, 1, 1}}, Pause{}, SetSpeed{2}, reset}) {
    const CommandAck ack = send(b);
    EXPECT_FALSE(ack.accepted) << command_name(b);
    EXPECT_TRUE(contains(ack.reason, "--allow-remote-commands")) << ack.reason;
  }
  expect_still_flying_with(initial_);
  EXPECT_FALSE(remote_->latest()->paused) << "a refused pause leaves the sim running, and the state says so";
}

TEST_F(DdsCommands, BatchModeRefusesCommands) {
  start(true, false, 15);
  const CommandAck ack = send(SetGains{Gains{1, 1, 1}});
  EXPECT_FALSE(ack.accepted);
  EXPECT_TRUE(contains(ack.reason, "batch")) << ack.reason;
}

TEST_F(DdsCommands, ResetByNameRestartsTheScenario) {
  start(true, true, 16);
  const auto before = wait_state([](const Sample& s) { return s.seq >= 200; });
  ASSERT_TRUE(before);
  const CommandAck ack = send(ResetNamed{"vertical-kick"});
  ASSERT_TRUE(ack.accepted) << ack.reason;
  // vertical-kick starts with mu_z = e3'v = 0.2 at seq 0; a built-in reset keeps the law and
  // gains in force (the built-in's own would be the paper's law at k = 0).
  const auto s = wait_state([](const Sample& x) { return x.seq < 100 && std::abs(x.m.mu_z) > 0.1; });
  ASSERT_TRUE(s);
  EXPECT_EQ(s->gains, before->gains);
  EXPECT_EQ(s->law, before->law);
}

// A YAML file given relative to the sim's working directory travels (the GUI's default path).
TEST_F(DdsCommands, ResetToARelativeYamlFile) {
  start(true, true, 20);
  const std::string file = opts_.vehicle_id + ".yaml";
  {
    std::ofstream f(file);
    f << "gains: {k_z: 2.5}\ninitial: {orbit: {radius: 0.7}}\n";
  }
  const CommandAck ack = send(ResetNamed{file});
  std::filesystem::remove(file);
  ASSERT_TRUE(ack.accepted) << ack.reason;
  const auto s = wait_state([](const Sample& x) { return x.gains.k_z == 2.5; });
  ASSERT_TRUE(s);
  EXPECT_NEAR(std::hypot(s->x.p.x(), s->x.p.y()), 0.7, 1e-3);
}

// Strings longer than Fast DDS's bound would be dropped unseen by the receiver: a command is
// refused at the sender, a long reason is clipped so that its ack still arrives.
TEST_F(DdsCommands, StringsBeyondTheWireBoundAreRefusedOrClipped) {
  start(true, true, 21);
  const CommandAck huge = send(ResetNamed{std::string(1 << 20, 'a')});
  EXPECT_FALSE(huge.accepted);
  EXPECT_TRUE(contains(huge.reason, "at most 255")) << huge.reason;
  const CommandAck long_reason = send(ResetNamed{std::string(250, 'b')});  // sent; its refusal is long
  EXPECT_FALSE(long_reason.accepted);
  EXPECT_TRUE(contains(long_reason.reason, "unknown scenario")) << long_reason.reason;
  EXPECT_LE(long_reason.reason.size(), 255u);
  EXPECT_EQ(long_reason.reason.substr(long_reason.reason.size() - 3), "...");
}

TEST_F(DdsCommands, PauseStepResumeAndPollAck) {
  start(true, true, 17);
  ASSERT_TRUE(send(Pause{}).accepted);
  // The ack means applied: the state the sim publishes next says paused, with this command's id.
  const auto paused = wait_state([](const Sample& x) { return x.paused; });
  ASSERT_TRUE(paused);
  EXPECT_NE(paused->last_command_id, 0u);
  // Asynchronous API: send() + poll_ack().
  const std::uint64_t id = remote_->send(StepOnce{5});
  std::optional<CommandAck> polled;
  ASSERT_TRUE(test::wait_until([&] { return (polled = remote_->poll_ack()).has_value(); }, kAckTimeout));
  EXPECT_EQ(polled->id, id);
  EXPECT_TRUE(polled->accepted) << polled->reason;
  ASSERT_TRUE(send(Resume{}).accepted);
  const std::uint64_t seq0 = remote_->latest()->seq;
  EXPECT_TRUE(wait_state([&](const Sample& s) { return s.seq > seq0 + 50; }));
}

// send() right after the client's creation, before discovery has matched anything: poll_ack()
// resends it until the sim answers.
TEST_F(DdsCommands, AsyncSendBeforeDiscoveryIsDelivered) {
  start(true, true, 19);
  RemoteVehicle fresh(opts_);
  const std::uint64_t id = fresh.send(SetGains{Gains{1, 1, 1}});
  std::optional<CommandAck> ack;
  ASSERT_TRUE(test::wait_until([&] { return (ack = fresh.poll_ack()).has_value(); }, kAckTimeout));
  EXPECT_EQ(ack->id, id);
  EXPECT_TRUE(ack->accepted) << ack->reason;
  EXPECT_TRUE(wait_state([](const Sample& s) { return s.gains == Gains{1, 1, 1}; }));
  EXPECT_EQ(bridge_->stats().commands_accepted, 1u);  // resent, applied once
}

// Two sims on one domain: a command for the second is accepted by it although the first
// refuses it as "unknown vehicle".
TEST_F(DdsCommands, TheTargetSimAnswersAmongSeveral) {
  start(true, true, 18);
  DdsOptions o2 = opts_;
  o2.vehicle_id = opts_.vehicle_id + "-b";
  Runner runner2(load_scenario("orbit"), RunnerOptions{});
  SimBridge bridge2(runner2, o2);
  runner2.start();
  RemoteVehicle remote2(o2);
  ASSERT_TRUE(test::wait_until([&] { return remote2.command_channel_ready(); }, kAckTimeout));
  // Wait until both sims' command readers are matched, so both answer.
  const auto ack = remote2.send_and_wait(SetGains{Gains{1, 2, 3}}, kAckTimeout);
  ASSERT_TRUE(ack);
  EXPECT_TRUE(ack->accepted) << ack->reason;
  runner2.stop();
  EXPECT_EQ(bridge2.stats().commands_accepted, 1u);
}

}  // namespace
}  // namespace sightline::net

namespace sightline::net {
namespace {

// A DDS type named sightline::Command whose samples are whatever bytes the test gives: a hostile
// or broken peer.
class RawCommandType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawCommandType() {
    setName(kCommandType);
    m_typeSize = 4096;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<std::vector<std::uint8_t>*>(data);
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<std::vector<std::uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<std::uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

// Bug (found by tests/fuzz/command_cdr_fuzz.cpp): a Command sample whose encapsulation bytes are
// wrong made the generated deserialize() throw Fast CDR's BadParamException in the reader
// thread, and the sim died with std::terminate. Now the sample is dropped, and the sim keeps
// flying and answering.
TEST_F(DdsCommands, AMalformedCommandSampleIsDroppedAndTheSimKeepsAnswering) {
  start(true);
  namespace fdds = eprosima::fastdds::dds;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(opts_.domain, fdds::PARTICIPANT_QOS_DEFAULT);
  ASSERT_NE(p, nullptr);
  fdds::TypeSupport raw(new RawCommandType());
  raw->auto_fill_type_object(false);
  raw->auto_fill_type_information(false);
  ASSERT_EQ(raw.register_type(p), ReturnCode_t::RETCODE_OK);
  fdds::Topic* topic = p->create_topic(kCommandTopic, kCommandType, fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  fdds::DataWriter* w = pub->create_datawriter(topic, wq);
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(test::wait_until(
      [&] {
        fdds::PublicationMatchedStatus st;
        w->get_publication_matched_status(st);
        return st.current_count >= 1;  // the sim's command reader
      },
      kAckTimeout));
  // The kept regression input: a Command with 0xa7 as its first encapsulation byte.
  std::ifstream in(std::filesystem::path(SIGHTLINE_SOURCE_DIR) / "tests/fuzz/regressions/command_cdr/bad-encapsulation-byte",
                   std::ios::binary);
  std::vector<std::uint8_t> bad((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bad.size(), 100u);
  std::vector<std::uint8_t> truncated(bad.begin(), bad.begin() + 7);  // and one cut short
  ASSERT_TRUE(w->write(&bad));
  ASSERT_TRUE(w->write(&truncated));
  // Delivered (the sim's reader acknowledged both samples), so its listener has met them.
  EXPECT_EQ(w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)), ReturnCode_t::RETCODE_OK);
  // Still alive: a valid command is applied and answered.
  const CommandAck ack = send(SetGains{Gains{1, 1, 1}});
  EXPECT_TRUE(ack.accepted) << ack.reason;
  expect_still_flying_with(Gains{1, 1, 1});
  pub->delete_datawriter(w);
  p->delete_publisher(pub);
  p->delete_topic(topic);
  factory->delete_participant(p);
}

}  // namespace
}  // namespace sightline::net
